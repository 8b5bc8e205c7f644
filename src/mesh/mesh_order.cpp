// Canonical numbering of a mesh (mesh_order.hpp).
#include "zomefab/mesh_order.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <vector>

namespace zomefab {
namespace {

bool less_point(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

}  // namespace

TriangleMesh numbered_by_triangles(TriangleMesh mesh) {
  std::vector<int> remap(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> vertices;
  vertices.reserve(mesh.vertices.size());
  for (auto& t : mesh.triangles)
    for (int& v : t) {
      int& to = remap[static_cast<std::size_t>(v)];
      if (to < 0) {
        to = static_cast<int>(vertices.size());
        vertices.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
      }
      v = to;
    }
  mesh.vertices = std::move(vertices);
  return mesh;
}

TriangleMesh in_canonical_order(TriangleMesh mesh) {
  const auto& V = mesh.vertices;
  const auto at = [&](int i) -> const Eigen::Vector3d& { return V[static_cast<std::size_t>(i)]; };
  for (auto& t : mesh.triangles) {
    int first = 0;
    for (int k = 1; k < 3; ++k)
      if (less_point(at(t[static_cast<std::size_t>(k)]), at(t[static_cast<std::size_t>(first)]))) first = k;
    std::rotate(t.begin(), t.begin() + first, t.end());
  }
  std::vector<std::size_t> order(mesh.triangles.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& s = mesh.triangles[a];
    const auto& t = mesh.triangles[b];
    for (std::size_t k = 0; k < 3; ++k) {
      if (less_point(at(s[k]), at(t[k]))) return true;
      if (less_point(at(t[k]), at(s[k]))) return false;
    }
    return false;
  });
  std::vector<std::array<int, 3>> sorted;
  sorted.reserve(order.size());
  for (std::size_t f : order) sorted.push_back(mesh.triangles[f]);
  mesh.triangles = std::move(sorted);
  return numbered_by_triangles(std::move(mesh));
}

}  // namespace zomefab
