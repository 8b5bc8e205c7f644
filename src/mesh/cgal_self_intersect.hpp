// Self-intersections of a triangle mesh, found and removed by CGAL (private to the library).
// CGAL lives in cgal_self_intersect.cpp only.
#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab {

struct SelfIntersection {
  std::array<int, 2> triangles;  // indices into mesh.triangles, smaller first
  Eigen::Vector3d at;            // a point of their intersection (the centroid of its corners)
};

// Pairs of triangles that meet other than in the edge or vertex they share (CGAL's
// Polygon_mesh_processing::self_intersections, exact predicates). Zero-area triangles are not
// paired with anything (CGAL reports them only as themselves; analyze_mesh counts them).
// Triangles with a repeated or invalid vertex index are left out. The first `max_examples`
// pairs in triangle order go to `examples` if given. Nothing (std::nullopt) when the mesh is
// not a valid halfedge mesh (open edges are allowed; non-manifold or inconsistently oriented
// meshes are not).
std::optional<std::size_t> count_self_intersections(const TriangleMesh& mesh, std::vector<SelfIntersection>* examples,
                                                    std::size_t max_examples = 10);

// CGAL's Polygon_mesh_processing::experimental::remove_self_intersections: the triangles
// involved are smoothed, or removed with a neighbourhood (grown over up to 7 rounds) and the
// hole filled, keeping the genus. The mesh is replaced (re-indexed) by CGAL's result; the
// caller re-checks it (CGAL's own verdict also counts zero-area triangles as intersections).
// False, and the mesh unchanged, when it is not a valid halfedge mesh (or CGAL left a non-triangle).
bool remove_self_intersections(TriangleMesh& mesh);

}  // namespace zomefab
