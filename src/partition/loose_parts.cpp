// Landings for separate parts of the model that no frame landing reaches (partition.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "zomefab/partition.hpp"

namespace zomefab {

std::vector<PegLanding> loose_part_landings(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                            double spacing_mm) {
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  // Parts: triangles connected through shared vertices.
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    parent[static_cast<std::size_t>(find(t[0]))] = find(t[1]);
    parent[static_cast<std::size_t>(find(t[1]))] = find(t[2]);
  }
  std::vector<char> reached(nv, 0);
  for (const PegLanding& l : landings)
    if (l.triangle >= 0 && static_cast<std::size_t>(l.triangle) < nt)
      reached[static_cast<std::size_t>(find(mesh.triangles[static_cast<std::size_t>(l.triangle)][0]))] = 1;
  // The triangles of each unreached part, parts in order of their first triangle.
  std::vector<std::vector<int>> parts;
  std::vector<int> part_of_root(nv, -1);
  for (std::size_t f = 0; f < nt; ++f) {
    const auto root = static_cast<std::size_t>(find(mesh.triangles[f][0]));
    if (reached[root]) continue;
    if (part_of_root[root] < 0) part_of_root[root] = static_cast<int>(parts.size()), parts.emplace_back();
    parts[static_cast<std::size_t>(part_of_root[root])].push_back(static_cast<int>(f));
  }
  std::vector<PegLanding> out;
  const double spacing2 = spacing_mm * spacing_mm;
  for (const std::vector<int>& part : parts) {
    std::vector<Eigen::Vector3d> centre(part.size()), normal(part.size());
    std::vector<double> area(part.size());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    double total = 0;
    for (std::size_t i = 0; i < part.size(); ++i) {
      const auto& t = mesh.triangles[static_cast<std::size_t>(part[i])];
      const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
      const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
      const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
      centre[i] = (a + b + c) / 3;
      const Eigen::Vector3d n = (b - a).cross(c - a);
      area[i] = n.norm() / 2;
      normal[i] = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
      mean += area[i] * centre[i];
      total += area[i];
    }
    if (total > 0) mean /= total;
    // Farthest-first from the part's area-weighted centre: the first landing is the triangle
    // farthest from it (an extreme of the part), each next the farthest from those chosen.
    std::vector<double> d2(part.size());
    for (std::size_t i = 0; i < part.size(); ++i) d2[i] = (centre[i] - mean).squaredNorm();
    for (bool first = true;; first = false) {
      const auto far = static_cast<std::size_t>(std::max_element(d2.begin(), d2.end()) - d2.begin());
      if (!first && d2[far] <= spacing2) break;
      PegLanding l;
      l.ball = l.hole = -1;
      l.point = centre[far];
      l.normal = normal[far];
      l.reach_mm = 0;
      l.triangle = part[far];
      out.push_back(l);
      for (std::size_t i = 0; i < part.size(); ++i) d2[i] = first ? (centre[i] - l.point).squaredNorm() : std::min(d2[i], (centre[i] - l.point).squaredNorm());
    }
  }
  return out;
}

}  // namespace zomefab
