// Files a Zome builder and a script can use: vZome, VEF, frame JSON, parts list, preview, STL.
// Every format is documented in docs/outputs.md. Writers return text/bytes (pure functions);
// the output folder is written through StagedOutput so that it is complete or absent.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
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

// frame.json: exact coordinates, the transform to millimetres, every ball in mm, every strut's
// part and holes, the free-region settings and part geometry the frame was built for.
nlohmann::json frame_to_json(const Frame& frame);
Result<Frame> frame_from_json(const nlohmann::json& j);

// Parts list.
struct BomLine {
  std::string part;  // "ball", "B0", ...
  int count = 0;
  double unit_weight_g = 0;
};
struct KitCoverage {
  std::string kit;
  int kits_needed = 0;  // how many of this kit cover the whole frame
  std::vector<std::pair<std::string, int>> missing_from_one;  // what one kit lacks
};
struct Bom {
  std::vector<BomLine> lines;  // ball first, then struts in catalogue order; zero counts omitted
  double total_weight_g = 0;
  int balls = 0, struts = 0;
  std::vector<KitCoverage> kits;  // Basic and Creator 1
};
Bom compute_bom(const Frame& frame);
std::string bom_csv(const Bom& bom);
nlohmann::json bom_json(const Bom& bom);

// A colour preview of balls (white) and struts (blue/yellow/red) in model millimetres,
// as an ASCII PLY with per-vertex colours.
std::string preview_ply(const Frame& frame);

// Binary STL with real unit normals (PrusaSlicer refuses zero normals).
std::string stl_binary(const TriangleMesh& mesh, const std::string& header = "zomefab");

// An output folder that is complete or not written: files go into a hidden staging folder
// beside the target, and commit() moves it into place (replacing an existing folder only
// when `replace` is set). If commit() is never called the staging folder is removed.
class StagedOutput {
 public:
  static Result<StagedOutput> begin(const std::filesystem::path& target, bool replace);
  StagedOutput(StagedOutput&&) noexcept;
  StagedOutput& operator=(StagedOutput&&) noexcept;
  ~StagedOutput();
  Status write(const std::string& relative_name, const std::string& contents);
  Status commit();
  const std::filesystem::path& staging() const { return staging_; }

 private:
  StagedOutput(std::filesystem::path target, std::filesystem::path staging, bool replace);
  std::filesystem::path target_, staging_;
  bool replace_ = false;
  bool committed_ = false;
};

Result<std::string> read_text_file(const std::filesystem::path& path);

}  // namespace zomefab
