// zomefab: the command line. Thin: parses options, calls the library, prints and writes.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "zomefab/coupon.hpp"
#include "zomefab/cube_lattice.hpp"
#include "zomefab/fabrication.hpp"
#include "zomefab/pipeline.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/io.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/peg.hpp"
#include "zomefab/validate.hpp"
#include "zomefab/version.hpp"

namespace fs = std::filesystem;
using namespace zomefab;

namespace {

// Exit codes: 0 done, 1 a check failed (validate), 2 bad input or options, 3 internal error.
constexpr int kExitInvalid = 1, kExitBadInput = 2, kExitInternal = 3;

int fail(const Error& e) {
  fmt::print(stderr, "zomefab: {}\n", e.message);
  return e.code == ErrorCode::kIo || e.code == ErrorCode::kFormat || e.code == ErrorCode::kInvalidMesh ||
                 e.code == ErrorCode::kTooSmall || e.code == ErrorCode::kInvalidArgument
             ? kExitBadInput
             : kExitInternal;
}

// A one-line progress bar on stderr, only on a terminal and never with --quiet.
class Progress {
 public:
  explicit Progress(bool quiet) : on_(!quiet && isatty(fileno(stderr))) {}
  ~Progress() { done(); }
  ProgressFn fn() {
    if (!on_) return {};
    // Called from worker threads too (a stage's pieces side by side): one line at a time.
    return [this](std::string_view stage, double f) {
      const std::lock_guard<std::mutex> lock(mutex_);
      const int pct = static_cast<int>(f * 100);
      if (stage == stage_ && pct == pct_) return;
      stage_ = std::string(stage);
      pct_ = pct;
      fmt::print(stderr, "\r  {:<16} {:3d}%", stage_, pct);
      std::fflush(stderr);
      open_ = true;
    };
  }
  void stage(std::string_view text) {
    const std::lock_guard<std::mutex> lock(mutex_);
    end_line();
    if (on_) fmt::print(stderr, "  {}\n", text);
  }
  void done() {
    const std::lock_guard<std::mutex> lock(mutex_);
    end_line();
  }

 private:
  void end_line() {
    if (open_) fmt::print(stderr, "\n");
    open_ = false;
    pct_ = -1;
  }
  bool on_;
  std::mutex mutex_;
  bool open_ = false;
  std::string stage_;
  int pct_ = -1;
};

struct ScaleOptions {
  std::optional<double> height, size;
  std::string up = "y";
  void add(CLI::App* cmd) {
    cmd->add_option("--height", height, "Scale the model to this height in mm along --up");
    cmd->add_option("--size", size, "Scale the model so its largest extent is this many mm");
    cmd->add_option("--up", up, "The model's up axis: x, y or z")->check(CLI::IsMember({"x", "y", "z"}));
  }
  ScaleRequest request() const { return {height, size, *parse_axis(up)}; }
};

int run_info(const std::string& path) {
  std::vector<std::string> skipped;
  auto mesh = read_mesh(path, &skipped);
  if (!mesh) return fail(mesh.error());
  for (const auto& w : skipped) fmt::print(stderr, "zomefab: warning: {}\n", w);
  MeshReport r = analyze_mesh(*mesh);
  check_self_intersections(*mesh, r);
  fmt::print("{}\n{}", path, format_report(r));
  return check_usable(r) ? 0 : kExitBadInput;
}

struct FrameArgs {
  std::string model, out;
  ScaleOptions scale;
  FrameJobOptions job;
  std::string inventory;
  std::string weights;
  std::string distance = "surface";
  std::string repair = "auto";
  bool no_optimize = false;
  bool no_segments = false;
  bool force = false, quiet = false;
};

// "1,100,1,1" -> weights (dist, reg, val, sim).
Status parse_weights(const std::string& text, EnergyWeights& w) {
  std::array<double, 4> v{};
  std::size_t n = 0, pos = 0;
  while (n < 4 && pos <= text.size()) {
    const auto comma = text.find(',', pos);
    const std::string part = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    try {
      std::size_t used = 0;
      v[n] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(v[n]) || v[n] < 0) throw std::invalid_argument(part);
    } catch (...) {
      return make_error(ErrorCode::kInvalidArgument, "--weights takes four numbers >= 0: dist,reg,val,sim");
    }
    ++n;
    if (comma == std::string::npos) {
      pos = std::string::npos;
      break;
    }
    pos = comma + 1;
  }
  // Four numbers and nothing after them (a fifth is an error, not ignored).
  if (n != 4 || pos != std::string::npos) return make_error(ErrorCode::kInvalidArgument, "--weights takes four numbers >= 0: dist,reg,val,sim");
  w = {v[0], v[1], v[2], v[3]};
  return {};
}

