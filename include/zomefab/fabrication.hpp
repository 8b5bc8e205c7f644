// The fabrication stage, run on a built folder (by `zomefab build` before its folder is moved
// into place, and by `zomefab estimate DIR` on an existing one): the pieces packed onto print
// plates (plates/, plates.json), and print estimates from PrusaSlicer for ZomeFab's pieces and
// for the usual ways of printing the model, with the Zome parts' cost (estimates.json).
// src/pipeline/fabrication_job.cpp.
#pragma once
#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zomefab/baseline.hpp"
#include "zomefab/costs.hpp"
#include "zomefab/plates.hpp"
#include "zomefab/progress.hpp"
#include "zomefab/slicer.hpp"
#include "zomefab/status.hpp"
#include "zomefab/validate.hpp"

namespace zomefab {

struct FabricationOptions {
  PrintSettings settings;
  SlicerRun slicer;
  bool estimate = true;          // false (--no-estimate): plates only, no slicing
  int jobs = 0;                  // slicer processes at once; 0: one per hardware thread
  ZomePrices prices;
  AssemblyRates assembly;
  double plate_spacing_mm = 6.0, plate_margin_mm = 3.0;
};

// One sliced file.
struct SlicedFile {
  std::string name;          // piece name, "solid_03", "plate_01"
  SliceFigures figures;
  bool supports = true;      // sliced with supports (a piece sliced without them that had no first layer is retried with them)
  double volume_mm3 = 0;     // the file's solid (cut parts)
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();
};

struct FabricationResult {
  Printer printer;
  std::vector<Plate> plates;
  std::vector<std::string> piece_names;
  // Lower bounds by area: the model's outer surface over half the build volume's surface (no
  // piece can carry more), and the pieces' footprints over the bed.
  int pieces_lower_bound = 0, plates_lower_bound = 0;
  bool estimated = false;            // estimates.json written
  std::string estimate_skipped;      // why not (slicer missing), empty when estimated or not asked
  std::vector<SlicedFile> pieces, solid_parts, infill20_parts, plate_slices;
  PlaneCutGrid grid;
  double model_volume_mm3 = 0;
  SavingsSummary summary;
  nlohmann::json estimates;          // estimates.json
  double seconds = 0, slicing_seconds = 0;
  std::array<double, 4> slice_task_seconds{};  // pieces, solid, infill20, plates: their slices' wall times summed
  std::vector<std::pair<std::string, std::string>> files;  // plates/*.3mf, plates.json, estimates.json
};

// Reads pieces.json, pieces/*.stl, model.stl, report.json and bom.json from `dir`.
Result<FabricationResult> run_fabrication_job(const std::filesystem::path& dir, const FabricationOptions& options,
                                              const ProgressFn& progress = {},
                                              const std::function<void(std::string_view)>& stage = {});

// The stage as `build` and `estimate` run it on a staged folder: run_fabrication_job, its files
// written into `staging`, then the report (report.hpp) made from the folder as it now is;
// `files` then holds both, for write_folder to write again (the same bytes).
Result<FabricationResult> run_fabrication_stage(const std::filesystem::path& staging, const FabricationOptions& options,
                                                const ProgressFn& progress = {},
                                                const std::function<void(std::string_view)>& stage = {});

// The lines `zomefab build` and `zomefab estimate` print: plates, and the summary table.
std::string fabrication_summary(const FabricationResult& result);

// write_folder (pipeline.hpp) with a step run on the staged folder once its files are in: the
// files it returns are added before the folder is validated and moved into place (the
// fabrication stage slices the pieces as written). An error from the step: nothing is written.
// `progress` is passed to the validation.
using StagedStep = std::function<Result<std::vector<std::pair<std::string, std::string>>>(const std::filesystem::path& staging)>;
Result<std::optional<ValidationReport>> write_folder(const std::filesystem::path& dir, bool replace,
                                                     std::vector<std::pair<std::string, std::string>> files, bool validate,
                                                     const std::function<void(std::string_view)>& stage, const StagedStep& before_commit,
                                                     const ProgressFn& progress = {});

// Every file of an existing output folder (relative name -> bytes) but those the fabrication stage
// writes (plates/, plates.json, estimates.json, report.html, report/): what `zomefab estimate`
// writes back with new ones.
Result<std::vector<std::pair<std::string, std::string>>> read_folder_for_fabrication(const std::filesystem::path& dir);

}  // namespace zomefab
