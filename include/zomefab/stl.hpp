// STL output (the pieces). src/io/stl.cpp.
#pragma once
#include <string>

#include "zomefab/mesh.hpp"

namespace zomefab {

// Binary STL with real unit normals (PrusaSlicer refuses zero normals).
std::string stl_binary(const TriangleMesh& mesh, const std::string& header = "zomefab");

// The mesh a reader gets back from stl_binary(mesh): every corner rounded to float32, coincident
// corners joined (as read_mesh joins them), triangles with a bad index left out. Rounding can
// move two triangles that were apart by less than a float step into each other; the build
// checks this mesh, not the double one.
TriangleMesh as_written_to_stl(const TriangleMesh& mesh);

// as_written_to_stl without the triangles the rounding gave a repeated corner (an edge shorter
// than a float step collapses, as an edge collapse would remove its two triangles) and without
// pairs of triangles the rounding put on the same three corners turned opposite ways (a fold
// flattened): written, both would make their neighbours' edges non-manifold for the reader. A
// mesh stl_binary writes and a reader gets back as it is.
TriangleMesh rounded_for_stl(const TriangleMesh& mesh);

}  // namespace zomefab
