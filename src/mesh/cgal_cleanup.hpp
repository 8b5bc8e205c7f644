// Mesh clean-up by CGAL (private to the library). CGAL lives in cgal_cleanup.cpp only.
#pragma once
#include "zomefab/mesh.hpp"

namespace zomefab {

// Removes zero-area triangles (the T-junction fillers of OpenVDB's adaptive meshing) with CGAL's
// Polygon_mesh_processing::remove_degenerate_faces (edge collapses and flips), keeping a closed
// manifold closed and manifold. False when the mesh is not a valid halfedge mesh or CGAL could
// not remove them all (the mesh is then left as it was).
bool remove_degenerate_triangles(TriangleMesh& mesh);

}  // namespace zomefab
