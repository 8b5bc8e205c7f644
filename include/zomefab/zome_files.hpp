// vZome's own files: .vZome (its XML edit history) and .vef (its exchange format), written
// from a Frame and read back (docs/outputs.md). src/io/vzome.cpp, src/io/vef.cpp.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

// What a Zome file says, independent of our Frame type: ball positions and strut end points.
struct ParsedZome {
  std::vector<GVec3> balls;
  std::vector<std::pair<GVec3, GVec3>> struts;
};

// .vZome (vZome's XML edit history) with ShowPoint / JoinPointPair; the origin ball vZome
// starts with is deleted when the frame has no ball there.
std::string vzome_document(const Frame& frame);
// Replays ShowPoint, JoinPointPair, StrutCreation (blue/red/yellow with vzome-axes indices and
// len), SelectManifestation + Delete of a point. Enough to read back what we write and the
// examples of vzome-formats.md.
Result<ParsedZome> parse_vzome(const std::string& xml);

// .vef (vZome Exchange Format 6, golden field; numbers as (φ-coefficient,rational)).
std::string vef_document(const Frame& frame);
Result<ParsedZome> parse_vef(const std::string& text);

}  // namespace zomefab
