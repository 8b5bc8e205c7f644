// frame.json as `zomefab validate` reads it: JSON (text that is not JSON is nlohmann's, not
// ours, and skipped), frame_from_json, and the frame checks on what it returns (validate_frame,
// without a surface: the free region needs model.stl).
#include <nlohmann/json.hpp>

#include "fuzz_util.hpp"
#include "zomefab/io.hpp"
#include "zomefab/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  const zomefab::Result<zomefab::Frame> frame = zomefab::frame_from_json(j);
  if (!frame) return 0;
  zomefab::FrameChecks checks;
  checks.free_region = false;
  (void)zomefab::validate_frame(*frame, nullptr, checks);
  return 0;
}
