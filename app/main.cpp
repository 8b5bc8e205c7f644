// zomefab: the command line. Thin: parses options, calls the library, prints and writes.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "zomefab/cube_lattice.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/io.hpp"
#include "zomefab/mesh.hpp"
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
    return [this](std::string_view stage, double f) {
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
    done();
    if (on_) fmt::print(stderr, "  {}\n", text);
  }
  void done() {
    if (open_) fmt::print(stderr, "\n");
    open_ = false;
    pct_ = -1;
  }

 private:
  bool on_;
  bool open_ = false;
  std::string stage_;
  int pct_ = -1;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json report_json(const MeshReport& r) {
  return {{"triangles", r.triangles},
          {"vertices", r.vertices},
          {"components", r.components},
          {"open_edges", r.open_edges},
          {"nonmanifold_edges", r.nonmanifold_edges},
          {"nonmanifold_vertices", r.nonmanifold_vertices},
          {"signed_volume", r.signed_volume},
          {"bbox_min", {r.bbox.min().x(), r.bbox.min().y(), r.bbox.min().z()}},
          {"bbox_max", {r.bbox.max().x(), r.bbox.max().y(), r.bbox.max().z()}}};
}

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
  auto mesh = read_mesh(path);
  if (!mesh) return fail(mesh.error());
  const MeshReport r = analyze_mesh(*mesh);
  fmt::print("{}\n{}", path, format_report(r));
  return check_usable(r) ? 0 : kExitBadInput;
}

struct FrameArgs {
  std::string model, out;
  ScaleOptions scale;
  std::string cube = "B0";
  double shell = FreeRegionSpec{}.shell_thickness_mm;
  double clearance = FreeRegionSpec{}.clearance_mm;
  int offset_steps = CubeLatticeOptions{}.offset_steps;
  int rotations = 48;
  bool force = false, quiet = false;
};

