// STL output (the pieces). src/io/stl.cpp.
#pragma once
#include <string>

#include "zomefab/mesh.hpp"

namespace zomefab {

// Binary STL with real unit normals (PrusaSlicer refuses zero normals).
std::string stl_binary(const TriangleMesh& mesh, const std::string& header = "zomefab");

}  // namespace zomefab
