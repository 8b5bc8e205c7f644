// The numbering of a mesh's vertices and triangles, made independent of how the mesh was built:
// CGAL's booleans and repairs give the same triangles in an order (or with a vertex numbering)
// that can change from run to run, and everything downstream (the frame's samples, the
// partition, the files) follows the numbering, so the same input would not give the same output.
#pragma once
#include "zomefab/mesh.hpp"

namespace zomefab {

// Vertices renumbered in the order the triangles first use them; vertices no triangle uses are
// dropped. Triangles and their corners' order are kept.
TriangleMesh numbered_by_triangles(TriangleMesh mesh);

// The same surface in an order fixed by its geometry alone: each triangle's corners turned
// (orientation kept) to start at its lexicographically smallest corner, triangles sorted by
// their corners' coordinates, then numbered_by_triangles. Two meshes with the same triangles
// come out identical.
TriangleMesh in_canonical_order(TriangleMesh mesh);

}  // namespace zomefab