// Checks and completes the frame options shared by `frame` and `build`.
Status prepare_frame_job(FrameArgs& a) {
  if (!a.scale.height && !a.scale.size)
    return make_error(ErrorCode::kInvalidArgument, "give the size to build: --height MM or --size MM");
  const FreeRegionSpec& fr = a.job.lattice.free_region;
  if (!(fr.shell_thickness_mm > 0) || !(fr.clearance_mm >= 0))
    return make_error(ErrorCode::kInvalidArgument, "--shell must be > 0 and --clearance >= 0");
  // Refuse an existing output folder before doing any work.
  std::error_code ec;
  if (fs::exists(a.out, ec) && !a.force)
    return make_error(ErrorCode::kIo, fmt::format("output folder {} exists; use --force to replace it", a.out));
  if (!a.weights.empty())
    if (Status st = parse_weights(a.weights, a.job.anneal.energy.weights); !st) return st;
  a.job.anneal.energy.mode = a.distance == "nodes" ? DistanceMode::kBallToSurface : DistanceMode::kSurfaceToBall;
  if (!a.inventory.empty()) {
    auto inv = parse_inventory(a.inventory);
    if (!inv) return inv.error();
    a.job.anneal.inventory = *inv;
  }
  a.job.repair.mode = *parse_repair_mode(a.repair);  // CLI::IsMember checked the name
  if (!(a.job.repair.alpha_mm >= 0) || !std::isfinite(a.job.repair.alpha_mm))
    return make_error(ErrorCode::kInvalidArgument, "--wrap-alpha must be a number >= 0 (0 = from the model's size)");
  a.job.model = a.model;
  a.job.scale = a.scale.request();
  a.job.optimize = !a.no_optimize;
  a.job.segments = !a.no_segments;
  return {};
}

void print_frame_summary(const FrameArgs& a, const FrameJobResult& r) {
  const Frame& frame = r.frame;
  const auto& m = r.model;
  Eigen::AlignedBox3d box;
  for (const auto& v : m.mesh.vertices) box.extend(v);
  fmt::print("{}: scaled by {:.6g} to {:.0f} x {:.0f} x {:.0f} mm{}\n", a.model, m.scale, box.sizes().x(), box.sizes().y(),
             box.sizes().z(), m.flipped ? " (faces flipped to point outward)" : "");
  if (m.repair.changed) {
    fmt::print("{}: repaired (--repair {}): ", a.model, repair_mode_name(m.repair.mode));
    for (std::size_t i = 0; i < m.repair.steps.size(); ++i) fmt::print("{}{}", i ? "; " : "", m.repair.steps[i]);
    fmt::print("; the result lies within {:.2f} mm of the input (mean {:.2f} mm)\n", m.repair.max_deviation_mm, m.repair.mean_deviation_mm);
  }
  if (m.repaired_self_intersections)
    fmt::print("{}: {} self-intersecting triangle pair(s) repaired (CGAL)\n", a.model, m.repaired_self_intersections);
  std::string parts;
  for (const auto& [name, n] : frame.part_counts()) parts += fmt::format("{}{}×{}", parts.empty() ? "" : " ", n, name);
  fmt::print("frame: {} balls, {} struts ({})\n", frame.balls.size(), frame.struts.size(), parts);
  const Coverage& c0 = r.coverage_before;
  const Coverage& c1 = r.coverage_after;
  if (r.anneal)
    fmt::print("optimized: energy {:.4g} -> {:.4g}; surface to nearest ball p95 {:.1f} -> {:.1f} mm; pegs reach {:.0f}% -> {:.0f}% of the surface; {} proposals in {:.2f} s\n",
               r.energy_before.total, r.energy_after.total, c0.p95, c1.p95, 100 * c0.peg_fraction, 100 * c1.peg_fraction,
               r.anneal->proposals, r.anneal->seconds);
  else
    fmt::print("cube lattice (not optimized): surface to nearest ball p95 {:.1f} mm; pegs reach {:.0f}% of the surface\n", c0.p95,
               100 * c0.peg_fraction);
  if (!a.inventory.empty())
    fmt::print("inventory {}: the frame uses {} of its balls{}\n", a.inventory, frame.balls.size(),
               a.job.anneal.inventory.balls ? fmt::format(" (of {})", *a.job.anneal.inventory.balls) : std::string());
  const Bom bom = compute_bom(frame);
  for (const auto& k : bom.kits)
    if (k.kits_needed > 0) fmt::print("kits: {} {} kit(s)\n", k.kits_needed, k.kit);
}

