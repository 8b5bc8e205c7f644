// The corners of a point set's convex hull (private to the library): a piece's footprint and
// height in any direction are those of its hull corners, a few hundred of a piece's tens of
// thousands of vertices (fab/print_orientation.cpp projects them for each candidate "up").
#pragma once
#include <Eigen/Core>
#include <vector>

namespace zomefab::detail {

// The extreme points of `points` (CGAL::extreme_points_3, exact predicates: a flat set gives its
// polygon's corners), in their input order; every point when there are fewer than 8.
std::vector<Eigen::Vector3d> convex_hull_corners(const std::vector<Eigen::Vector3d>& points);

}  // namespace zomefab::detail
