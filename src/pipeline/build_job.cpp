// `zomefab build`: frame, partition, pieces. Every stage's time and the peak memory after it go
// into report.json's "build" section; the figures docs/results.md tabulates come from there.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/resource.h>
#include <unistd.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <set>
#include <unordered_map>

#include "connect/fuse_cache.hpp"
#include "mesh/crossings.hpp"
#include "pipeline/pegs_to_fit.hpp"
#include "zomefab/assembly_io.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/mesh_order.hpp"
#include "zomefab/coverage.hpp"
#include "zomefab/labeling_file.hpp"
#include "zomefab/pipeline.hpp"
#include "zomefab/stl.hpp"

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

std::string build_summary(const BuildJobResult& result, const BuildJobOptions& o) {
  const auto& bj = result.report["build"];
  const auto& ext = bj["largest_piece_extent_mm"];
  std::string s = fmt::format("pieces: {} for {} ({:.0f} x {:.0f} x {:.0f} mm build volume); largest {:.0f} x {:.0f} x {:.0f} mm; support {:.0f} mm²; seams {:.1f} m\n",
                              result.pieces.size(), o.printer.name, o.printer.build_mm.x(), o.printer.build_mm.y(), o.printer.build_mm.z(),
                              ext[0].get<double>(), ext[1].get<double>(), ext[2].get<double>(), bj["support_area_mm2"].get<double>(),
                              bj["seam_length_mm"].get<double>() / 1000);
  s += fmt::format("shell: {:.0f} cm³ ({:.1f}% of the solid model's {:.0f} cm³); pieces {:.2f}% of the shell; outer surface within {:.2f} mm of the model\n",
                   bj["volume_mm3"]["shell"].get<double>() / 1000, 100 * bj["shell_fraction_of_model"].get<double>(),
                   bj["volume_mm3"]["model"].get<double>() / 1000, 100 * bj["pieces_fraction_of_shell"].get<double>(),
                   bj["outer_hausdorff_mm"].get<double>());
  const auto& cj = bj["connectors"];
  s += fmt::format("pegs: {} ({} to {} per piece, median {}; longest {:.0f} mm); assembly order of {} pieces checked by sweeping each in\n",
                   cj["pegs"].get<int>(), cj["pegs_per_piece_min"].get<int>(), cj["pegs_per_piece_max"].get<int>(),
                   cj["pegs_per_piece_median"].get<int>(), cj["longest_peg_mm"].get<double>(), cj["pieces_in_order"].get<std::size_t>());
  return s;
}

void release_meshes(BuildJobResult& r) {
  for (PrintedPiece& p : r.pieces) p.assembled = {}, p.printed = {};
  r.partition_mesh = {};
  r.partition.triangle_label = {};
}

double build_memory_limit_mb(const BuildJobOptions& o) {
  if (o.max_memory_mb > 0) return o.max_memory_mb;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? 0.85 * static_cast<double>(pages) * static_cast<double>(page) / 1e6 : 4096.0;
}

namespace {
nlohmann::json joining_rounds_json(const std::vector<BuildJobResult::JoiningRound>& rounds) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rounds)
    a.push_back({{"pairs", r.pairs}, {"pieces", r.pieces}, {"pieces_as_before", r.pieces_as_before}, {"band_reused", r.band_reused}, {"labels_reused", r.labels_reused}, {"cut_seconds", r.cut_seconds},
                 {"plan_seconds", r.plan_seconds}, {"unplaced_before", r.unplaced_before}, {"unplaced_after", r.unplaced_after}, {"kept", r.kept}});
  return a;
}

// Before minutes of frame and partition work: the build must fit the memory limit. What it holds
// at its peak is modelled as the cut's band (kCutBytesPerVoxel a band voxel) and what grows with
// the surface whatever the voxel (kBuildBytesPerSurfaceMm2: the refined surface, the pieces and
// their solids, ray trees and caches through the order search); the band's share must also stay
// under the cut's own voxel limit. The surface area is the input's, scaled (a repair changes it
// by little). Returns the voxel budget for the cut; `note` says when voxel 0 (the default) will
// cut coarser than the voxel the size calls for, to fit.
Result<double> cut_voxel_budget(const BuildJobOptions& o, double thickness, std::string& note) {
  const double limit_mb = build_memory_limit_mb(o);
  const double band_only = std::min(o.cut.max_voxels, limit_mb * 1e6 / kCutBytesPerVoxel);
  Result<TriangleMesh> mesh = read_mesh(o.frame.model);
  if (!mesh) return mesh.error();  // the frame job says it again, with its own context
  const MeshReport r = analyze_mesh(*mesh);
  Result<double> scale = scale_factor(r, o.frame.scale);
  if (!scale || r.has_nan) return band_only;  // the frame job refuses it with the reason
  double area = 0;
  for (const auto& t : mesh->triangles) {
    const auto& v = mesh->vertices;
    const auto n = static_cast<int>(v.size());
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= n || t[1] >= n || t[2] >= n) continue;
    area += 0.5 * (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).norm();
  }
  area *= *scale * *scale;
  const char* whose = o.max_memory_mb > 0 ? ", --max-memory" : ": 85 % of this machine's";
  const double surface_mb = kBuildBytesPerSurfaceMm2 * area / 1e6;
  if (surface_mb >= limit_mb)
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("the shell's {:.2f} m² needs about {:.1f} GB whatever the voxel (the pieces, their solids and the order search; "
                                  "{:.0f} bytes a mm² of surface), more than the {:.1f} GB of memory the build may use{}: a smaller size or more memory",
                                  area / 1e6, surface_mb / 1e3, kBuildBytesPerSurfaceMm2, limit_mb / 1e3, whose));
  const double budget = std::min(o.cut.max_voxels, (limit_mb - surface_mb) * 1e6 / kCutBytesPerVoxel);
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh->vertices) box.extend(v);
  const double extent = mesh->vertices.empty() ? 0.0 : box.sizes().maxCoeff() * *scale;
  const double h = o.cut.voxel_mm > 0 ? o.cut.voxel_mm : default_piece_voxel_mm(extent, thickness);
  const double voxels = piece_band_voxels(area, thickness, h);
  if (voxels <= budget) return budget;
  double fits = h;
  while (piece_band_voxels(area, thickness, fits) > budget && fits < thickness / 2) fits = std::min(thickness / 2, fits * 1.02);
  const bool can = piece_band_voxels(area, thickness, fits) <= budget;
  if (o.cut.voxel_mm == 0 && can) {  // voxel 0: the cut coarsens to fit
    note = fmt::format("the shell's {:.2f} m² at {:.2f} mm voxels would be about {:.3g} voxels, over the limit of {:.3g}: cutting at about {:.2f} mm voxels",
                       area / 1e6, h, voxels, budget, fits);
    return budget;
  }
  const std::string need = fmt::format("the shell's {:.2f} m² at {:.2f} mm voxels is about {:.3g} voxels, {:.1f} GB, and {:.1f} GB more for the rest of the "
                                       "build; the limit is {:.3g} voxels ({:.1f} GB of memory{})",
                                       area / 1e6, h, voxels, voxels * kCutBytesPerVoxel / 1e9, surface_mb / 1e3, budget, limit_mb / 1e3, whose);
  if (!can)
    return make_error(ErrorCode::kInvalidArgument, need + fmt::format("; not even {:.2f} mm voxels (half the shell) fit: a smaller size, a thinner shell or more memory", thickness / 2));
  return make_error(ErrorCode::kInvalidArgument, need + fmt::format("; use --voxel {:.2f} (or --voxel 0 to choose)", std::ceil(fits * 100) / 100));
}
}  // namespace