int run_frame(const FrameArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  Progress progress(a.quiet);
  if (!a.scale.height && !a.scale.size)
    return fail(make_error(ErrorCode::kInvalidArgument, "give the size to build: --height MM or --size MM"));
  if (a.shell <= 0 || a.clearance < 0)
    return fail(make_error(ErrorCode::kInvalidArgument, "--shell must be > 0 and --clearance >= 0"));
  // Refuse an existing output folder before doing any work.
  std::error_code ec;
  if (fs::exists(a.out, ec) && !a.force)
    return fail(make_error(ErrorCode::kIo, fmt::format("output folder {} exists; use --force to replace it", a.out)));

  progress.stage("reading " + a.model);
  auto model = prepare_model(a.model, a.scale.request());
  if (!model) return fail(model.error());
  const double t_intake = seconds_since(t0);

  CubeLatticeOptions opt;
  opt.cube_part = a.cube;
  opt.free_region = {a.shell, a.clearance};
  opt.offset_steps = a.offset_steps;
  progress.stage(fmt::format("scaled by {:.6g} (file units to mm); filling with {} cubes", model->scale, a.cube));
  const SurfaceDistance surface(model->mesh);
  auto lattice = cube_lattice_frame(model->mesh, surface, opt, progress.fn());
  if (!lattice && lattice.error().code == ErrorCode::kTooSmall && a.rotations > 1) {
    // No cube fits along the model's own axes: turn the frame (thin models often fit tilted).
    progress.stage(fmt::format("no cube fits along the model's axes; trying {} orientations", a.rotations));
    opt.rotations = spread_rotations(a.rotations);
    opt.offset_steps = std::min(opt.offset_steps, 3);
    lattice = cube_lattice_frame(model->mesh, surface, opt, progress.fn());
  }
  progress.done();
  if (!lattice) {
    if (lattice.error().code != ErrorCode::kTooSmall) return fail(lattice.error());
    // Say the smallest size that works, in the user's own terms.
    const TriangleMesh unit = scaled(model->mesh, 1.0 / model->scale);
    auto min_scale = smallest_scale_for_one_cube(unit, model->scale, opt);
    const auto& box = model->input_report.bbox;
    const Eigen::Vector3d ext = box.max() - box.min();
    std::string hint;
    if (min_scale) {
      hint = a.scale.height ? fmt::format("; the smallest height that holds one {} cube is about {:.0f} mm (--height {:.0f})",
                                          a.cube, std::ceil(ext[static_cast<int>(model->up)] * *min_scale),
                                          std::ceil(ext[static_cast<int>(model->up)] * *min_scale))
                            : fmt::format("; the smallest size that holds one {} cube is about {:.0f} mm (--size {:.0f})",
                                          a.cube, std::ceil(ext.maxCoeff() * *min_scale), std::ceil(ext.maxCoeff() * *min_scale));
    }
    return fail(make_error(ErrorCode::kTooSmall,
                           fmt::format("model too small: {} at this size with shell {:.1f} mm + clearance {:.1f} mm{}",
                                       lattice.error().message, a.shell, a.clearance, hint)));
  }
  const Frame& frame = lattice->frame;
  const double t_frame = seconds_since(t0) - t_intake;

  // Never write a frame the validator would refuse.
  progress.stage("checking the frame");
  const ValidationReport check = validate_frame(frame, &surface);
  if (!check.ok()) {
    fmt::print(stderr, "zomefab: internal error: the frame failed its own check:\n");
    for (const auto& p : check.problems) fmt::print(stderr, "  {}\n", p);
    return kExitInternal;
  }

  progress.stage("writing " + a.out);
  auto out = StagedOutput::begin(a.out, a.force);
  if (!out) return fail(out.error());
  const Bom bom = compute_bom(frame);
  nlohmann::json fj = frame_to_json(frame);
  fj["model"] = {{"source", fs::absolute(a.model).string()},
                 {"file", "model.stl"},
                 {"scale_mm_per_file_unit", model->scale},
                 {"up", axis_name(model->up)},
                 {"flipped_to_outward", model->flipped}};
  Eigen::AlignedBox3d box_mm;
  for (const auto& v : model->mesh.vertices) box_mm.extend(v);
  const double total = seconds_since(t0);
  nlohmann::json report = {
      {"zomefab_version", kVersion},
      {"command", "frame"},
      {"input", {{"path", fs::absolute(a.model).string()}, {"mesh", report_json(model->input_report)}}},
      {"scale", {{"mm_per_file_unit", model->scale},
                 {"up", axis_name(model->up)},
                 {"requested_height_mm", a.scale.height ? nlohmann::json(*a.scale.height) : nlohmann::json(nullptr)},
                 {"requested_size_mm", a.scale.size ? nlohmann::json(*a.scale.size) : nlohmann::json(nullptr)},
                 {"flipped_to_outward", model->flipped},
                 {"size_mm", {box_mm.sizes().x(), box_mm.sizes().y(), box_mm.sizes().z()}}}},
      {"settings", {{"cube", a.cube}, {"shell_thickness_mm", a.shell}, {"clearance_mm", a.clearance},
                    {"offset_steps", opt.offset_steps}, {"orientations_tried", opt.rotations.size()}}},
      {"frame", {{"balls", frame.balls.size()}, {"struts", frame.struts.size()}, {"cubes", lattice->cubes},
                 {"cubes_discarded", lattice->cubes_discarded}, {"translations_tried", lattice->candidates},
                 {"rotation", {{frame.transform.rotation(0, 0), frame.transform.rotation(0, 1), frame.transform.rotation(0, 2)},
                               {frame.transform.rotation(1, 0), frame.transform.rotation(1, 1), frame.transform.rotation(1, 2)},
                               {frame.transform.rotation(2, 0), frame.transform.rotation(2, 1), frame.transform.rotation(2, 2)}}},
                 {"translation_mm", {frame.transform.translation.x(), frame.transform.translation.y(), frame.transform.translation.z()}},
                 {"parts", frame.part_counts()}}},
      {"timing_s", {{"intake", t_intake}, {"frame", t_frame}, {"total", total}}},
  };
  for (auto [name, text] : std::initializer_list<std::pair<const char*, std::string>>{
           {"frame.vZome", vzome_document(frame)},
           {"frame.vef", vef_document(frame)},
           {"frame.json", fj.dump(1)},
           {"bom.csv", bom_csv(bom)},
           {"bom.json", bom_json(bom).dump(1)},
           {"preview.ply", preview_ply(frame)},
           {"model.stl", stl_binary(model->mesh, "zomefab model, millimetres")},
           {"report.json", report.dump(1)}}) {
    if (Status st = out->write(name, text); !st) return fail(st.error());
  }
  if (Status st = out->commit(); !st) return fail(st.error());

  if (!a.quiet) {
    fmt::print("{}: scaled by {:.6g} to {:.0f} x {:.0f} x {:.0f} mm{}\n", a.model, model->scale, box_mm.sizes().x(),
               box_mm.sizes().y(), box_mm.sizes().z(), model->flipped ? " (faces flipped to point outward)" : "");
    std::string parts;
    for (const auto& [name, n] : frame.part_counts()) parts += fmt::format("{}{}×{}", parts.empty() ? "" : " ", n, name);
    fmt::print("frame: {} balls, {} struts ({}), {} cubes; {:.1f} s\n", frame.balls.size(), frame.struts.size(), parts,
               lattice->cubes, total);
    for (const auto& k : bom.kits)
      if (k.kits_needed > 0) fmt::print("kits: {} {} kit(s)\n", k.kits_needed, k.kit);
    fmt::print("wrote {}\n", a.out);
  }
  return 0;
}

