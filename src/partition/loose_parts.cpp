// Landings for separate parts of the model that no frame landing reaches (partition.hpp).
#include <algorithm>
#include <vector>

#include "zomefab/partition.hpp"

namespace zomefab {

std::vector<PegLanding> loose_part_landings(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                            double spacing_mm) {
  const std::size_t nt = mesh.triangles.size();
  const std::vector<int> part_of = triangle_parts(mesh);
  std::vector<std::vector<int>> all_parts;
  for (std::size_t f = 0; f < nt; ++f) {
    if (part_of[f] >= static_cast<int>(all_parts.size())) all_parts.emplace_back();
    all_parts[static_cast<std::size_t>(part_of[f])].push_back(static_cast<int>(f));
  }
  std::vector<char> reached(all_parts.size(), 0);
  for (const PegLanding& l : landings)
    if (l.triangle >= 0 && static_cast<std::size_t>(l.triangle) < nt) reached[static_cast<std::size_t>(part_of[static_cast<std::size_t>(l.triangle)])] = 1;
  // The triangles of each unreached part, parts in order of their first triangle.
  std::vector<std::vector<int>> parts;
  for (std::size_t p = 0; p < all_parts.size(); ++p)
    if (!reached[p]) parts.push_back(std::move(all_parts[p]));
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
