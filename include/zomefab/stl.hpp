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

}  // namespace zomefab