int run_validate(const std::string& dir, bool quiet) {
  auto rep = validate_folder(dir);
  if (!rep) return fail(rep.error());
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
    auto* info = app.add_subcommand("info", "Report a mesh's triangles, edges, orientation, volume, size and whether it is usable");
    info->add_option("MODEL", info_path, "Mesh file (OBJ, STL, PLY, OFF)")->required();

    FrameArgs fa;
    auto* frame = app.add_subcommand("frame", "Fill a model with a Zome frame and write it to a folder");
    frame->add_option("MODEL", fa.model, "Mesh file (OBJ, STL, PLY, OFF)")->required();
    fa.scale.add(frame);
    frame->add_option("-o,--output", fa.out, "Output folder (written completely or not at all)")->required();
    frame->add_option("--cube", fa.cube, "Cube edge strut: B0, B1 or B2")->capture_default_str();
    frame->add_option("--shell", fa.shell, "Printed shell thickness in mm")->capture_default_str();
    frame->add_option("--clearance", fa.clearance, "Gap between the shell's inside and any Zome part, mm")->capture_default_str();
    frame->add_option("--offset-steps", fa.offset_steps, "Lattice translations tried per axis")->capture_default_str();
    frame->add_option("--rotations", fa.rotations, "Frame orientations tried when none fits along the model's axes")
        ->capture_default_str();
    frame->add_flag("--force", fa.force, "Replace the output folder if it exists");
    frame->add_flag("-q,--quiet", fa.quiet, "No progress or summary");

    std::string vdir;
    bool vquiet = false;
    auto* validate = app.add_subcommand("validate", "Check an output folder: real parts, holes, collisions, free region, parts list");
    validate->add_option("DIR", vdir, "Output folder of zomefab frame")->required();
    validate->add_flag("-q,--quiet", vquiet, "Print only problems");

    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      const int code = app.exit(e);
      return code == 0 ? 0 : kExitBadInput;
    }
    if (*info) return run_info(info_path);
    if (*frame) return run_frame(fa);
    if (*validate) return run_validate(vdir, vquiet);
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "zomefab: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "zomefab: internal error: {}\n", e.what());
    return kExitInternal;
  }
}
