// Fewer triangles for a view (the report's 3D scene): CGAL's edge-collapse simplification.
// src/mesh/cgal_simplify.cpp is the only translation unit.
#pragma once
#include <cstddef>

#include "zomefab/mesh.hpp"

namespace zomefab {

// `mesh` with at most about `target_triangles` triangles (Lindstrom-Turk edge collapse, CGAL
// Surface_mesh_simplification), for looking at, not for printing. A mesh CGAL cannot take as a
// halfedge mesh, or one already small enough, comes back as it is.
TriangleMesh simplified_for_view(const TriangleMesh& mesh, std::size_t target_triangles);

}  // namespace zomefab