int run_frame(FrameArgs& a) {
  Progress progress(a.quiet);
  if (Status st = prepare_frame_job(a); !st) return fail(st.error());

  auto result = run_frame_job(a.job, progress.fn(), [&](std::string_view s) { progress.stage(s); });
  progress.done();
  if (!result) return fail(result.error());

  auto written = write_folder(a.out, a.force, std::move(result->files), false, [&](std::string_view s) { progress.stage(s); });
  if (!written) return fail(written.error());
  for (const auto& w : result->model.read_warnings) fmt::print(stderr, "zomefab: warning: {}\n", w);

  if (!a.quiet) {
    print_frame_summary(a, *result);
    fmt::print("wrote {} in {:.1f} s\n", a.out, result->report["timing_s"]["total"].get<double>());
  }
  return 0;
}

// Options of the frame stage, shared by `frame` and `build`.
void add_frame_options(CLI::App* cmd, FrameArgs& fa) {
  cmd->add_option("MODEL", fa.model, "Mesh file (OBJ, STL, PLY, OFF)")->required();
  fa.scale.add(cmd);
  cmd->add_option("-o,--output", fa.out, "Output folder (written completely or not at all)")->required();
  cmd->add_option("--repair", fa.repair,
                  "A mesh that is not a closed solid: auto (clean up, split non-manifold edges, fill holes, join overlapping "
                  "parts; alpha wrap if that fails), wrap (always alpha wrap), none (refuse it)")
      ->check(CLI::IsMember({"auto", "wrap", "none"}))->capture_default_str();
  cmd->add_option("--wrap-alpha", fa.job.repair.alpha_mm,
                  "Alpha wrap's alpha in mm (gaps narrower than this are bridged); 0 = diagonal/250 within 1-4 mm")
      ->capture_default_str();
  cmd->add_option("--cube", fa.job.lattice.cube_part, "Cube edge strut of the initial lattice: B0, B1 or B2")->capture_default_str();
  cmd->add_option("--shell", fa.job.lattice.free_region.shell_thickness_mm, "Printed shell thickness in mm")->capture_default_str();
  cmd->add_option("--clearance", fa.job.lattice.free_region.clearance_mm, "Gap between the shell's inside and any Zome part, mm")
      ->capture_default_str();
  cmd->add_option("--offset-steps", fa.job.lattice.offset_steps, "Lattice translations tried per axis")->capture_default_str();
  cmd->add_option("--rotations", fa.job.fallback_rotations, "Orientations tried when none fits along the model's axes (--no-optimize)")
      ->capture_default_str();
  cmd->add_option("--placements", fa.job.placement_rotations, "Frame orientations scored by the energy (optimized runs)")
      ->capture_default_str();
  cmd->add_flag("--no-optimize", fa.no_optimize, "Keep the cube lattice (the paper's initialization) as it is");
  cmd->add_flag("--no-segments", fa.no_segments, "Do not give the model's SDF segments cubes of their own");
  cmd->add_option("--seed", fa.job.anneal.seed, "Random seed of the optimizer")->capture_default_str();
  cmd->add_option("--t-end", fa.job.anneal.t_end, "Final temperature, > 0 (T starts at --t-init, x0.99 every --cooling-every proposals)")->capture_default_str();
  cmd->add_option("--t-init", fa.job.anneal.t_init, "Initial temperature, > 0")->capture_default_str();
  cmd->add_option("--cooling-every", fa.job.anneal.cooling_every, "Proposals between two coolings (x0.99); more = a longer, better search")
      ->capture_default_str();
  cmd->add_option("--weights", fa.weights, "Energy weights dist,reg,val,sim, each >= 0 (default 1,10,0.1,1; the paper's authors used 1,100,1,1)");
  cmd->add_option("--distance", fa.distance, "Distance term: surface (each surface sample to its nearest ball) or nodes (paper Eq. 2)")
      ->check(CLI::IsMember({"surface", "nodes"}))->capture_default_str();
  cmd->add_option("--n-target", fa.job.anneal.energy.n_target, "Target number of parts (balls + struts); 0 = from the model")
      ->capture_default_str();
  cmd->add_option("--samples", fa.job.energy_samples, "Surface samples in the energy")->capture_default_str();
  cmd->add_option("--inventory", fa.inventory, "Cap the parts: a kit (basic, creator1, basic:N) or a CSV/JSON file of part counts");
  cmd->add_flag("--force", fa.force, "Replace the output folder if it exists");
  cmd->add_flag("-q,--quiet", fa.quiet, "No progress or summary");
}

