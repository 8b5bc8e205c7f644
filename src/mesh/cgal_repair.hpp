// The CGAL steps of mesh repair (private to the library; CGAL lives in cgal_repair.cpp only).
// mesh_repair.cpp chains them and decides; these functions only do what they say.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab {

struct SoupRepairStats {
  std::size_t merged_vertices = 0;   // coincident points merged into one
  std::size_t removed_triangles = 0; // degenerate or duplicated triangles dropped
  std::size_t split_vertices = 0;    // points duplicated so that every edge and vertex is manifold
};

// CGAL's repair_polygon_soup (merge coincident points, drop degenerate and duplicated polygons,
// isolated points) then orient_polygon_soup (consistent winding per component; non-manifold
// edges and vertices split by duplicating their points). The result is a valid halfedge mesh,
// open or closed; nothing when CGAL cannot make one.
std::optional<TriangleMesh> repair_soup(const TriangleMesh& soup, SoupRepairStats& stats);

struct HoleFillStats {
  std::size_t filled = 0;             // boundary cycles closed
  std::size_t left = 0;               // boundary cycles left open (too long, or CGAL failed)
  double largest_filled_mm = 0;       // perimeter of the longest one closed
  double shortest_left_mm = 0;        // perimeter of the shortest one left (0 if none)
};

// Closes every boundary cycle of perimeter <= max_perimeter_mm with CGAL's
// triangulate_refine_and_fair_hole (a patch refined to the boundary's edge lengths and faired,
// so it continues the surface's curvature; where fairing fails the refined patch stays). The
// mesh must be a valid halfedge mesh (repair_soup's output); false and unchanged if it is not.
bool fill_holes(TriangleMesh& mesh, double max_perimeter_mm, HoleFillStats& stats);

// CGAL's 3D alpha wrapping of the triangles as a soup (anything: open, non-manifold,
// overlapping): a closed, 2-manifold, outward surface at distance `offset_mm` outside the input,
// bridging openings and gaps narrower than about `alpha_mm`. Nothing if CGAL fails.
std::optional<TriangleMesh> alpha_wrap(const TriangleMesh& soup, double alpha_mm, double offset_mm);

// Unsigned distance from each point to the nearest triangle of `soup` (an AABB tree over the
// triangles themselves, so any soup works; triangles with invalid indices are skipped).
std::vector<double> distances_to_triangles(const TriangleMesh& soup, const std::vector<Eigen::Vector3d>& points);

}  // namespace zomefab
