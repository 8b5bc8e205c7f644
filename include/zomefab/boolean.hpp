// Exact mesh booleans (CGAL corefinement) for geometry finer than the shell's voxels: a peg's
// nub is about 2 × 3 mm, which a 0.5 mm level set cannot hold. src/mesh/cgal_boolean.cpp is the
// only translation unit.
#pragma once
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

// The union of closed, outward, 2-manifold meshes that do not intersect themselves (they may
// intersect each other). Meshes whose boxes are apart from each other are joined in one
// corefinement; the result is closed and 2-manifold (checked), else an error naming the step.
Result<TriangleMesh> mesh_union(const std::vector<TriangleMesh>& meshes);

// `solid` minus `tool` (for engraving): both closed, outward, 2-manifold.
Result<TriangleMesh> mesh_difference(const TriangleMesh& solid, const TriangleMesh& tool);

// What `solid` and `tool` share (the baseline's plane cuts: the model within one box); both
// closed, outward, 2-manifold. Empty when they do not overlap.
Result<TriangleMesh> mesh_intersection(const TriangleMesh& solid, const TriangleMesh& tool);

}  // namespace zomefab