// Options of the fabrication stage (plates and print estimates), shared by `build` and `estimate`.
struct FabArgs {
  FabricationOptions job;
  double infill_pct = 20;
  bool no_supports = false, no_estimate = false;
  std::string slicer = "prusa-slicer";
  std::optional<std::string> zome_prices;
  void add(CLI::App* cmd) {
    cmd->add_flag("--no-estimate", no_estimate, "Do not slice: plates and report.html, no estimates.json");
    cmd->add_option("--slicer", slicer, "PrusaSlicer to estimate with (a name on PATH or a path)")->capture_default_str();
    cmd->add_option("--layer", job.settings.layer_mm, "Layer height for the estimates and plates, mm")->check(CLI::Range(0.05, 0.6))->capture_default_str();
    cmd->add_option("--infill", infill_pct, "Infill of the pieces, % (the baselines are printed solid and at 20 %)")->check(CLI::Range(0.0, 100.0))->capture_default_str();
    cmd->add_flag("--no-supports", no_supports, "Slice the pieces without support material (a piece with no first layer on the bed then gets it)");
    cmd->add_option("--support-style", job.settings.support_style,
                    "Support towers: snug (follow the overhang: less support and time on shell pieces) or grid (PrusaSlicer's default, projected onto a regular grid)")
        ->check(CLI::IsMember({"snug", "grid"}))->capture_default_str();
    cmd->add_option("--perimeters", job.settings.perimeters, "Perimeters (walls) of every print")->check(CLI::Range(1, 20))->capture_default_str();
    cmd->add_option("--filament-density", job.settings.filament_density, "Filament density, g/cm³ (PLA 1.24)")->check(CLI::Range(0.5, 3.0))->capture_default_str();
    cmd->add_option("--filament-price", job.settings.filament_price_per_kg, "Filament price, USD per kg")->check(CLI::Range(0.0, 1000.0))->capture_default_str();
    cmd->add_option("--filament-diameter", job.settings.filament_diameter_mm, "Filament diameter, mm (0: the printer's; Ultimaker 3 2.85, others 1.75)")
        ->check(CLI::Range(0.0, 3.5))->capture_default_str();
    cmd->add_option("--slice-jobs", job.jobs, "Slicer processes at once (0: one per hardware thread)")->check(CLI::Range(0, 64))->capture_default_str();
    cmd->add_option("--zome-prices", zome_prices, "Zome part prices, USD each: CSV part,usd (part * = every other) or JSON; default $0.38 a part (the paper's Moai)");
  }
  Status prepare() {
    job.settings.infill = infill_pct / 100.0;
    job.settings.supports = !no_supports;
    job.estimate = !no_estimate;
    job.slicer.executable = slicer;
    if (zome_prices) {
      auto prices = read_zome_prices(*zome_prices);
      if (!prices) return prices.error();
      job.prices = *prices;
    }
    // A slicer asked for by path that is not there is a mistake in the options, said up front;
    // a name not on PATH is a warning when the stage runs (the build still writes the rest).
    if (job.estimate && fs::path(slicer).has_parent_path())
      if (auto found = find_slicer(job.slicer); !found) return found.error();
    return {};
  }
};

struct BuildArgs {
  FrameArgs frame;
  BuildJobOptions job;
  std::string printer = "ultimaker3";
  FabArgs fab;
};

