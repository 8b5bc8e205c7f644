// Binary STL: 80-byte header, uint32 count, per triangle a unit normal, three float32 corners
// and a uint16 attribute, all little-endian. Normals are never zero (some slicers reject them).
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "zomefab/stl.hpp"

namespace zomefab {

namespace {

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

void put_f32(std::string& out, double d) { put_u32(out, std::bit_cast<std::uint32_t>(static_cast<float>(d))); }

void put_vec(std::string& out, const Eigen::Vector3d& v) {
  put_f32(out, v.x());
  put_f32(out, v.y());
  put_f32(out, v.z());
}

bool valid_triangle(const TriangleMesh& mesh, const std::array<int, 3>& t) {
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (int i : t)
    if (i < 0 || i >= n) return false;
  return true;
}

}  // namespace

TriangleMesh as_written_to_stl(const TriangleMesh& mesh) {
  TriangleMesh out;
  std::map<std::tuple<float, float, float>, int> index;  // ordered: the same mesh gives the same numbering
  std::vector<int> remap(mesh.vertices.size(), -1);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    const auto key = std::make_tuple(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    const auto [it, fresh] = index.emplace(key, static_cast<int>(out.vertices.size()));
    if (fresh) out.vertices.emplace_back(std::get<0>(key), std::get<1>(key), std::get<2>(key));
    remap[v] = it->second;
  }
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    if (valid_triangle(mesh, t))
      out.triangles.push_back({remap[static_cast<std::size_t>(t[0])], remap[static_cast<std::size_t>(t[1])], remap[static_cast<std::size_t>(t[2])]});
  return out;
}

TriangleMesh rounded_for_stl(const TriangleMesh& mesh) {
  TriangleMesh out = as_written_to_stl(mesh);
  std::erase_if(out.triangles, [](const std::array<int, 3>& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; });
  // Two triangles on the same three corners, turned opposite ways, bound nothing: a fold the
  // rounding flattened (suzanne at 300 mm: two tips 5e-7 mm apart over one edge became one
  // point, and the edges to it non-manifold). Both go.
  std::map<std::array<int, 3>, std::vector<std::size_t>> by_corners;
  for (std::size_t i = 0; i < out.triangles.size(); ++i) {
    std::array<int, 3> key = out.triangles[i];
    std::sort(key.begin(), key.end());
    by_corners[key].push_back(i);
  }
  const auto turned = [](std::array<int, 3> t) {  // the smallest corner first, order kept
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::vector<char> drop(out.triangles.size(), 0);
  for (const auto& [key, list] : by_corners) {
    if (list.size() < 2) continue;
    std::vector<std::size_t> up, down;
    for (std::size_t i : list) (turned(out.triangles[i])[1] == key[1] ? up : down).push_back(i);
    for (std::size_t k = 0; k < std::min(up.size(), down.size()); ++k) drop[up[k]] = drop[down[k]] = 1;
  }
  std::size_t next = 0;
  for (std::size_t i = 0; i < out.triangles.size(); ++i)
    if (!drop[i]) out.triangles[next++] = out.triangles[i];
  out.triangles.resize(next);
  return out;
}

std::string stl_binary(const TriangleMesh& mesh, const std::string& header) {
  // A binary STL whose header starts with "solid" is taken for ASCII by some readers.
  std::string head = header;
  if (head.rfind("solid", 0) == 0) head = "binary " + head;
  head.resize(80, '\0');

  std::uint32_t count = 0;
  for (const auto& t : mesh.triangles)
    if (valid_triangle(mesh, t)) ++count;  // triangles with a bad vertex index are left out

  std::string out;
  out.reserve(84 + 50 * static_cast<std::size_t>(count));
  out += head;
  put_u32(out, count);
  for (const auto& t : mesh.triangles) {
    if (!valid_triangle(mesh, t)) continue;
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len > 0 && std::isfinite(len)) n /= len;
    else n = Eigen::Vector3d::UnitZ();  // degenerate: any unit vector, never zero
    put_vec(out, n);
    put_vec(out, a);
    put_vec(out, b);
    put_vec(out, c);
    out.push_back('\0');
    out.push_back('\0');
  }
  return out;
}

}  // namespace zomefab
