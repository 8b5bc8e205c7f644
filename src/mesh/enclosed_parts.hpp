// Parts of a clean mesh that lie inside other parts (private to the library; prepare_model).
#pragma once

#include <cstddef>

#include "zomefab/mesh.hpp"

namespace zomefab {

// Removes the parts of a closed, manifold mesh that lie inside another part: a cavity (a model
// hollowed for resin printing), a solid inside a cavity or inside the body (eyes modelled
// within the head). Only the outermost surface is printed and the frame fills the inside, so
// an inner sheet would only put a second wall where the frame goes. Returns how many were
// removed (the mesh is untouched when none). Parts must not cross each other (their union does
// that: repair_mesh). In mesh_repair.cpp.
std::size_t remove_enclosed_parts(TriangleMesh& mesh);

}  // namespace zomefab