int run_build(BuildArgs& b) {
  FrameArgs& a = b.frame;
  Progress progress(a.quiet);
  if (Status st = prepare_frame_job(a); !st) return fail(st.error());
  auto printer = parse_printer(b.printer);
  if (!printer) return fail(printer.error());
  // peg_mesh throws on options that make no peg: refuse them here, as bad options (exit 2).
  for (Color c : {Color::kBlue, Color::kYellow, Color::kRed})
    if (Status st = check_peg_options(c, 1e6, b.job.connect.shape); !st)
      return fail(make_error(ErrorCode::kInvalidArgument, "--peg-clearance: " + st.error().message));
  b.job.printer = *printer;
  b.job.frame = a.job;
  b.job.seams.remove_teeth = b.job.seams.smoothing.rounds > 0;  // --seam-smoothing 0: seams as partitioned
  if (Status st = b.fab.prepare(); !st) return fail(st.error());
  auto result = run_build_job(b.job, progress.fn(), [&](std::string_view s) { progress.stage(s); });
  progress.done();
  if (!result) return fail(result.error());

  std::optional<FabricationResult> fab;
  const auto fabricate = [&](const fs::path& staging) -> Result<std::vector<std::pair<std::string, std::string>>> {
    auto r = run_fabrication_stage(staging, b.fab.job, progress.fn(), [&](std::string_view s) { progress.stage(s); });
    progress.done();
    if (!r) return r.error();
    fab = std::move(*r);
    return std::move(fab->files);  // written, then freed (write_folder)
  };
  release_meshes(*result);
  auto written = write_folder(a.out, a.force, std::move(result->files), true, [&](std::string_view s) { progress.stage(s); }, fabricate, progress.fn());
  progress.done();
  if (!written) return fail(written.error());
  if (fab && !fab->estimate_skipped.empty()) fmt::print(stderr, "zomefab: warning: no print estimates: {}\n", fab->estimate_skipped);
  const ValidationReport& check = **written;
  for (const auto& w : result->frame.model.read_warnings) fmt::print(stderr, "zomefab: warning: {}\n", w);
  for (const auto& w : check.warnings) fmt::print(stderr, "zomefab: warning: {}\n", w);

  if (!a.quiet) {
    print_frame_summary(a, result->frame);
    fmt::print("{}", build_summary(*result, b.job));
    if (fab) fmt::print("{}", fabrication_summary(*fab));
    fmt::print("valid: {} balls, {} struts, {} pieces, {} pegs\n", check.balls, check.struts, check.pieces, check.pegs);
    fmt::print("wrote {} in {:.1f} s ({:.1f} s before the fabrication stage; peak memory {:.0f} MB)\n", a.out,
               result->report["build"]["timing_s"]["total"].get<double>() + (fab ? fab->seconds : 0.0),
               result->report["build"]["timing_s"]["total"].get<double>(), peak_memory_mb());
  }
  return 0;
}

struct EstimateArgs {
  std::string dir;
  FabArgs fab;
  bool quiet = false;
};

// `zomefab estimate DIR`: the fabrication stage again on a built folder, with other settings; the
// folder is rewritten whole (staged, validated, moved into place) or left as it was.
int run_estimate(EstimateArgs& e) {
  Progress progress(e.quiet);
  if (Status st = e.fab.prepare(); !st) return fail(st.error());
  auto files = read_folder_for_fabrication(e.dir);
  if (!files) return fail(files.error());
  std::optional<FabricationResult> fab;
  const auto fabricate = [&](const fs::path& staging) -> Result<std::vector<std::pair<std::string, std::string>>> {
    auto r = run_fabrication_stage(staging, e.fab.job, progress.fn(), [&](std::string_view s) { progress.stage(s); });
    progress.done();
    if (!r) return r.error();
    fab = std::move(*r);
    return std::move(fab->files);  // written, then freed (write_folder)
  };
  auto written = write_folder(e.dir, true, std::move(*files), true, [&](std::string_view s) { progress.stage(s); }, fabricate, progress.fn());
  progress.done();
  if (!written) return fail(written.error());
  if (fab && !fab->estimate_skipped.empty()) fmt::print(stderr, "zomefab: warning: no print estimates: {}\n", fab->estimate_skipped);
  for (const auto& w : (*written)->warnings) fmt::print(stderr, "zomefab: warning: {}\n", w);
  if (!e.quiet && fab) fmt::print("{}wrote {} in {:.1f} s\n", fabrication_summary(*fab), e.dir, fab->seconds);
  return 0;
}

struct CouponArgs {
  std::string out;
  std::optional<std::string> clearances;  // unset: the default list (an empty one is an error)
  bool force = false, quiet = false;
};

