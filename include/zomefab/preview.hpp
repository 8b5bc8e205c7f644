// preview.ply: the frame in colour for any mesh viewer. src/io/preview.cpp.
#pragma once
#include <string>

#include "zomefab/frame.hpp"

namespace zomefab {

// A colour preview of balls (white) and struts (blue/yellow/red) in model millimetres,
// as an ASCII PLY with per-vertex colours.
std::string preview_ply(const Frame& frame);

}  // namespace zomefab
