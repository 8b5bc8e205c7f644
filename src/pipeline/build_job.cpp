// `zomefab build`: frame, partition, pieces. Every stage's time and the peak memory after it go
// into report.json's "build" section; the figures docs/results.md tabulates come from there.
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "zomefab/coverage.hpp"
#include "zomefab/pipeline.hpp"

namespace zomefab {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// The `count` most tortuous seams: the two pieces (labels), length, tortuosity and a point
// half way along, to find them on the model.
nlohmann::json worst_seams(const SeamTortuosity& t, std::size_t count) {
  std::vector<const SeamCurve*> order;
  for (const SeamCurve& c : t.seams) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(), [](const SeamCurve* a, const SeamCurve* b) { return a->tortuosity > b->tortuosity; });
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min(count, order.size()); ++i) {
    const SeamCurve& c = *order[i];
    out.push_back({{"labels", {c.label_a, c.label_b}}, {"length_mm", c.length_mm}, {"tortuosity", c.tortuosity},
                   {"at_mm", c.points.empty() ? vec3(Eigen::Vector3d::Zero()) : vec3(c.points[c.points.size() / 2])}});
  }
  return out;
}
}  // namespace

double peak_memory_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

Result<BuildJobResult> run_build_job(const BuildJobOptions& o, const ProgressFn& progress,
                                     const std::function<void(std::string_view)>& stage) {
  const auto say = [&](const std::string& s) {
    if (stage) stage(s);
  };
  const auto t0 = Clock::now();
  BuildJobResult out;
  const double thickness = o.frame.lattice.free_region.shell_thickness_mm;
  FrameJobOptions fo = o.frame;
  fo.coverage.shell_thickness_mm = thickness;
  auto frame = run_frame_job(fo, progress, stage);
  if (!frame) return frame.error();
  out.frame = std::move(*frame);
  const double t_frame = since(t0), mem_frame = peak_memory_mb();
  const TriangleMesh& mesh = out.frame.model.mesh;

  // Partition: labels are the frame's peg landings.
  const auto t1 = Clock::now();
  say("partitioning the surface");
  const SurfaceRaycaster rays(mesh);
  const std::vector<PegLanding> landings = peg_landings(out.frame.frame, rays, fo.coverage);
  PartitionOptions po = o.partition;
  po.printer = o.printer;
  po.solid_growth_mm = thickness;
  po.orientation = o.orientation;
  // Seams (seams.hpp): the partition runs on the model refined to short edges, then its seams
  // are smoothed; the cut follows that surface (out.partition_mesh).
  auto seamed = partition_with_smooth_seams(mesh, landings, po, o.seams);
  if (!seamed) return seamed.error();
  out.partition = std::move(seamed->partition);
  out.partition_mesh = std::move(seamed->mesh);
  out.seam_tortuosity = std::move(seamed->tortuosity);
  if (!out.partition.problems.empty()) {
    std::string list;
    for (const auto& p : out.partition.problems) list += "\n  " + p;
    return make_error(ErrorCode::kTooSmall, fmt::format("the shell cannot be cut into pieces that fit {} ({} problem(s)):{}",
                                                        o.printer.name, out.partition.problems.size(), list));
  }
  const double t_partition = since(t1), mem_partition = peak_memory_mb();

  // Pieces.
  const auto t2 = Clock::now();
  PieceCutOptions co = o.cut;
  co.thickness_mm = thickness;
  say(fmt::format("cutting {} pieces from the shell", out.partition.pieces));
  auto cut = cut_pieces(out.partition_mesh, out.partition.triangle_label, out.partition.pieces, co);
  if (!cut) return cut.error();
  out.cut = std::move(*cut);
  const double t_cut = since(t2), mem_cut = peak_memory_mb();

  const auto t3 = Clock::now();
  say("placing the pieces on the printer");
  const int n = static_cast<int>(out.cut.pieces.size());
  std::vector<std::string> bad;
  for (int i = 0; i < n; ++i) {
    CutPiece& c = out.cut.pieces[static_cast<std::size_t>(i)];
    PrintedPiece p;
    p.name = piece_name(i, n);
    p.label = c.label;
    p.landing = out.partition.labels[static_cast<std::size_t>(c.label)];
    p.volume_mm3 = c.volume_mm3;
    p.outer_area_mm2 = c.outer_area_mm2;
    p.print = best_print_orientation(c.mesh, o.printer, o.orientation);
    if (!c.closed_manifold || c.components != 1)
      bad.push_back(fmt::format("{}: the cut solid is not one closed manifold ({} components)", p.name, c.components));
    if (!p.print.fits)
      bad.push_back(fmt::format("{}: {:.1f} x {:.1f} x {:.1f} mm does not fit {}", p.name, p.print.extent_mm.x(), p.print.extent_mm.y(),
                                p.print.extent_mm.z(), o.printer.name));
    p.assembled = std::move(c.mesh);
    out.pieces.push_back(std::move(p));
    report(progress, "orientation", static_cast<double>(i + 1) / n);
  }
  if (!bad.empty()) {
    std::string list;
    for (const auto& b : bad) list += "\n  " + b;
    return make_error(ErrorCode::kInvalidMesh, fmt::format("{} piece(s) failed:{}", bad.size(), list));
  }
  const double t_orient = since(t3);

  out.summary.printer = o.printer;
  out.summary.thickness_mm = thickness;
  out.summary.kerf_mm = co.kerf_mm;
  out.summary.voxel_mm = out.cut.voxel_mm;
  out.summary.model_volume_mm3 = analyze_mesh(mesh).signed_volume;
  out.summary.shell_volume_mm3 = out.cut.shell_volume_mm3;
  out.summary.outer_hausdorff_mm = out.cut.outer_hausdorff_mm;
  out.summary.kerf_volume_mm3 = co.kerf_mm * thickness * out.partition.seam_length_mm;

  const auto t4 = Clock::now();
  say("writing the pieces");
  out.files = out.frame.files;
  for (const PrintedPiece& p : out.pieces) out.files.emplace_back(piece_file(p), piece_stl(p));
  const nlohmann::json pj = pieces_json(out.pieces, out.summary);
  out.files.emplace_back("pieces.json", pj.dump(1));
  const std::string three_mf = assembled_3mf(out.pieces);
  if (three_mf.empty()) return make_error(ErrorCode::kIo, "could not write the 3MF (libzip failed)");
  out.files.emplace_back("assembled.3mf", three_mf);
  const double t_write = since(t4);

  double largest = 0, support = 0, pieces_volume = 0;
  Eigen::Vector3d largest_extent = Eigen::Vector3d::Zero();
  for (const PrintedPiece& p : out.pieces) {
    support += p.print.support_area_mm2;
    pieces_volume += p.volume_mm3;
    if (p.print.extent_mm.maxCoeff() > largest) largest = p.print.extent_mm.maxCoeff(), largest_extent = p.print.extent_mm;
  }
  out.report = out.frame.report;
  out.report["command"] = "build";
  out.report["build"] = {
      {"printer", {{"name", o.printer.name}, {"build_mm", vec3(o.printer.build_mm)}}},
      {"pieces", out.pieces.size()},
      {"largest_piece_extent_mm", vec3(largest_extent)},
      {"support_area_mm2", support},
      {"seam_length_mm", out.partition.seam_length_mm},
      {"seam_tortuosity", {{"median", out.seam_tortuosity.median}, {"max", out.seam_tortuosity.max},
                           {"length_weighted_mean", out.seam_tortuosity.length_weighted_mean},
                           {"seams", out.seam_tortuosity.seams.size()}, {"sigma_mm", o.seams.measure.sigma_mm},
                           {"worst", worst_seams(out.seam_tortuosity, 3)}}},
      {"seam_surface", {{"max_edge_mm", o.seams.max_edge_mm}, {"triangles", out.partition_mesh.triangles.size()}, {"split_edges", seamed->split_edges},
                        {"teeth_relabelled", seamed->teeth_removed}, {"smoothed_vertices", seamed->smoothing.moved_vertices}, {"largest_move_mm", seamed->smoothing.largest_move_mm},
                        {"largest_deviation_mm", seamed->smoothing.largest_deviation_mm}, {"reverted_vertices", seamed->reverted_vertices},
                        {"timing_s", {{"refine", seamed->seconds_refine}, {"partition", seamed->seconds_partition}, {"smooth", seamed->seconds_smooth}}}}},
      {"partition_rounds", out.partition.rounds},
      {"peg_landings", landings.size()},
      {"volume_mm3", {{"model", out.summary.model_volume_mm3}, {"shell", out.cut.shell_volume_mm3}, {"pieces", pieces_volume}}},
      {"shell_fraction_of_model", out.cut.shell_volume_mm3 / out.summary.model_volume_mm3},
      {"pieces_fraction_of_shell", pieces_volume / out.cut.shell_volume_mm3},
      {"kerf_volume_mm3", out.summary.kerf_volume_mm3},
      {"pieces_and_kerf_fraction_of_shell", (pieces_volume + out.summary.kerf_volume_mm3) / out.cut.shell_volume_mm3},
      {"outer_hausdorff_mm", out.cut.outer_hausdorff_mm},
      {"seam_hausdorff_mm", out.cut.seam_hausdorff_mm},
      {"thin_feature_hausdorff_mm", out.cut.thin_feature_hausdorff_mm},
      {"outer_hausdorff_at_mm", {out.cut.outer_hausdorff_at.x(), out.cut.outer_hausdorff_at.y(), out.cut.outer_hausdorff_at.z()}},
      {"outer_hausdorff_side", out.cut.outer_hausdorff_on_input ? "input point far from the pieces" : "piece vertex far from the input"},
      {"voxel_mm", out.cut.voxel_mm},
      {"min_feature_mm", co.min_feature_mm},
      {"snapped_vertices", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), std::size_t{0}, [](std::size_t a, const CutPiece& c) { return a + c.snapped_vertices; })},
      {"self_intersecting_pairs", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), std::size_t{0}, [](std::size_t a, const CutPiece& c) { return a + c.self_intersections; })},
      {"thin_walls_thickened", {{"triangles", out.cut.thin_wall_triangles}, {"area_mm2", out.cut.thin_wall_area_mm2}}},
      {"narrow_gaps_widened", {{"triangles", out.cut.thin_gap_triangles}, {"area_mm2", out.cut.thin_gap_area_mm2}}},
      {"kerf_mm", co.kerf_mm},
      {"thickness_mm", thickness},
      {"timing_s", {{"frame", t_frame}, {"partition", t_partition}, {"cut", t_cut}, {"orientation", t_orient}, {"write", t_write}, {"total", since(t0)}}},
      // The cut's parts: distance band (and thin features), other-label propagation, fields,
      // meshing (with cleanup, snap and crossing checks), the uncut shell, the Hausdorff measure.
      {"cut_timing_s",
       {{"band", out.cut.seconds.band}, {"other_label", out.cut.seconds.other_label}, {"fields", out.cut.seconds.fields},
        {"meshing", out.cut.seconds.meshing}, {"shell", out.cut.seconds.shell}, {"hausdorff", out.cut.seconds.hausdorff}}},
      {"peak_memory_mb", {{"frame", mem_frame}, {"partition", mem_partition}, {"cut", mem_cut}, {"total", peak_memory_mb()}}},
  };
  for (auto& [name, text] : out.files)
    if (name == "report.json") text = out.report.dump(1);
  return out;
}

}  // namespace zomefab
