// frame.json, the project's exact record of a frame (docs/outputs.md). src/io/frame_json.cpp.
#pragma once
#include <nlohmann/json.hpp>

#include "zomefab/frame.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

// frame.json: exact coordinates, the transform to millimetres, every ball in mm, every strut's
// part and holes, the free-region settings and part geometry the frame was built for.
nlohmann::json frame_to_json(const Frame& frame);
Result<Frame> frame_from_json(const nlohmann::json& j);

}  // namespace zomefab
