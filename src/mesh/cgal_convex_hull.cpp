#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <iterator>

#include "mesh/convex_hull_3d.hpp"

namespace zomefab::detail {

std::vector<Eigen::Vector3d> convex_hull_corners(const std::vector<Eigen::Vector3d>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  if (points.size() < 8) return points;
  std::vector<K::Point_3> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y(), p.z());
  std::vector<K::Point_3> corners;
  try {
    CGAL::extreme_points_3(in, std::back_inserter(corners));
  } catch (...) {
    return points;
  }
  if (corners.size() < 4) return points;  // flat or degenerate: every point
  // In input order (each corner once), so callers see the points as they would have without this.
  std::vector<char> keep(points.size(), 0);
  std::vector<K::Point_3> sorted = corners;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < in.size(); ++i)
    if (std::binary_search(sorted.begin(), sorted.end(), in[i])) keep[i] = 1;
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i]) out.push_back(points[i]);
  return out;
}

}  // namespace zomefab::detail