int run_coupon(const CouponArgs& a) {
  CouponOptions options;
  if (a.clearances) {
    auto list = parse_clearance_list(*a.clearances);
    if (!list) return fail(list.error());
    options.clearances_mm = *list;
  }
  std::error_code ec;
  if (fs::exists(a.out, ec) && !a.force)
    return fail(make_error(ErrorCode::kIo, fmt::format("output folder {} exists; use --force to replace it", a.out)));
  auto result = run_coupon_job(options);
  if (!result) return fail(result.error());
  auto written = write_folder(a.out, a.force, std::move(result->files), false);
  if (!written) return fail(written.error());
  if (!a.quiet) {
    const auto& c = options.clearances_mm;
    fmt::print("coupon: {} pegs (blue, yellow, red x {} clearance{} {:.2f}{}) on a {:.0f} x {:.0f} mm plate, {:.1f} mm tall{}\n",
               result->pegs.size(), c.size(), c.size() == 1 ? "" : "s", c.front(),
               c.size() == 1 ? std::string(" mm") : fmt::format("..{:.2f} mm", c.back()), result->size_mm.x(), result->size_mm.y(),
               result->size_mm.z(), result->one_solid ? "" : " (overlapping closed shells)");
    fmt::print("wrote {}/coupon.stl and coupon.json; print it, push a ball onto each peg, give the loosest that still holds to `zomefab build --peg-clearance`\n", a.out);
  }
  return 0;
}

