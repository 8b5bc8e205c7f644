#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <map>

#include "zomefab/energy.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/io.hpp"
#include "zomefab/pipeline.hpp"
#include "zomefab/surface_samples.hpp"
#include "zomefab/validate.hpp"
#include "zomefab/version.hpp"

namespace zomefab {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json matrix(const Eigen::Matrix3d& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

nlohmann::json mesh_json(const MeshReport& r) {
  return {{"triangles", r.triangles},
          {"vertices", r.vertices},
          {"components", r.components},
          {"open_edges", r.open_edges},
          {"nonmanifold_edges", r.nonmanifold_edges},
          {"nonmanifold_vertices", r.nonmanifold_vertices},
          {"signed_volume", r.signed_volume},
          // null: not checked (the mesh is not a closed, manifold, consistently oriented one)
          {"self_intersecting_pairs", r.self_intersections_checked ? nlohmann::json(r.self_intersecting_pairs) : nlohmann::json(nullptr)},
          {"bbox_min", vec3(r.bbox.min())},
          {"bbox_max", vec3(r.bbox.max())}};
}

nlohmann::json energy_json(const EnergyTerms& e) {
  return {{"dist", e.dist}, {"reg", e.reg}, {"val", e.val}, {"sim", e.sim}, {"total", e.total}};
}

nlohmann::json coverage_json(const Coverage& c) {
  return {{"distance_to_nearest_ball_mm", {{"mean", c.mean}, {"p95", c.p95}, {"max", c.max}}},
          {"peg_fraction", c.peg_fraction},
          {"peg_landing_points", c.landing_points},
          {"free_holes", c.free_holes}};
}

// Parts per colour and size, valence histogram.
nlohmann::json parts_json(const Frame& f) {
  nlohmann::json parts = nlohmann::json::object();
  for (const auto& [name, n] : f.part_counts()) parts[name] = n;
  std::map<int, int> hist;
  for (int v : f.valence()) ++hist[v];
  nlohmann::json h = nlohmann::json::object();
  for (const auto& [v, n] : hist) h[std::to_string(v)] = n;
  return {{"balls", f.balls.size()}, {"struts", f.struts.size()}, {"parts", parts}, {"valence_histogram", h}};
}

nlohmann::json repair_json(const RepairReport& r) {
  nlohmann::json j = {{"mode", repair_mode_name(r.mode)}, {"changed", r.changed}, {"steps", r.steps}};
  if (!r.changed) return j;
  j.update({{"merged_vertices", r.merged_vertices},
            {"removed_triangles", r.removed_triangles},
            {"split_vertices", r.split_vertices},
            {"holes_filled", r.holes_filled},
            {"largest_hole_filled_mm", r.largest_hole_filled_mm},
            {"parts", r.parts},
            {"parts_dropped", r.parts_dropped},
            {"parts_joined", r.parts_joined},
            {"wrapped", r.wrapped},
            {"max_deviation_mm", r.max_deviation_mm},
            {"mean_deviation_mm", r.mean_deviation_mm}});
  if (r.wrapped) j.update({{"alpha_mm", r.alpha_mm}, {"offset_mm", r.offset_mm}});
  return j;
}

}  // namespace

Result<FrameJobResult> run_frame_job(const FrameJobOptions& o, const ProgressFn& progress,
                                     const std::function<void(std::string_view)>& stage) {
  const auto say = [&](const std::string& s) {
    if (stage) stage(s);
  };
  const auto t0 = Clock::now();
  FrameJobResult out;
  say("reading " + o.model.string());
  auto model = prepare_model(o.model, o.scale, o.repair);
  if (!model) return model.error();
  out.model = std::move(*model);
  const TriangleMesh& mesh = out.model.mesh;
  const double t_intake = since(t0);

  const auto t1 = Clock::now();
  const SurfaceDistance surface(mesh);
  // The fast path of every free-region test: a signed-distance volume with guaranteed bounds
  // (answers equal the exact ones). 1 mm voxels, coarser for very large models so that the
  // volume stays within about 1 GB.
  say("building the distance field");
  Eigen::AlignedBox3d box0;
  for (const auto& v : mesh.vertices) box0.extend(v);
  const double voxel = std::max(o.field_voxel_mm, std::cbrt(box0.volume() / 6e7));
  auto built = DistanceField::build(mesh, voxel);
  if (!built) return built.error();
  const SurfaceSamples samples = sample_surface(mesh, o.energy_samples, 1);
  // The field's bounds hold where OpenVDB's sign is right. A pocket or slit narrower than a voxel
  // (ogre.obj's mouth and eyelids after the repair's union) is filled in by its flood fill, and
  // the field then calls a point deep that is 4 mm from the pocket's wall: the optimizer put
  // balls there and the frame failed its own exact check. Tested where it matters, just inside
  // the surface samples (one and two free-region depths in): a field wrong at any of them is
  // not used (every test is then exact: slower, never wrong).
  const DistanceField* field = &*built;
  std::size_t field_misses = 0;
  {
    const double depth = o.lattice.free_region.depth_mm();
    for (std::size_t i = 0; i < samples.size(); ++i)
      for (double d : {depth, 2 * depth}) {
        const Eigen::Vector3d p = samples.points[i] - d * samples.normals[i];
        const DistanceField::Bounds b = built->bounds(p);
        const double exact = surface.signed_distance(p);
        if (exact < b.lower - 1e-6 || exact > b.upper + 1e-6) ++field_misses;
      }
    if (field_misses > 0) {
      say(fmt::format("the distance field disagrees with the exact distance at {} of {} test points (a pocket narrower than "
                      "its {:.1f} mm voxels): exact distances only",
                      field_misses, 2 * samples.size(), voxel));
      field = nullptr;
    }
  }
  const double t_field = since(t1);
  const FreeRegion region(surface, o.lattice.free_region, field);
  EnergyOptions energy = o.anneal.energy;
  if (energy.n_target <= 0) energy.n_target = default_n_target(samples.area, energy.d_norm_mm);

  // Initial frame: the paper's cube lattice. Optimized runs also choose the frame's orientation,
  // scoring each candidate's best lattice by the energy; plain runs keep the model's axes.
  CubeLatticeOptions lattice = o.lattice;
  lattice.field = field;
  const PartLocator parts(mesh);  // a frame in each separate part of the model
  lattice.parts = &parts;
  if (o.optimize && o.placement_rotations > 1) lattice.rotations = spread_rotations(o.placement_rotations);
  say(fmt::format("scaled by {:.6g} (file units to mm); filling with {} cubes in {} orientation(s)", out.model.scale,
                  lattice.cube_part, lattice.rotations.size()));
  std::optional<CubeLatticeResult> best;
  double best_energy = 0;
  int tried = 0, orientations_with_cubes = 0;
  for (std::size_t r = 0; r < lattice.rotations.size(); ++r) {
    CubeLatticeOptions one = lattice;
    one.rotations = {lattice.rotations[r]};
    auto cand = cube_lattice_frame(mesh, surface, one);
    tried += one.offset_steps * one.offset_steps * one.offset_steps;
    report(progress, "placement", static_cast<double>(r + 1) / static_cast<double>(lattice.rotations.size()));
    if (!cand) {
      if (cand.error().code != ErrorCode::kTooSmall) return cand.error();
      continue;
    }
    ++orientations_with_cubes;
    const double e = frame_energy(cand->frame, samples, region, energy).total;
    if (!best || e < best_energy) {
      best = std::move(*cand);
      best->rotation_index = static_cast<int>(r);
      best_energy = e;
    }
  }
  if (!best && o.fallback_rotations > 1 && lattice.rotations.size() < 2) {
    say(fmt::format("no cube fits along the model's axes; trying {} orientations", o.fallback_rotations));
    lattice.rotations = spread_rotations(o.fallback_rotations);
    lattice.offset_steps = std::min(lattice.offset_steps, 3);
    auto cand = cube_lattice_frame(mesh, surface, lattice, progress);
    if (cand) best = std::move(*cand);
    else if (cand.error().code != ErrorCode::kTooSmall) return cand.error();
  }
  if (!best) {
    // Say the smallest size that works, in the user's own terms.
    say("no cube fits: searching the smallest size that holds one");
    const TriangleMesh unit = scaled(mesh, 1.0 / out.model.scale);
    CubeLatticeOptions search = lattice;
    // A coarser search than the fill itself (the answer is a hint): 12 orientations.
    search.rotations = spread_rotations(12);
    search.field = nullptr;
    search.parts = nullptr;  // of the other mesh; the one-cube search needs none
    auto min_scale = smallest_scale_for_one_cube(unit, out.model.scale, search);
    const auto& box = out.model.input_report.bbox;
    const Eigen::Vector3d ext = box.max() - box.min();
    std::string hint;
    if (min_scale) {
      const bool height = o.scale.height_mm.has_value();
      const double size = std::ceil((height ? ext[static_cast<int>(out.model.up)] : ext.maxCoeff()) * *min_scale);
      hint = fmt::format("; the smallest {} that holds one {} cube is about {:.0f} mm (--{} {:.0f})", height ? "height" : "size",
                         lattice.cube_part, size, height ? "height" : "size", size);
    }
    return make_error(ErrorCode::kTooSmall,
                      fmt::format("model too small: no {} cube fits inside the model's free region at this size with shell "
                                  "{:.1f} mm + clearance {:.1f} mm{}",
                                  lattice.cube_part, lattice.free_region.shell_thickness_mm, lattice.free_region.clearance_mm, hint));
  }
  out.initial = best->frame;
  const double t_place = since(t1) - t_field;
  nlohmann::json segments_json = nullptr;
  if (o.optimize && o.segments) {
    say("segmenting the model (shape diameter function)");
    auto seg = segment_by_sdf(mesh, o.segmentation);
    if (!seg) return seg.error();
    CubeLatticeOptions one = lattice;
    one.rotations = {best->frame.transform.rotation};
    auto filled = fill_segments(best->frame, mesh, surface, *seg, samples, one, o.segment_fill);
    if (!filled) return filled.error();
    out.initial = filled->frame;
    segments_json = {{"segments", seg->count},
                     {"segments_filled", filled->segments_filled},
                     {"balls_added", filled->balls_added},
                     {"pieces_joined", filled->pieces_joined},
                     {"pieces_dropped", filled->pieces_dropped},
                     {"join_struts", filled->join_struts}};
  }
  out.energy_before = frame_energy(out.initial, samples, region, energy);
  const double t_init = since(t1);

  // Optimization.
  const auto t2 = Clock::now();
  out.frame = out.initial;
  if (o.optimize) {
    AnnealOptions anneal = o.anneal;
    // Checked before the schedule's length is computed from them (log of 0 or of a negative ratio).
    if (Status st = check_schedule(anneal); !st) return st.error();
    anneal.energy = energy;
    say(fmt::format("optimizing: N_target {:.0f}, {} proposals scheduled", energy.n_target,
                    static_cast<long long>(std::ceil(std::log(anneal.t_end / anneal.t_init) / std::log(anneal.cooling)) *
                                           anneal.cooling_every)));
    auto r = anneal_frame(out.initial, region, samples, anneal, progress);
    if (!r) return r.error();
    out.frame = r->frame;
    out.anneal = std::move(*r);
    const auto excess = inventory_excess(out.frame, anneal.inventory);
    if (!excess.empty()) {
      std::string what;
      for (const auto& e : excess) what += (what.empty() ? "" : "; ") + e;
      return make_error(ErrorCode::kInvalidArgument, "the frame cannot be brought within the inventory: " + what);
    }
  }
  out.energy_after = frame_energy(out.frame, samples, region, energy);
  const double t_opt = since(t2);

  // Never write a frame the validator would refuse.
  say("checking the frame");
  const auto t3 = Clock::now();
  FrameChecks frame_checks;
  frame_checks.parts = &parts;
  const ValidationReport check = validate_frame(out.frame, &surface, frame_checks);
  if (!check.ok()) {
    std::string what;
    for (std::size_t i = 0; i < std::min<std::size_t>(3, check.problems.size()); ++i) what += "; " + check.problems[i];
    return make_error(ErrorCode::kInvalidFrame, "internal error: the frame failed its own check" + what);
  }
  const double t_check = since(t3);

  say("measuring coverage");
  const auto t4 = Clock::now();
  const SurfaceSamples report_samples = sample_surface(mesh, o.report_samples, 2);
  const SurfaceRaycaster rays(mesh);
  CoverageOptions cov = o.coverage;
  cov.shell_thickness_mm = lattice.free_region.shell_thickness_mm;
  out.coverage_before = measure_coverage(out.initial, report_samples, rays, cov);
  out.coverage_after = o.optimize ? measure_coverage(out.frame, report_samples, rays, cov) : out.coverage_before;
  const double t_cov = since(t4);

  // Files.
  const Frame& frame = out.frame;
  Eigen::AlignedBox3d box_mm;
  for (const auto& v : mesh.vertices) box_mm.extend(v);
  nlohmann::json frame_report = {
      {"optimized", o.optimize},
      {"placement", {{"orientations_scored", lattice.rotations.size()},
                     {"orientations_holding_cubes", orientations_with_cubes},
                     {"chosen_orientation", best->rotation_index},
                     {"rotation", matrix(frame.transform.rotation)},
                     {"translation_mm", vec3(frame.transform.translation)},
                     {"initial_cubes", best->cubes},
                     {"cubes_discarded", best->cubes_discarded},
                     {"model_parts", parts.parts()},
                     {"frame_pieces", frame.component_count()}}},
      {"energy", {{"mode", distance_mode_name(energy.mode)},
                  {"weights", {{"dist", energy.weights.dist}, {"reg", energy.weights.reg}, {"val", energy.weights.val}, {"sim", energy.weights.sim}}},
                  {"d_norm_mm", energy.d_norm_mm},
                  {"n_target", energy.n_target},
                  {"before", energy_json(out.energy_before)},
                  {"after", energy_json(out.energy_after)}}},
      {"segmentation", segments_json},
      {"parts_before", parts_json(out.initial)},
      {"parts_after", parts_json(frame)},
      {"coverage", {{"samples", report_samples.size()},
                    {"peg_reach_mm", cov.peg_reach_mm},
                    {"landing_radius_mm", cov.landing_radius_mm},
                    {"before", coverage_json(out.coverage_before)},
                    {"after", coverage_json(out.coverage_after)}}},
  };
  if (out.anneal) {
    const AnnealResult& a = *out.anneal;
    nlohmann::json moves = nlohmann::json::object();
    for (int k = 0; k < kMoveKinds; ++k) {
      const MoveStats& m = a.moves[static_cast<std::size_t>(k)];
      moves[move_name(static_cast<MoveKind>(k))] = {{"proposed", m.proposed}, {"invalid", m.invalid}, {"accepted", m.accepted}};
    }
    frame_report["annealing"] = {{"seed", o.anneal.seed},
                                 {"t_init", o.anneal.t_init},
                                 {"t_end", o.anneal.t_end},
                                 {"cooling", o.anneal.cooling},
                                 {"cooling_every", o.anneal.cooling_every},
                                 {"proposals", a.proposals},
                                 {"moves", moves}};
  }
  nlohmann::json fj = frame_to_json(frame);
  fj["model"] = {{"source", std::filesystem::absolute(o.model).string()},
                 {"file", "model.stl"},
                 {"scale_mm_per_file_unit", out.model.scale},
                 {"up", axis_name(out.model.up)},
                 {"flipped_to_outward", out.model.flipped},
                 {"repaired_self_intersections", out.model.repaired_self_intersections}};
  fj["optimization"] = frame_report;  // deterministic: no timings in frame.json

  nlohmann::json timing = {{"intake", t_intake}, {"distance_field", t_field}, {"placement", t_place},
                           {"segments", t_init - t_field - t_place}, {"initial_frame", t_init}, {"optimize", t_opt},
                           {"self_check", t_check}, {"coverage", t_cov}, {"total", since(t0)}};
  nlohmann::json fr = frame_report;
  fr["timing_s"] = timing;
  if (out.anneal) {
    fr["annealing"]["seconds"] = out.anneal->seconds;
    fr["annealing"]["proposals_per_second"] = static_cast<double>(out.anneal->proposals) / std::max(1e-9, out.anneal->seconds);
  }
  out.report = {
      {"zomefab_version", kVersion},
      {"command", "frame"},
      {"input", {{"path", std::filesystem::absolute(o.model).string()}, {"mesh", mesh_json(out.model.input_report)}, {"read_warnings", out.model.read_warnings},
                 {"repair", repair_json(out.model.repair)}}},
      {"scale", {{"mm_per_file_unit", out.model.scale},
                 {"up", axis_name(out.model.up)},
                 {"requested_height_mm", o.scale.height_mm ? nlohmann::json(*o.scale.height_mm) : nlohmann::json(nullptr)},
                 {"requested_size_mm", o.scale.size_mm ? nlohmann::json(*o.scale.size_mm) : nlohmann::json(nullptr)},
                 {"flipped_to_outward", out.model.flipped},
                 {"repaired_self_intersections", out.model.repaired_self_intersections},
                 {"size_mm", vec3(box_mm.sizes())}}},
      {"settings", {{"cube", lattice.cube_part},
                    {"shell_thickness_mm", lattice.free_region.shell_thickness_mm},
                    {"clearance_mm", lattice.free_region.clearance_mm},
                    {"offset_steps", lattice.offset_steps},
                    {"translations_tried", tried},
                    {"distance_field", {{"voxel_mm", voxel}, {"test_points", 2 * samples.size()}, {"misses", field_misses}, {"used", field != nullptr}}}}},
      {"frame", parts_json(frame)},
      {"timing_s", timing},
  };
  const Bom bom = compute_bom(frame);
  out.files = {{"frame.vZome", vzome_document(frame)},
               {"frame.vef", vef_document(frame)},
               {"frame.json", fj.dump(1)},
               {"frame-report.json", fr.dump(1)},
               {"bom.csv", bom_csv(bom)},
               {"bom.json", bom_json(bom).dump(1)},
               {"preview.ply", preview_ply(frame)},
               {"model.stl", stl_binary(mesh, "zomefab model, millimetres")},
               {"report.json", out.report.dump(1)}};
  return out;
}

}  // namespace zomefab
