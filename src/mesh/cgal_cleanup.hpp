// Mesh clean-up by CGAL (private to the library). CGAL lives in cgal_cleanup.cpp only.
#pragma once
#include "zomefab/mesh.hpp"

namespace zomefab {

// Removes zero-area triangles (the T-junction fillers of OpenVDB's adaptive meshing) with CGAL's
// Polygon_mesh_processing::remove_degenerate_faces (edge collapses and flips), keeping a closed
// manifold closed and manifold. False when the mesh is not a valid halfedge mesh or CGAL could
// not remove them all (the mesh is then left as it was).
bool remove_degenerate_triangles(TriangleMesh& mesh);

// Removes the triangles analyze_mesh counts as degenerate although their corners are not exactly
// collinear (twice the area at most 1e-12 of the longest edge squared: CGAL's
// remove_degenerate_faces does not see them) with CGAL's experimental
// remove_almost_degenerate_faces on those triangles alone (a needle's short edge collapsed, a
// cap's long edge flipped). CGAL's self-intersection repair leaves such slivers (spot at 250 mm:
// one of 8.9e-16 mm² with a 0.005 mm edge). False when the mesh is not a valid halfedge mesh or
// CGAL did not remove them all (the mesh is then left as it was); the caller re-checks the result.
bool remove_almost_degenerate_triangles(TriangleMesh& mesh);

}  // namespace zomefab