int run_validate(const std::string& dir, bool quiet) {
  Progress progress(quiet);
  auto rep = validate_folder(dir, progress.fn());
  progress.done();
  if (!rep) return fail(rep.error());
  for (const auto& w : rep->warnings) fmt::print(stderr, "{}: warning: {}\n", dir, w);
  if (rep->ok()) {
    if (!quiet)
      fmt::print("{}: valid: {} balls, {} struts, {} part pairs checked for collision\n", dir, rep->balls, rep->struts,
                 rep->checked_pairs);
    return 0;
  }
  fmt::print("{}: INVALID ({} problems)\n", dir, rep->problems.size());
  for (const auto& p : rep->problems) fmt::print("  {}\n", p);
  return kExitInvalid;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"zomefab: build a large model from a Zometool frame and a thin printed shell"};
    app.set_version_flag("--version", std::string(kVersion));
    app.require_subcommand(1);

    std::string info_path;
    auto* info = app.add_subcommand("info", "Report a mesh's triangles, edges, orientation, self-intersections, volume, size and whether it is usable");
    info->add_option("MODEL", info_path, "Mesh file (OBJ, STL, PLY, OFF)")->required();

    FrameArgs fa;
    auto* frame = app.add_subcommand("frame", "Fill a model with a Zome frame, optimize it and write it to a folder");
    add_frame_options(frame, fa);

    BuildArgs ba;
    auto* build = app.add_subcommand("build", "Frame, shell and pieces: everything to print and build a model, in one folder");
    add_frame_options(build, ba.frame);
    build->add_option("--printer", ba.printer, "Printer: ultimaker3, prusa-mk4, prusa-mk3s, ender3, bambu-x1, custom:WxDxH (mm) or a JSON file")
        ->capture_default_str();
    build->add_option("--kerf", ba.job.cut.kerf_mm, "Gap between neighbouring pieces, mm")->capture_default_str();
    build->add_option("--voxel", ba.job.cut.voxel_mm, "Voxel of the shell's volume, mm (0, the default: 0.5 mm up to 650 mm, 1/1300 of the largest extent above, at most half the shell, and coarser where the shell would not fit the voxel and memory limits; a size given is used or refused)")
        ->capture_default_str();
    build->add_option("--max-memory", ba.job.max_memory_mb,
                      "Memory the build may use, MB (0: 85 % of this machine's); the build's peak is modelled first (100 bytes a band voxel, 1,000 a mm² of "
                      "surface), and a model that does not fit at --voxel (or at any voxel, or whatever the voxel) is refused before any work")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    build->add_option("--min-feature", ba.job.cut.min_feature_mm,
                      "Thinnest wall and narrowest gap the pieces keep, mm: thinner fins are thickened, narrower cracks widened to it; 0 = off")
        ->capture_default_str();
    build->add_option("--adaptivity", ba.job.cut.adaptivity, "Mesh adaptivity of the pieces, 0..1 (0: every voxel face; more: fewer triangles)")
        ->capture_default_str();
    build->add_option("--min-piece-area", ba.job.partition.min_piece_area_mm2, "Smallest piece kept (outer area, mm²)")->capture_default_str();
    build->add_option("--piece-spacing", ba.job.partition.start_spacing_mm,
                      "The partition starts from pegs at least this far apart, mm (more: fewer, larger pieces, split where they do not fit)")
        ->check(CLI::Range(0.0, 2000.0))
        ->capture_default_str();
    build->add_flag("--join-pieces", ba.job.partition.join_pieces,
                    "Join neighbouring pieces while the union fits the printer and can be put on: fewer, larger pieces (they may "
                    "interlock in the assembly order)");
    build->add_option("--max-normal-spread", ba.job.partition.max_normal_spread_deg,
                      "A piece's surface normals stay within this angle of one direction, degrees (less: smaller, flatter pieces)")
        ->check(CLI::Range(30.0, 180.0))
        ->capture_default_str();
    build->add_option("--peg-clearance", ba.job.connect.shape.clearance_mm,
                      "Gap between a peg's nub and the ball's hole, per side, mm (print `zomefab coupon` to find yours)")
        ->check(CLI::Range(0.0, 0.5))
        ->capture_default_str();
    build->add_option("--peg-max-length", ba.job.connect.max_length_mm, "Longest peg, hole mouth to the shell's inside, mm")
        ->check(CLI::Range(5.0, 200.0))
        ->capture_default_str();
    build->add_flag("--lean-cuts", ba.job.lean_cuts,
                    "When pieces are left out of the order, cut the shell again with their cuts leaning along their motion "
                    "(experimental: kept only when it places more pieces; it placed fewer on the models measured, docs/design.md)");
    build->add_option("--max-pegs", ba.job.connect.max_pegs_per_piece, "Most pegs per piece (all parallel)")
        ->check(CLI::Range(1, 12))
        ->capture_default_str();

    build->add_option("--seam-edge", ba.job.seams.max_edge_mm,
                      "Split the model's edges longer than this (mm, exactly on its surface) before the partition, so seams need not "
                      "zigzag along coarse triangles; 0 = the model's own triangles")
        ->capture_default_str();
    build->add_option("--seam-smoothing", ba.job.seams.smoothing.rounds,
                      "Rounds of seam smoothing: one-triangle teeth are relabelled, then seam vertices slide along the surface (staying within 0.05 mm of it) to straighten the seams; 0 = off (seams as partitioned)")
        ->capture_default_str();
    ba.fab.add(build);

    EstimateArgs ea;
    auto* estimate = app.add_subcommand(
        "estimate", "Plates, print estimates and report.html again on a built folder, with other settings (slices every piece, the baselines and the plates with PrusaSlicer)");
    estimate->add_option("DIR", ea.dir, "Output folder of zomefab build")->required();
    ea.fab.add(estimate);
    estimate->add_flag("-q,--quiet", ea.quiet, "No progress or summary");

    CouponArgs ca;
    auto* coupon = app.add_subcommand(
        "coupon",
        "Write a calibration print (coupon.stl, coupon.json): a peg of each hole colour (rows B, Y, R) for each clearance "
        "(columns, labelled in hundredths of a mm) on a small plate; print it, try a Zome ball on each and give the best as `build --peg-clearance`");
    coupon->add_option("-o,--output", ca.out, "Output folder (written completely or not at all)")->required();
    coupon->add_option("--clearances", ca.clearances, "Gaps per side between peg and hole, mm, comma-separated (1-8 of 0..0.35 in 0.01 steps)")
        ->default_str("0.05,0.10,0.15,0.20,0.25,0.30");
    coupon->add_flag("--force", ca.force, "Replace the output folder if it exists");
    coupon->add_flag("-q,--quiet", ca.quiet, "No summary");
    std::string vdir;
    bool vquiet = false;
    auto* validate = app.add_subcommand("validate", "Check an output folder: real parts, holes, collisions, free region, parts list; pieces, pegs and the assembly order");
    validate->add_option("DIR", vdir, "Output folder of zomefab frame or zomefab build")->required();
    validate->add_flag("-q,--quiet", vquiet, "Print only problems");

    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      const int code = app.exit(e);
      return code == 0 ? 0 : kExitBadInput;
    }
    if (*info) return run_info(info_path);
    if (*frame) return run_frame(fa);
    if (*build) return run_build(ba);
    if (*validate) return run_validate(vdir, vquiet);
    if (*estimate) return run_estimate(ea);
    if (*coupon) return run_coupon(ca);
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "zomefab: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "zomefab: internal error: {}\n", e.what());
    return kExitInternal;
  }
}