Result<BuildJobResult> run_build_job(const BuildJobOptions& o, const ProgressFn& progress,
                                     const std::function<void(std::string_view)>& stage) {
  const auto say = [&](const std::string& s) {
    if (stage) stage(s);
  };
  const auto t0 = Clock::now();
  BuildJobResult out;
  const double thickness = o.frame.lattice.free_region.shell_thickness_mm;
  std::string voxel_note;
  Result<double> voxel_budget = cut_voxel_budget(o, thickness, voxel_note);
  if (!voxel_budget) return voxel_budget.error();
  if (!voxel_note.empty()) say(voxel_note);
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
  std::vector<PegLanding> landings = peg_landings(out.frame.frame, rays, fo.coverage);
  // Separate parts the frame does not reach (teapot_newell's lid): pieces of their own, glued
  // to each other, landings a little under half the printer's smallest side apart (the label
  // cost then merges what fits as one).
  {
    const std::vector<PegLanding> loose = loose_part_landings(mesh, landings, 0.4 * o.printer.build_mm.minCoeff());
    out.loose_part_landings = static_cast<int>(loose.size());
    landings.insert(landings.end(), loose.begin(), loose.end());
  }
  PartitionOptions po = o.partition;
  po.printer = o.printer;
  po.solid_growth_mm = thickness;
  po.orientation = o.orientation;
  po.progress = progress;
  // One push must also take each piece past the frame (along one of the 27 normal-test
  // directions or the 62 holes'), tested as the order search tests it (sweep_frame_hits).
  const Frame& zome = out.frame.frame;
  const double frame_clearance = o.connect.frame_clearance_mm;
  po.passes_frame = [&zome, frame_clearance](const std::vector<Eigen::Vector3d>& inner, const Eigen::Vector3d& w) {
    TriangleMesh points;
    points.vertices = inner;
    return sweep_frame_hits(zome, points, w, {}, frame_clearance).empty();
  };
  for (int h = 0; h < kHoleCount; ++h) po.frame_directions.push_back(push_direction(zome, h));
  // The graph cut's problem as a file, for bench/graph_cut_real.py (docs/design.md, Diagnostics):
  // written beside and renamed, so a watcher never reads half a file; the first cut only.
  if (const char* path = std::getenv("ZOMEFAB_DEBUG_GRAPH_CUT")) {
    po.on_graph_cut = [dump = std::string(path), done = std::make_shared<bool>(false)](const LabelingProblem& p, const LabelingOptions& lo) {
      if (*done) return;
      *done = true;
      const std::string part = dump + ".part";
      std::ofstream out(part, std::ios::binary);
      out << labeling_file_bytes(p, lo.initial);
      out.close();
      if (!out || std::rename(part.c_str(), dump.c_str()) != 0)
        fmt::print(stderr, "zomefab: ZOMEFAB_DEBUG_GRAPH_CUT: {} could not be written\n", dump);
    };
  }
  // Seams (seams.hpp): the partition runs on the model refined to short edges, then its seams
  // are smoothed; the cut follows that surface (out.partition_mesh).
  auto seamed = partition_with_smooth_seams(mesh, landings, po, o.seams);
  if (!seamed) return seamed.error();
  // Pieces that slide on in one push are preferred, not required: when the partition cannot
  // settle with them, it runs again without (the order then reports what cannot be placed).
  out.coverable_partition = po.max_normal_spread_deg > 0;
  if (!seamed->partition.problems.empty() && po.max_normal_spread_deg > 0) {
    say("partitioning again without the one-push constraint");
    po.max_normal_spread_deg = 0;
    auto again = partition_with_smooth_seams(mesh, landings, po, o.seams);
    if (!again) return again.error();
    if (again->partition.problems.empty()) seamed = std::move(again), out.coverable_partition = false;
  }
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
  co.max_voxels = *voxel_budget;
  co.progress = progress;
  say(fmt::format("cutting {} pieces from the shell", out.partition.pieces));
  // The band is kept for the cuts after the first (a second cut, joinings: the same shell).
  CutBandCache band_cache;
  auto cut = cut_pieces(out.partition_mesh, out.partition.triangle_label, out.partition.pieces, co, &band_cache);
  if (!cut) return cut.error();
  out.cut = std::move(*cut);
  const double t_cut = since(t2), mem_cut = peak_memory_mb();
  // Held through the first plan (spot at 400 mm: +0.29 GB on the build's peak), so only while it
  // takes at most an eighth of the build's memory limit.
  if (static_cast<double>(band_cache.bytes()) > build_memory_limit_mb(o) * 1e6 / 8) band_cache.clear();

  // Connectors (connect.hpp): every piece's direction and pegs, fused with the piece by an exact
  // boolean; then the order the pieces go on, checked by sweeping each one in.
  int n = static_cast<int>(out.cut.pieces.size());  // fewer when interlocked pieces are joined (below)
  std::vector<std::string> bad;
  for (int i = 0; i < n; ++i) {
    const CutPiece& c = out.cut.pieces[static_cast<std::size_t>(i)];
    if (!c.closed_manifold || c.components != 1) {
      // The failed solid as cut, for a look (ZOMEFAB_DEBUG_PIECES=DIR; docs/design.md).
      if (const char* d = std::getenv("ZOMEFAB_DEBUG_PIECES"))
        std::ofstream(fmt::format("{}/{}.stl", d, piece_name(i, n)), std::ios::binary) << stl_binary(c.mesh);
      bad.push_back(fmt::format("{}: the cut solid is not one closed manifold ({} components){}", piece_name(i, n), c.components,
                                c.repair.empty() ? std::string() : "; repair: " + c.repair));
    }
  }
  if (!bad.empty()) {
    // The model was accepted: a piece the cut cannot make is ours to fix (exit 3), not the user's.
    std::string list;
    for (const auto& b : bad) list += "\n  " + b;
    return make_error(ErrorCode::kInternal, fmt::format("{} piece(s) failed:{}", bad.size(), list));
  }
  say(fmt::format("pegs for {} pieces: directions among the 62 holes, exact booleans, the assembly order", n));
  std::vector<TriangleMesh> solids;
  solids.reserve(out.cut.pieces.size());
  for (const CutPiece& c : out.cut.pieces) solids.push_back(c.mesh);
  const Eigen::Vector3d up = Eigen::Vector3d::Unit(static_cast<int>(out.frame.model.up));
  const auto progress_fn = [&](std::string_view s, double f) { report(progress, s, f); };
  // The order is searched with exact sweeps (plan_assembly). When pieces are left over and
  // lean_cuts is on, the shell is cut again with every cut leaning along the motion of the piece
  // that goes on later (PieceCutOptions::label_direction), and the pegs placed anew in the same
  // directions; the second cut is kept when it places more pieces.
  // The unions of pieces and pegs, kept for the second cut's and the joinings' plans (most of
  // their pieces are cut as before): up to 512 MB, and an eighth of the build's memory limit,
  // which the cut was sized to (of the cut only its band is left, for the cuts after it).
  FuseCache fuse_cache(static_cast<std::size_t>(std::min(512.0, build_memory_limit_mb(o) / 8) * 1e6));
  SweepTestCache sweep_cache;  // the sweep tests, by the solids' contents (sweep_cache.hpp)
  auto plan = plan_assembly(out.frame.frame, solids, up, o.connect, o.max_direction_changes, progress_fn, {}, {}, fuse_cache, sweep_cache);
  double earlier_place = 0, earlier_fuse = 0, earlier_order = 0;
  if (!plan) return plan.error();
  // No cut after this one when nothing is left over to cut again for.
  if (plan->order.complete() || (!o.lean_cuts && plan->interlocked.empty())) band_cache.clear();
  if (!plan->order.complete() && o.lean_cuts) {
    say(fmt::format("{} piece(s) have no place in the order: cutting again along their motion", plan->order.unplaced.size()));
    const auto t_recut = Clock::now();
    const int labels = out.partition.pieces;
    co.label_direction.assign(static_cast<std::size_t>(labels), Eigen::Vector3d::Zero());
    co.label_rank.assign(static_cast<std::size_t>(labels), 0);
    std::vector<int> rank(static_cast<std::size_t>(n), n);
    for (std::size_t k = 0; k < plan->order.order.size(); ++k) rank[static_cast<std::size_t>(plan->order.order[k])] = static_cast<int>(k);
    for (int k = 0, extra = static_cast<int>(plan->order.order.size()); k < n; ++k)
      if (rank[static_cast<std::size_t>(k)] == n) rank[static_cast<std::size_t>(k)] = extra++;
    std::vector<int> preferred;
    for (int i = 0; i < n; ++i) {
      const auto label = static_cast<std::size_t>(out.cut.pieces[static_cast<std::size_t>(i)].label);
      // Only the cuts of the pieces left over lean: the cuts between pieces already in order
      // stay as they are (leaning every cut placed 11 of spot's 25 pieces at 400 mm, against 21).
      if (std::count(plan->order.unplaced.begin(), plan->order.unplaced.end(), i))
        co.label_direction[label] = plan->connectors[static_cast<std::size_t>(i)].direction;
      co.label_rank[label] = rank[static_cast<std::size_t>(i)];
      preferred.push_back(plan->connectors[static_cast<std::size_t>(i)].direction_index);
    }
    auto recut = cut_pieces(out.partition_mesh, out.partition.triangle_label, out.partition.pieces, co, &band_cache);
    // The leaning cut must give the same pieces, each one closed solid, and place more of them;
    // otherwise the first cut stands and the report says why.
    std::string recut_failed;
    if (!recut)
      recut_failed = recut.error().message;
    else if (recut->pieces.size() != out.cut.pieces.size())
      recut_failed = "it gave a different number of pieces";
    else
      for (int i = 0; i < n && recut_failed.empty(); ++i) {
        const CutPiece& c = recut->pieces[static_cast<std::size_t>(i)];
        if (c.label != out.cut.pieces[static_cast<std::size_t>(i)].label) recut_failed = "it gave pieces for other labels";
        else if (!c.closed_manifold || c.components != 1) recut_failed = fmt::format("{} came out as {} components", piece_name(i, n), c.components);
      }
    out.recut_unplaced_before = static_cast<int>(plan->order.unplaced.size());
    if (recut_failed.empty()) {
      std::vector<TriangleMesh> again;
      for (const CutPiece& c : recut->pieces) again.push_back(c.mesh);
      // The directions the cut leaned for, kept: a change would undo the lean.
      auto plan2 = plan_assembly(out.frame.frame, again, up, o.connect, 0, progress_fn, preferred, rank, fuse_cache, sweep_cache);
      if (!plan2) return plan2.error();
      if (plan2->order.order.size() > plan->order.order.size()) {
        out.cut = std::move(*recut);
        earlier_place += plan->seconds_place, earlier_fuse += plan->seconds_fuse, earlier_order += plan->seconds_order;
        plan = std::move(plan2);
        out.recut = true;
      } else {
        recut_failed = fmt::format("it placed {} piece(s), the first cut {}", plan2->order.order.size(), plan->order.order.size());
      }
    }
    out.recut_failure = recut_failed;
    out.recut_seconds = since(t_recut);
  }
  // Pieces interlocked with a neighbour (it stands in their way along every direction they
  // could take) are joined with it into one piece when the two fit the printer as one: the
  // partition changed, the shell cut again, and the pegs and the order found anew, every other
  // piece starting from the direction it had. Kept when fewer pieces are left without a place;
  // up to three rounds.
  for (int round = 0; round < 3 && !plan->order.complete() && !plan->interlocked.empty(); ++round) {
    const auto t_join = Clock::now();
    const int labels = out.partition.pieces;
    std::vector<int> into(static_cast<std::size_t>(labels));
    std::iota(into.begin(), into.end(), 0);
    const auto root = [&](int l) {
      while (into[static_cast<std::size_t>(l)] != l) l = into[static_cast<std::size_t>(l)];
      return l;
    };
    std::vector<std::string> joined;
    for (const auto& [p, q] : plan->interlocked) {
      const auto up = static_cast<std::size_t>(p), uq = static_cast<std::size_t>(q);
      const int lp = root(out.cut.pieces[up].label), lq = root(out.cut.pieces[uq].label);
      if (lp == lq) continue;
      // The two as one must fit the printer (their cut solids together, as the orientation stage sees them).
      TriangleMesh both = out.cut.pieces[up].mesh;
      const TriangleMesh& other = out.cut.pieces[uq].mesh;
      const int offset = static_cast<int>(both.vertices.size());
      both.vertices.insert(both.vertices.end(), other.vertices.begin(), other.vertices.end());
      for (const auto& t : other.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
      if (!best_print_orientation(both, o.printer, o.orientation).fits) continue;
      into[static_cast<std::size_t>(lp)] = lq;
      joined.push_back(fmt::format("{} into {}", piece_name(p, n), piece_name(q, n)));
    }
    if (joined.empty()) {
      if (round == 0) out.join_failure = fmt::format("no interlocked pair fits the printer as one piece ({} pair(s))", plan->interlocked.size());
      break;
    }
    std::vector<int> renumber(static_cast<std::size_t>(labels), -1);
    SurfacePartition merged = out.partition;
    merged.labels.clear();
    merged.piece_info.clear();
    for (int l = 0; l < labels; ++l)
      if (root(l) == l) {
        renumber[static_cast<std::size_t>(l)] = static_cast<int>(merged.labels.size());
        merged.labels.push_back(out.partition.labels[static_cast<std::size_t>(l)]);
        if (static_cast<std::size_t>(l) < out.partition.piece_info.size()) merged.piece_info.push_back(out.partition.piece_info[static_cast<std::size_t>(l)]);
      }
    for (int& l : merged.triangle_label) l = renumber[static_cast<std::size_t>(root(l))];
    merged.pieces = static_cast<int>(merged.labels.size());
    say(fmt::format("{} piece(s) interlocked with a neighbour: joining {}", joined.size(), fmt::join(joined, ", ")));
    PieceCutOptions jo = co;
    jo.label_direction.clear();
    jo.label_rank.clear();
    BuildJobResult::JoiningRound jr;
    jr.pairs = static_cast<int>(joined.size());
    jr.unplaced_before = static_cast<int>(plan->order.unplaced.size());
    const auto t_joined_cut = Clock::now();
    auto recut = cut_pieces(out.partition_mesh, merged.triangle_label, merged.pieces, jo, &band_cache);
    jr.cut_seconds = since(t_joined_cut);
    jr.band_reused = recut && recut->band_reused;
    jr.labels_reused = recut ? recut->labels_reused : 0;
    if (recut) {
      std::set<std::uint64_t> before;
      for (const CutPiece& c : out.cut.pieces) before.insert(mesh_content_name(c.mesh));
      jr.pieces = static_cast<int>(recut->pieces.size());
      for (const CutPiece& c : recut->pieces) jr.pieces_as_before += before.count(mesh_content_name(c.mesh)) > 0;
    }
    std::string failed;
    if (!recut)
      failed = recut.error().message;
    else if (static_cast<int>(recut->pieces.size() + recut->labels_without_volume - recut->parts_split_off) != merged.pieces)
      failed = "the joined cut gave another number of pieces";
    for (std::size_t i = 0; failed.empty() && i < recut->pieces.size(); ++i)
      if (!recut->pieces[i].closed_manifold || recut->pieces[i].components != 1) failed = fmt::format("a joined piece came out as {} components", recut->pieces[i].components);
    // The two were measured apart; cut as one, the kerf between them is solid again, and a pair
    // that fitted within a kerf's width no longer does (suzanne at 300 mm on prusa-mk4: 254.0 x
    // 213.4 x 208.0 mm on a 250 x 210 x 220 bed). A joined piece must fit as cut.
    if (failed.empty()) {
      std::vector<char> joined_label(static_cast<std::size_t>(merged.pieces), 0);
      for (int l = 0; l < labels; ++l)
        if (root(l) != l) joined_label[static_cast<std::size_t>(renumber[static_cast<std::size_t>(root(l))])] = 1;
      for (std::size_t i = 0; failed.empty() && i < recut->pieces.size(); ++i)
        if (joined_label[static_cast<std::size_t>(recut->pieces[i].label)] && !best_print_orientation(recut->pieces[i].mesh, o.printer, o.orientation).fits)
          failed = "a joined piece does not fit the printer as cut";
    }
    if (failed.empty()) {
      std::vector<TriangleMesh> again;
      for (const CutPiece& c : recut->pieces) again.push_back(c.mesh);
      // Every piece starts from the direction it had (a joined one: its neighbour's).
      // (Indexed by piece: a label without volume has none, so pieces and labels differ.)
      std::vector<int> piece_of_label(static_cast<std::size_t>(merged.pieces), -1);
      for (std::size_t k = 0; k < recut->pieces.size(); ++k) piece_of_label[static_cast<std::size_t>(recut->pieces[k].label)] = static_cast<int>(k);
      std::vector<int> preferred(recut->pieces.size(), -1);
      for (int i = n - 1; i >= 0; --i) {
        const int l = out.cut.pieces[static_cast<std::size_t>(i)].label;
        const int k = root(l) == l ? piece_of_label[static_cast<std::size_t>(renumber[static_cast<std::size_t>(l)])] : -1;
        if (k >= 0) preferred[static_cast<std::size_t>(k)] = plan->connectors[static_cast<std::size_t>(i)].direction_index;
      }
      const auto t_joined_plan = Clock::now();
      auto plan2 = plan_assembly(out.frame.frame, again, up, o.connect, o.max_direction_changes, progress_fn, preferred, {}, fuse_cache, sweep_cache);
      jr.plan_seconds = since(t_joined_plan);
      if (!plan2) return plan2.error();
      jr.unplaced_after = static_cast<int>(plan2->order.unplaced.size());
      jr.kept = plan2->order.unplaced.size() < plan->order.unplaced.size();
      if (jr.kept) {
        if (auto seams = measure_seam_tortuosity(out.partition_mesh, merged.triangle_label, o.seams.measure)) {
          merged.seam_length_mm = seams->total_length_mm;
          out.seam_tortuosity = std::move(*seams);
        }
        out.partition = std::move(merged);
        out.cut = std::move(*recut);
        earlier_place += plan->seconds_place, earlier_fuse += plan->seconds_fuse, earlier_order += plan->seconds_order;
        plan = std::move(plan2);
        out.joined_pieces.insert(out.joined_pieces.end(), joined.begin(), joined.end());
        n = static_cast<int>(out.cut.pieces.size());
      } else {
        failed = fmt::format("{} piece(s) still without a place, {} before", plan2->order.unplaced.size(), plan->order.unplaced.size());
      }
    }
    out.join_seconds += since(t_join);
    out.join_rounds.push_back(jr);
    if (!failed.empty()) {
      out.join_failure = failed;
      break;
    }
  }
  band_cache.clear();  // no cut after this
  std::vector<PieceConnectors>* connectors = &plan->connectors;
  solids = std::move(plan->solids);
  out.order = plan->order;
  // Every plan's times (the first, and those a second cut or a joining replaced).
  const double t_pegs = earlier_place + plan->seconds_place, t_fuse = earlier_fuse + plan->seconds_fuse;
  const auto t_order0 = Clock::now();
  // The pieces that have pegs, swept in along them against the frame with every vertex (place_pegs
  // compared directions on a sample).
  std::vector<std::vector<int>> frame_hits(static_cast<std::size_t>(n));
  tbb::parallel_for(0, n, [&](int i) {
    const auto ui = static_cast<std::size_t>(i);
    const PieceConnectors& pc = (*connectors)[ui];
    if (pc.direction_index < 0) return;
    std::vector<int> own;
    for (const Peg& g : pc.pegs) own.push_back(g.ball);
    frame_hits[ui] = sweep_frame_hits(out.frame.frame, solids[ui], pc.direction, own, o.connect.frame_clearance_mm);
  });
  const double t_order = earlier_order + plan->seconds_order + since(t_order0);

  // Each piece's number engraved in its inner face, away from its pegs.
  say("engraving the pieces' numbers");
  std::vector<LabelPlacement> labels(static_cast<std::size_t>(n));
  std::vector<std::size_t> solid_crossings(static_cast<std::size_t>(n), 0), solid_crossings_left(static_cast<std::size_t>(n), 0);
  const SurfaceDistance model_distance(mesh);
  std::atomic<int> engraved_count{0};
  tbb::parallel_for(0, n, [&](int i) {
    const auto ui = static_cast<std::size_t>(i);
    if (progress) progress("engraving", static_cast<double>(engraved_count++) / n);
    labels[ui] = place_label(solids[ui], model_distance, thickness, std::to_string(i + 1), (*connectors)[ui], out.frame.frame, o.label);
    auto engraved = engrave_label(solids[ui], labels[ui], o.label);
    if (std::getenv("ZOMEFAB_DEBUG_LABELS"))
      fmt::print(stderr, "label {}: placed {} engraved {} {}\n", i + 1, labels[ui].placed, engraved.ok(),
                 engraved.ok() ? fmt::format("{} components", analyze_mesh(*engraved).components) : engraved.error().message);
    if (engraved && analyze_mesh(*engraved).components == 1)
      solids[ui] = std::move(*engraved);
    else
      labels[ui].placed = false;
    // The booleans (pegs, number) compute in doubles: their result can cross itself by a rounding
    // (cow at 400 mm: 4 pairs in one piece, which validate refuses). Removed as the cut's are.
    solid_crossings[ui] = repair_crossings(solids[ui], &solid_crossings_left[ui]);
  });
  int labelled = 0;
  for (const LabelPlacement& l : labels) labelled += l.placed;

  // Each piece's neighbours: the pieces of the labels across a seam of its label's patch.
  std::vector<std::set<int>> label_neighbours(static_cast<std::size_t>(out.partition.pieces));
  {
    std::unordered_map<std::uint64_t, int> edge_label;  // (lo, hi) vertex pair -> the first label seen on it
    edge_label.reserve(out.partition_mesh.triangles.size() * 2);
    const auto& tl = out.partition.triangle_label;
    for (std::size_t f = 0; f < out.partition_mesh.triangles.size(); ++f) {
      const auto& t = out.partition_mesh.triangles[f];
      for (int k = 0; k < 3; ++k) {
        const auto e = std::minmax(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]);
        const auto [it, fresh] = edge_label.emplace(static_cast<std::uint64_t>(e.first) << 32 | static_cast<std::uint32_t>(e.second), tl[f]);
        if (!fresh && it->second != tl[f]) {
          label_neighbours[static_cast<std::size_t>(it->second)].insert(tl[f]);
          label_neighbours[static_cast<std::size_t>(tl[f])].insert(it->second);
        }
      }
    }
  }
  std::vector<std::vector<int>> pieces_of_label(static_cast<std::size_t>(out.partition.pieces));
  for (int i = 0; i < n; ++i) pieces_of_label[static_cast<std::size_t>(out.cut.pieces[static_cast<std::size_t>(i)].label)].push_back(i);

  const auto t3 = Clock::now();
  say("placing the pieces on the printer");
  std::atomic<int> oriented{0};
  out.pieces.resize(static_cast<std::size_t>(n));
  std::vector<std::size_t> written_crossings(static_cast<std::size_t>(n), 0), written_crossings_left(static_cast<std::size_t>(n), 0);
  tbb::parallel_for(0, n, [&](int i) {
    const auto ui = static_cast<std::size_t>(i);
    CutPiece& c = out.cut.pieces[ui];
    PrintedPiece& p = out.pieces[ui];
    p.name = piece_name(i, n);
    p.label = c.label;
    p.landing = out.partition.labels[static_cast<std::size_t>(c.label)];
    p.connectors = (*connectors)[ui];
    for (int l : label_neighbours[static_cast<std::size_t>(c.label)])
      for (int k : pieces_of_label[static_cast<std::size_t>(l)]) p.neighbours.push_back(piece_name(k, n));
    std::sort(p.neighbours.begin(), p.neighbours.end());
    // The booleans give the same triangles in the same order from run to run but not always the
    // same vertex numbering (spot at 250 mm: two builds' assembled.3mf and one view differed,
    // their STLs not); the 3MF and the views list vertices, so they follow this numbering.
    p.assembled = numbered_by_triangles(std::move(solids[ui]));
    p.volume_mm3 = analyze_mesh(p.assembled).signed_volume;
    p.pegs_volume_mm3 = p.volume_mm3 - c.volume_mm3;  // the pegs added, the engraved number taken away
    p.outer_area_mm2 = c.outer_area_mm2;
    OrientationOptions oo = o.orientation;
    if (!p.connectors.pegs.empty()) oo.peg_up = -p.connectors.direction;
    p.print = best_print_orientation(p.assembled, o.printer, oo);
    // A piece that fits bare can stick out of the printer with its pegs: printed without them,
    // glued (pegs_to_fit.hpp); its sweep past the frame is redone without a peg's ball left out.
    {
      std::size_t found = 0, left = 0;
      if (drop_pegs_to_fit(p, c.mesh, labels[ui], o.label, o.printer, oo, found, left)) {
        oo.peg_up = Eigen::Vector3d::Zero();
        solid_crossings[ui] += found;
        solid_crossings_left[ui] = left;
        frame_hits[ui] = sweep_frame_hits(out.frame.frame, p.assembled, p.connectors.direction, {}, o.connect.frame_clearance_mm);
      }
    }
    if (!p.connectors.pegs.empty())
      p.peg_angle_deg = std::acos(std::clamp((p.print.rotation * oo.peg_up).z(), -1.0, 1.0)) * 180 / 3.14159265358979323846;
    {
      const Eigen::Vector3d printer_up = p.print.rotation.transpose() * Eigen::Vector3d::UnitZ();
      p.pegs_support_area_mm2 = p.print.support_area_mm2 - support_area(c.mesh, printer_up, oo.overhang_angle_deg);
    }
    // The STL holds float32 corners: the rounding moves triangles that were apart by less than a
    // float step into each other (spot at 250 mm: 2 pairs in each of 3 STLs, the double meshes
    // clean), and joins corners closer than a step (rounded_for_stl collapses such an edge and
    // drops a fold it flattens: suzanne at 300 mm had 2 non-manifold edges in one STL). The
    // crossings are removed on the rounded mesh, which is rounded again, until it holds; the
    // STL is written from this mesh.
    p.printed = rounded_for_stl(transformed(p.assembled, p.print));
    for (int pass = 0; pass < 4; ++pass) {
      std::size_t left = 0;
      const std::size_t found = repair_crossings_keeping_slivers(p.printed, &left);
      written_crossings_left[ui] = left;
      if (found == 0 || left > 0) break;
      written_crossings[ui] += found;
      p.printed = rounded_for_stl(p.printed);
      written_crossings_left[ui] = found;  // until the next pass has counted the rounded mesh
    }
    c.mesh = TriangleMesh{};
    report(progress, "orientation", static_cast<double>(++oriented) / n);
  });
  labelled = 0;  // again: a piece glued for its size was engraved anew
  for (const LabelPlacement& l : labels) labelled += l.placed;
  for (const PrintedPiece& p : out.pieces)
    if (!p.print.fits)
      bad.push_back(fmt::format("{}: {:.1f} x {:.1f} x {:.1f} mm does not fit {} ({})", p.name, p.print.extent_mm.x(), p.print.extent_mm.y(),
                                p.print.extent_mm.z(), o.printer.name, p.connectors.pegs.empty() ? "without pegs" : "with its pegs, and as cut"));
  if (!bad.empty()) {
    std::string list;
    for (const auto& b : bad) list += "\n  " + b;
    return make_error(ErrorCode::kInternal, fmt::format("{} piece(s) failed:{}", bad.size(), list));
  }
  // What the connectors could not do is reported, not fatal: the folder says it (assembly.md,
  // report.json) and `zomefab validate` refuses it.
  for (int i = 0; i < n; ++i) {
    const PrintedPiece& p = out.pieces[static_cast<std::size_t>(i)];
    if (!p.connectors.problem.empty()) out.connect_problems.push_back(fmt::format("{}: {}", p.name, p.connectors.problem));
    if (!frame_hits[static_cast<std::size_t>(i)].empty())
      out.connect_problems.push_back(fmt::format("{}: moving in along its pegs it touches {} frame part(s)", p.name, frame_hits[static_cast<std::size_t>(i)].size()));
    if (p.connectors.direction.norm() < 0.5)
      out.connect_problems.push_back(fmt::format("{}: no direction is free of the frame, so it has no checked way in and no step (assembly.md lists it last)", p.name));
  }
  for (std::size_t k = 0; k < out.order.unplaced_steps.size(); ++k) {
    const std::vector<int>& st = out.order.unplaced_steps[k];
    std::vector<std::string> names;
    for (int i : st) names.push_back(out.pieces[static_cast<std::size_t>(i)].name);
    const int at = static_cast<int>(out.order.order.size() + k + 1);
    if (out.order.step_is_cycle(k))
      out.connect_problems.push_back(fmt::format("{}: block each other along their cuts; they go on together, eased past each other (step {} of assembly.md)",
                                                 fmt::join(names, ", "), at));
    else
      out.connect_problems.push_back(fmt::format("{}: {} on after pieces that block each other (step {} of assembly.md)", fmt::join(names, ", "),
                                                 names.size() > 1 ? "go" : "goes", at));
  }
  const double t_orient = since(t3);

  out.summary.printer = o.printer;
  out.summary.thickness_mm = thickness;
  out.summary.kerf_mm = co.kerf_mm;
  out.summary.voxel_mm = out.cut.voxel_mm;
  out.summary.model_volume_mm3 = analyze_mesh(mesh).signed_volume;
  out.summary.shell_volume_mm3 = out.cut.shell_volume_mm3;
  out.summary.outer_hausdorff_mm = out.cut.outer_hausdorff_mm;
  // What the cuts take from the shell: the kerf itself, and the mesher rounding the cut's edges
  // where it meets the outer and inner surfaces, per mm of seam: 0.63 mm² and 1.3 h² more (h
  // the voxel, mm), fitted to what the cut left short at 0.5, 0.75, 1.0 and 1.25 mm voxels
  // (spot at 400 mm: 0.95, 1.34, 1.90, 2.65 mm²; max-planck at 340 and 400 mm 0.98, 0.97, at 1 m
  // 1.43; spot at 2 m, 1.25 mm voxels, 2.65). The model before, 0.3 (h / 0.5)², fitted at 0.5 mm
  // only, left 0.65-0.78 mm² a mm of seam unexplained: spot at 2 m (2,455 pieces, 274 m of
  // seams) failed the 1 % check at -1.08 %. More, smaller pieces make the rounding matter.
  const double rounding_mm2 = 0.63 + 1.3 * out.cut.voxel_mm * out.cut.voxel_mm;
  out.summary.kerf_volume_mm3 = (co.kerf_mm * thickness + rounding_mm2) * out.partition.seam_length_mm;
  for (const PrintedPiece& p : out.pieces) out.summary.pegs_volume_mm3 += p.pegs_volume_mm3;

  const auto t4 = Clock::now();
  say("writing the pieces");
  out.files = out.frame.files;
  for (const PrintedPiece& p : out.pieces) out.files.emplace_back(piece_file(p), piece_stl(p));
  const nlohmann::json pj = pieces_json(out.pieces, out.summary);
  out.files.emplace_back("pieces.json", pj.dump(1));
  const std::string three_mf = assembled_3mf(out.pieces);
  if (three_mf.empty()) return make_error(ErrorCode::kIo, "could not write the 3MF (lib3mf failed)");
  out.files.emplace_back("assembled.3mf", three_mf);
  AssemblyDoc doc;  // (assembly.json, assembly.md)
  doc.frame = &out.frame.frame;
  doc.pieces = &out.pieces;
  doc.order = &out.order;
  doc.up = up;
  doc.peg_shape = o.connect.shape;
  doc.model_name = o.frame.model.filename().string();
  out.files.emplace_back("assembly.json", assembly_json(doc).dump(1));
  out.files.emplace_back("assembly.md", assembly_markdown(doc));
  for (int i = 0; i < n; ++i) out.files.emplace_back("views/" + out.pieces[static_cast<std::size_t>(i)].name + ".svg", piece_view_svg(doc, i));
  const double t_write = since(t4);

  double largest = 0, support = 0, pieces_volume = 0;
  Eigen::Vector3d largest_extent = Eigen::Vector3d::Zero();
  for (const PrintedPiece& p : out.pieces) {
    support += p.print.support_area_mm2;
    pieces_volume += p.volume_mm3 - p.pegs_volume_mm3;
    if (p.print.extent_mm.maxCoeff() > largest) largest = p.print.extent_mm.maxCoeff(), largest_extent = p.print.extent_mm;
  }
  std::vector<int> peg_counts;
  double longest_peg = 0, max_peg_angle = 0, fuse_max = 0;
  int one_peg = 0, no_peg = 0;
  for (const PrintedPiece& p : out.pieces) {
    peg_counts.push_back(static_cast<int>(p.connectors.pegs.size()));
    one_peg += p.connectors.pegs.size() == 1;
    no_peg += p.connectors.pegs.empty();
    for (const Peg& g : p.connectors.pegs) longest_peg = std::max(longest_peg, g.length_mm);
    max_peg_angle = std::max(max_peg_angle, p.peg_angle_deg);
  }
  // What is left: pieces a neighbour stands in the way of along every direction (a notch in the
  // partition that no order, direction or gluing undoes).
  nlohmann::json interlocked = nlohmann::json::array();
  for (const auto& [p, q] : plan->interlocked) interlocked.push_back({out.pieces[static_cast<std::size_t>(p)].name, out.pieces[static_cast<std::size_t>(q)].name});
  int glued_in_order = 0;
  for (int i : out.order.order) glued_in_order += out.pieces[static_cast<std::size_t>(i)].connectors.pegs.empty();
  fuse_max = plan->fuse_max_piece_seconds;
  std::vector<int> sorted_counts = peg_counts;
  std::sort(sorted_counts.begin(), sorted_counts.end());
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
      {"partition_joins", out.partition.joins},
      {"peg_landings", landings.size()},
      {"volume_mm3", {{"model", out.summary.model_volume_mm3}, {"shell", out.cut.shell_volume_mm3}, {"pieces", pieces_volume}}},
      {"shell_fraction_of_model", out.cut.shell_volume_mm3 / out.summary.model_volume_mm3},
      {"pieces_fraction_of_shell", pieces_volume / out.cut.shell_volume_mm3},
      {"kerf_volume_mm3", out.summary.kerf_volume_mm3},
      {"pieces_and_kerf_fraction_of_shell", (pieces_volume + out.summary.kerf_volume_mm3) / out.cut.shell_volume_mm3},
      {"outer_hausdorff_mm", out.cut.outer_hausdorff_mm},
      {"seam_hausdorff_mm", out.cut.seam_hausdorff_mm},
      {"thin_feature_hausdorff_mm", out.cut.thin_feature_hausdorff_mm},
      {"sealed_cavity_hausdorff_mm", out.cut.sealed_cavity_hausdorff_mm},
      {"outer_hausdorff_at_mm", {out.cut.outer_hausdorff_at.x(), out.cut.outer_hausdorff_at.y(), out.cut.outer_hausdorff_at.z()}},
      {"outer_hausdorff_side", out.cut.outer_hausdorff_on_input ? "input point far from the pieces" : "piece vertex far from the input"},
      {"voxel_mm", out.cut.voxel_mm},
      {"min_feature_mm", co.min_feature_mm},
      {"snapped_vertices", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), std::size_t{0}, [](std::size_t a, const CutPiece& c) { return a + c.snapped_vertices; })},
      // What the STLs hold (float32 corners); the assembled (double) pieces' own figure next.
      {"self_intersecting_pairs", std::accumulate(written_crossings_left.begin(), written_crossings_left.end(), std::size_t{0})},
      {"written_self_intersecting_pairs_repaired", std::accumulate(written_crossings.begin(), written_crossings.end(), std::size_t{0})},
      {"assembled_self_intersecting_pairs", std::accumulate(solid_crossings_left.begin(), solid_crossings_left.end(), std::size_t{0})},
      {"fused_self_intersecting_pairs_repaired", std::accumulate(solid_crossings.begin(), solid_crossings.end(), std::size_t{0}) -
                                                     std::accumulate(solid_crossings_left.begin(), solid_crossings_left.end(), std::size_t{0})},
      {"repaired_self_intersecting_pairs", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), std::size_t{0}, [](std::size_t a, const CutPiece& c) { return a + c.repaired_self_intersections; })},
      {"voids_filled", {{"count", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), std::size_t{0}, [](std::size_t a, const CutPiece& c) { return a + c.filled_voids; })},
                        {"volume_mm3", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), 0.0, [](double a, const CutPiece& c) { return a + c.filled_volume_mm3; })}}},
      {"islands_dropped", {{"count", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), std::size_t{0}, [](std::size_t a, const CutPiece& c) { return a + c.dropped_islands; })},
                           {"volume_mm3", std::accumulate(out.cut.pieces.begin(), out.cut.pieces.end(), 0.0, [](double a, const CutPiece& c) { return a + c.dropped_island_volume_mm3; })}}},
      {"labels_without_volume", {{"count", out.cut.labels_without_volume}, {"model_area_mm2", out.cut.area_without_volume_mm2}}},
      {"parts_split_off", out.cut.parts_split_off},
      {"thin_walls_thickened", {{"triangles", out.cut.thin_wall_triangles}, {"area_mm2", out.cut.thin_wall_area_mm2}}},
      {"narrow_gaps_widened", {{"triangles", out.cut.thin_gap_triangles}, {"area_mm2", out.cut.thin_gap_area_mm2}}},
      {"kerf_mm", co.kerf_mm},
      {"thickness_mm", thickness},
      {"connectors",
       {{"pegs", std::accumulate(peg_counts.begin(), peg_counts.end(), 0)},
        {"pegs_per_piece_min", sorted_counts.empty() ? 0 : sorted_counts.front()},
        {"pegs_per_piece_median", sorted_counts.empty() ? 0 : sorted_counts[sorted_counts.size() / 2]},
        {"pegs_per_piece_max", sorted_counts.empty() ? 0 : sorted_counts.back()},
        {"pieces_with_one_peg", one_peg},
        {"pieces_without_pegs", no_peg},
        {"longest_peg_mm", longest_peg},
        {"largest_peg_angle_to_printer_z_deg", max_peg_angle},
        {"pegs_volume_mm3", out.summary.pegs_volume_mm3},
        {"pegs_support_area_mm2", std::accumulate(out.pieces.begin(), out.pieces.end(), 0.0,
                                                  [](double a, const PrintedPiece& q) { return a + q.pegs_support_area_mm2; })},
        {"order_complete", out.order.complete()},
        {"pieces_in_order", out.order.order.size()},
        {"steps_after_the_order", out.order.unplaced_steps.size()},
        {"pieces_in_blocking_cycles", [&] {
           std::size_t c = 0;
           for (std::size_t k = 0; k < out.order.unplaced_steps.size(); ++k) c += out.order.step_is_cycle(k) ? out.order.unplaced_steps[k].size() : 0;
           return c;
         }()},
        {"largest_blocking_cycle", [&] {
           std::size_t c = 0;
           for (std::size_t k = 0; k < out.order.unplaced_steps.size(); ++k) c = std::max(c, out.order.step_is_cycle(k) ? out.order.unplaced_steps[k].size() : 0);
           return c;
         }()},
        {"blocking_pairs", out.order.before.size()},
        {"problems", out.connect_problems},
        {"direction_changes", plan->direction_changes},
        {"direction_trials", plan->direction_trials},
        {"sweep_tests", plan->sweep_tests},
        {"glued_pieces_in_order", glued_in_order},
        {"pegs_dropped_for_the_order", plan->pegs_dropped},
        {"subassemblies", out.order.subassemblies.size()},
        {"pieces_in_subassemblies", std::accumulate(out.order.subassemblies.begin(), out.order.subassemblies.end(), std::size_t{0},
                                                    [](std::size_t a, const Subassembly& s) { return a + s.pieces.size(); })},
        {"pieces_labelled", labelled},
        {"coverable_partition", out.coverable_partition},
        {"loose_parts", {{"landings", out.loose_part_landings},
                         {"pieces", std::count_if(out.pieces.begin(), out.pieces.end(), [](const PrintedPiece& p) { return p.landing.ball < 0; })}}},
        {"cut_again_along_the_motion", out.recut},
        {"second_cut_seconds", out.recut_seconds},
        {"unplaced_after_first_cut", out.recut_unplaced_before},
        {"second_cut_refused", out.recut_failure},
        {"interlocked", interlocked},
        {"interlocked_pieces_joined", out.joined_pieces},
        {"joining_seconds", out.join_seconds},
        {"joining_rounds", joining_rounds_json(out.join_rounds)},
        {"joining_refused", out.join_failure},
        {"fuse_seconds_max_piece", fuse_max}}},
      {"timing_s", {{"frame", t_frame}, {"partition", t_partition}, {"cut", t_cut}, {"pegs", t_pegs}, {"fuse", t_fuse}, {"order", t_order},
                    {"orientation", t_orient}, {"write", t_write}, {"total", since(t0)}}},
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
