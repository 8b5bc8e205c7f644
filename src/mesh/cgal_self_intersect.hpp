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

// The crossing pairs themselves, as count_self_intersections counts them (triangle indices,
// smaller first, sorted), without the meeting points: what remove_self_intersections_among takes.
std::optional<std::size_t> crossing_pairs(const TriangleMesh& mesh, std::vector<std::array<int, 2>>& pairs);

// CGAL's Polygon_mesh_processing::experimental::remove_self_intersections: the triangles
// involved are smoothed, or removed with a neighbourhood (grown over up to 7 rounds) and the
// hole filled, keeping the genus. The mesh is replaced (re-indexed) by CGAL's result; the
// caller re-checks it (CGAL's own verdict also counts zero-area triangles as intersections).
// False, and the mesh unchanged, when it is not a valid halfedge mesh (or CGAL left a non-triangle).
bool remove_self_intersections(TriangleMesh& mesh);

// remove_self_intersections told the crossing triangles (CGAL's face-range overload): its own
// counts, and its last check, look only at these and at the triangles its repair puts in. The
// whole-mesh repair counts the whole mesh three times (before, after its first step, at the
// end) and keeps every face in a std::set: on an 118k-triangle piece with 12 pairs, most of the
// repair's time. Given every crossing pair, it treats the same faces in the same order, so it
// gives what the whole-mesh repair gives unless a triangle it puts in crosses one left out of
// its range: the caller's count afterwards sees that (the whole-mesh repair is then the fallback).
bool remove_self_intersections_among(TriangleMesh& mesh, const std::vector<int>& triangles);

}  // namespace zomefab
