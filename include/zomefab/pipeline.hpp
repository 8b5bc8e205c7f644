// Whole jobs as the command line runs them: a function from options to the files of an output
// folder (and the figures behind them). The command line only parses, calls and writes.
#pragma once
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zomefab/connect.hpp"
#include "zomefab/coverage.hpp"
#include "zomefab/cube_lattice.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/optimize.hpp"
#include "zomefab/partition.hpp"
#include "zomefab/pieces.hpp"
#include "zomefab/pieces_io.hpp"
#include "zomefab/printer.hpp"
#include "zomefab/progress.hpp"
#include "zomefab/seams.hpp"
#include "zomefab/segment_init.hpp"
#include "zomefab/segmentation.hpp"
#include "zomefab/status.hpp"
#include "zomefab/validate.hpp"

namespace zomefab {

struct FrameJobOptions {
  std::filesystem::path model;
  ScaleRequest scale;
  RepairOptions repair;             // what to do with a mesh that is not a closed solid
  CubeLatticeOptions lattice;       // cube part, free region (shell, clearance), translations
  int fallback_rotations = 48;      // orientations tried when no cube fits along the model's axes
  int placement_rotations = 24;     // orientations scored by the energy (optimized runs)
  bool optimize = true;
  bool segments = true;             // SDF segmentation: each large segment gets its own cubes
  SegmentationOptions segmentation;
  SegmentFillOptions segment_fill;
  AnnealOptions anneal;
  std::size_t energy_samples = 4000;   // surface samples in the energy
  std::size_t report_samples = 20000;  // surface samples for the coverage figures
  CoverageOptions coverage;
  double field_voxel_mm = 2.0;  // distance-field voxel (grown for very large models); answers are
                                // exact at any size, finer only speeds up the free-region tests
};

struct FrameJobResult {
  PreparedModel model;
  Frame initial, frame;
  Coverage coverage_before, coverage_after;
  std::optional<AnnealResult> anneal;
  EnergyTerms energy_before, energy_after;
  nlohmann::json report;                                  // report.json
  std::vector<std::pair<std::string, std::string>> files;  // name -> contents, for the folder
};

// Stage messages go to `stage` (one line each), progress of long loops to `progress`.
Result<FrameJobResult> run_frame_job(const FrameJobOptions& options, const ProgressFn& progress = {},
                                     const std::function<void(std::string_view)>& stage = {});

// `zomefab build`: the frame job, then the shell partition (§4), the pieces cut from the shell
// (§5.1) and placed on the printer. The shell thickness is the frame's free-region shell.
struct BuildJobOptions {
  FrameJobOptions frame;
  Printer printer{"ultimaker3", Eigen::Vector3d(215, 215, 200)};
  PartitionOptions partition;     // printer and solid growth are set from the above
  PieceCutOptions cut;            // thickness is set from the frame's shell; voxel 0 = automatic
  OrientationOptions orientation;
  ConnectOptions connect;         // pegs and their directions
  LabelOptions label;             // the number engraved in each piece
  int max_direction_changes = 100; // direction changes the order search may keep (connect.hpp)
  // Cut again, leaning the cuts along the later piece's motion, when pieces cannot slide past
  // their neighbours (see run_build_job). Off: measured on spot at 250 mm, the leaning cut left
  // pieces in two components and the pieces 1.17 % short of the shell (docs/design.md).
  bool lean_cuts = false;
  SeamOptions seams;              // refinement and seam smoothing (max_edge_mm 0, rounds 0: off)
  // Memory the build may use, MB; 0 = 85 % of the machine's physical memory. Checked before any
  // work is done against a model of the build's peak (pieces.hpp: kCutBytesPerVoxel per band
  // voxel and kBuildBytesPerSurfaceMm2 per mm² of surface): a model that cannot fit at the
  // requested voxel is refused up front with the voxel that fits, one whose surface alone does
  // not fit is refused whatever the voxel.
  double max_memory_mb = 0;
};

// The memory a build may use (MB): options.max_memory_mb, or 85 % of physical memory.
double build_memory_limit_mb(const BuildJobOptions& options);

struct BuildJobResult {
  FrameJobResult frame;
  SurfacePartition partition;
  // The surface the partition labels and the cut follows: the model refined and its seams
  // smoothed (seams.hpp); partition.triangle_label indexes its triangles, not the model's.
  TriangleMesh partition_mesh;
  SeamTortuosity seam_tortuosity;
  CutResult cut;                      // piece meshes moved into `pieces`
  std::vector<PrintedPiece> pieces;  // with their pegs fused in
  AssemblyOrder order;
  bool coverable_partition = false;  // the partition kept every piece coverable by one push
  // Separate parts of the model the frame does not reach (a lid): their landings (no ball),
  // added to the frame's for the partition; their pieces have no peg and are glued.
  int loose_part_landings = 0;
  bool recut = false;        // the shell was cut a second time with cuts along the motion
  double recut_seconds = 0;
  int recut_unplaced_before = 0;  // pieces the exact order left out after the first cut
  std::string recut_failure;      // why the second cut was not kept (empty: kept or not tried)
  // Pieces joined because they were interlocked ("piece_04 into piece_03": names before joining).
  std::vector<std::string> joined_pieces;
  double join_seconds = 0;
  std::string join_failure;       // why the last joining was not kept (empty: kept or not tried)
  // Each round of joining, for where its time goes (report.json "joining_rounds").
  struct JoiningRound {
    int pairs = 0;              // pairs joined this round
    int pieces = 0;             // pieces the joined cut gave (0: it failed)
    int pieces_as_before = 0;   // of which the same solid as before, vertex for vertex
    double cut_seconds = 0, plan_seconds = 0;
    bool band_reused = false;   // the cut took the first cut's band (CutBandCache)
    int labels_reused = 0;      // labels whose pieces it took from the cut before (same field and mask)
    int unplaced_before = 0, unplaced_after = -1;  // -1: no plan (the cut failed)
    bool kept = false;
  };
  std::vector<JoiningRound> join_rounds;
  // What the connectors could not do (pieces with one peg or none, a sweep that touches the
  // frame, pieces left out of the order), one line each; written to report.json.
  std::vector<std::string> connect_problems;
  PiecesSummary summary;
  nlohmann::json report;                                  // report.json (frame + build)
  std::vector<std::pair<std::string, std::string>> files;  // frame files + pieces
};

Result<BuildJobResult> run_build_job(const BuildJobOptions& options, const ProgressFn& progress = {},
                                     const std::function<void(std::string_view)>& stage = {});

// The build's figures as the lines `zomefab build` prints after the frame's (pieces, shell,
// pegs), from its report.
std::string build_summary(const BuildJobResult& result, const BuildJobOptions& options);

// Writes `files` into a staging folder beside `dir` and moves it into place (replacing an
// existing folder only with `replace`); with `validate`, the staged folder is first checked as
// `zomefab validate` checks it, and a folder that fails is not written (kInternal: the
// problems, one per line). The validator's report when it ran. Each file's bytes are freed once
// written (pass them with std::move): at 2 m they are GBs the validation need not sit beside.
Result<std::optional<ValidationReport>> write_folder(const std::filesystem::path& dir, bool replace,
                                                     std::vector<std::pair<std::string, std::string>> files, bool validate,
                                                     const std::function<void(std::string_view)>& stage = {});

// Drops what a finished build holds beside its files (the pieces' meshes, the partition's
// surface), keeping the pieces' names and figures: what `files` says is all a caller writes.
// At 2 m these were GBs held through the writing and the validation.
void release_meshes(BuildJobResult& result);

// Peak resident memory of this process so far, MB.
double peak_memory_mb();

}  // namespace zomefab
