// Mesh repair: the order of CGAL's steps (cgal_repair.cpp), the decision when to give up on the
// small repairs and wrap, and the report of what was done.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "mesh/cgal_repair.hpp"
#include "mesh/cgal_self_intersect.hpp"
#include "mesh/enclosed_parts.hpp"
#include "zomefab/mesh_order.hpp"
#include "zomefab/boolean.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {
namespace {

// Parts connected through shared vertices (after repair_soup every edge and vertex is manifold,
// so this is the halfedge mesh's connected components). Vertices are renumbered per part.
std::vector<TriangleMesh> split_parts(const TriangleMesh& mesh) {
  const std::vector<int> part_of = triangle_parts(mesh);
  std::vector<TriangleMesh> parts;
  std::vector<int> local(mesh.vertices.size(), -1);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    if (part_of[f] >= static_cast<int>(parts.size())) parts.emplace_back();
    TriangleMesh& part = parts[static_cast<std::size_t>(part_of[f])];
    std::array<int, 3> tri{};
    for (int i = 0; i < 3; ++i) {
      int& l = local[t[i]];
      if (l < 0) l = static_cast<int>(part.vertices.size()), part.vertices.push_back(mesh.vertices[t[i]]);
      tri[i] = l;
    }
    part.triangles.push_back(tri);
  }
  return parts;
}

TriangleMesh joined(const std::vector<TriangleMesh>& parts) {
  TriangleMesh out;
  for (const auto& p : parts) {
    const int base = static_cast<int>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (const auto& t : p.triangles) out.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return out;
}

double diagonal(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices)
    if (v.allFinite()) box.extend(v);
  return box.isEmpty() ? 0.0 : box.diagonal().norm();
}

// The result's vertices and triangle centroids, at most about 200,000 of them (evenly strided).
std::vector<Eigen::Vector3d> samples_of(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> s;
  const std::size_t n = mesh.vertices.size() + mesh.triangles.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 200000);
  for (std::size_t i = 0; i < mesh.vertices.size(); i += stride) s.push_back(mesh.vertices[i]);
  for (std::size_t i = 0; i < mesh.triangles.size(); i += stride) {
    const auto& t = mesh.triangles[i];
    s.push_back((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0);
  }
  return s;
}

void measure_deviation(const TriangleMesh& input, const TriangleMesh& result, RepairReport& report) {
  const std::vector<double> d = distances_to_triangles(input, samples_of(result));
  report.max_deviation_mm = d.empty() ? 0.0 : *std::max_element(d.begin(), d.end());
  report.mean_deviation_mm = d.empty() ? 0.0 : std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
}

// The small repairs' result, or why they did not give one.
struct Attempt {
  std::optional<TriangleMesh> mesh;
  std::string failed;  // what went wrong, for the wrap's step line and the final error
};

Attempt small_repairs(const TriangleMesh& input, const RepairOptions& o, RepairReport& report) {
  const double diag = diagonal(input);
  SoupRepairStats soup;
  std::optional<TriangleMesh> cleaned = repair_soup(input, soup);
  if (!cleaned) return {std::nullopt, "CGAL could not make a halfedge mesh of the triangles"};
  report.merged_vertices = soup.merged_vertices;
  report.removed_triangles = soup.removed_triangles;
  report.split_vertices = soup.split_vertices;
  if (soup.merged_vertices || soup.removed_triangles)
    report.steps.push_back(fmt::format("merged {} coincident vertices, removed {} degenerate or duplicated triangles",
                                       soup.merged_vertices, soup.removed_triangles));
  if (soup.split_vertices)
    report.steps.push_back(fmt::format("split non-manifold edges and vertices ({} vertices duplicated), wound every part consistently",
                                       soup.split_vertices));

  HoleFillStats holes;
  if (!fill_holes(*cleaned, o.max_hole_fraction * diag, holes))
    return {std::nullopt, "CGAL could not take the cleaned mesh for hole filling"};
  report.holes_filled = holes.filled;
  report.largest_hole_filled_mm = holes.largest_filled_mm;
  if (holes.filled)
    report.steps.push_back(fmt::format("filled {} {} (largest perimeter {:.1f} mm)", holes.filled,
                                       holes.filled == 1 ? "hole" : "holes", holes.largest_filled_mm));

  // Each part on its own: closed, with a volume, wound outward (a part wound inward is read
  // as solid too: the shell is printed round what the user sees, not round a cavity).
  const double tiny_volume = 1e-7 * diag * diag * diag;
  std::vector<TriangleMesh> parts;
  std::size_t open_parts = 0;
  for (TriangleMesh& part : split_parts(*cleaned)) {
    const MeshReport r = analyze_mesh(part);
    if (!r.closed() || !r.manifold() || !r.consistently_oriented()) {
      ++open_parts;
      continue;
    }
    if (!(std::abs(r.signed_volume) > tiny_volume)) {
      ++report.parts_dropped;
      continue;
    }
    parts.push_back(oriented_outward(std::move(part), r));
  }
  if (report.parts_dropped)
    report.steps.push_back(fmt::format("dropped {} {} without volume", report.parts_dropped, report.parts_dropped == 1 ? "part" : "parts"));
  if (open_parts)
    return {std::nullopt, fmt::format("{} {} still open ({} hole{} longer than {:.0f} mm, {:.3g} times the model's diagonal, or that CGAL could not fill)",
                                      open_parts, open_parts == 1 ? "part is" : "parts are", holes.left, holes.left == 1 ? "" : "s",
                                      o.max_hole_fraction * diag, o.max_hole_fraction)};
  if (parts.empty()) return {std::nullopt, "no part with a volume is left"};
  report.parts = parts.size();
  if (parts.size() == 1) return {std::move(parts.front()), {}};

  // Several closed parts: each made free of self-intersections (the union needs it), then one
  // CGAL corefinement union. Parts that only touch or lie apart stay separate components.
  std::size_t self_repaired = 0;
  for (TriangleMesh& part : parts) {
    const std::optional<std::size_t> n = count_self_intersections(part, nullptr);
    if (!n) return {std::nullopt, "a part could not be tested for self-intersections"};
    if (*n == 0) continue;
    if (!remove_self_intersections(part)) return {std::nullopt, "CGAL could not remove a part's self-intersections"};
    const std::optional<std::size_t> left = count_self_intersections(part, nullptr);
    const MeshReport r = analyze_mesh(part);
    if (!left || *left > 0 || !check_usable(r)) return {std::nullopt, "a part still intersects itself after CGAL's repair"};
    part = oriented_outward(std::move(part), r);
    ++self_repaired;
  }
  if (self_repaired) report.steps.push_back(fmt::format("removed the self-intersections of {} parts", self_repaired));
  Result<TriangleMesh> u = mesh_union(parts);
  if (!u) return {std::nullopt, "the union of the " + std::to_string(parts.size()) + " parts failed: " + u.error().message};
  // The union keeps the voids that overlapping parts enclose between them (the inside of a head
  // built of a face, a skull cap and ears) as inward components. Solid, as above: the shell is
  // printed round the outside, and a void would put a second wall (and the frame's check, which
  // tests the distance to every sheet, would refuse balls near it).
  std::vector<TriangleMesh> kept;
  std::size_t voids = 0;
  for (TriangleMesh& part : split_parts(*u)) {
    if (analyze_mesh(part).signed_volume < 0) {
      ++voids;
      continue;
    }
    kept.push_back(std::move(part));
  }
  report.parts_joined = parts.size() - std::min(parts.size(), kept.size());
  report.steps.push_back(fmt::format("joined {} overlapping parts into {} (CGAL corefinement union)", parts.size(), kept.size()));
  if (voids) report.steps.push_back(fmt::format("filled {} enclosed {} between them", voids, voids == 1 ? "void" : "voids"));
  report.parts = kept.size();
  return {joined(kept), {}};
}

}  // namespace

std::optional<RepairMode> parse_repair_mode(std::string_view name) {
  if (name == "auto") return RepairMode::kAuto;
  if (name == "wrap") return RepairMode::kWrap;
  if (name == "none") return RepairMode::kNone;
  return std::nullopt;
}

const char* repair_mode_name(RepairMode mode) {
  switch (mode) {
    case RepairMode::kAuto: return "auto";
    case RepairMode::kWrap: return "wrap";
    case RepairMode::kNone: return "none";
  }
  return "?";
}

Result<TriangleMesh> wrap_mesh(const TriangleMesh& mesh, const RepairOptions& o, RepairReport& report) {
  const double diag = diagonal(mesh);
  const double alpha = o.alpha_mm > 0 ? o.alpha_mm : std::clamp(diag / 250.0, 1.0, 4.0);
  const double offset = o.offset_mm > 0 ? o.offset_mm : alpha / 10.0;
  if (!std::isfinite(alpha) || !std::isfinite(offset))
    return make_error(ErrorCode::kInvalidArgument, "the wrap's alpha and offset must be finite");
  std::optional<TriangleMesh> w = alpha_wrap(mesh, alpha, offset);
  if (!w) return make_error(ErrorCode::kInvalidMesh, "CGAL's alpha wrap gave no surface (no usable triangles)");
  const MeshReport r = analyze_mesh(*w);
  if (Status s = check_usable(r); !s)
    return make_error(ErrorCode::kInvalidMesh, "CGAL's alpha wrap gave a mesh that cannot be used: " + s.error().message);
  report.wrapped = true;
  report.changed = true;
  report.alpha_mm = alpha;
  report.offset_mm = offset;
  report.parts = split_parts(*w).size();
  report.steps.push_back(fmt::format("rebuilt the surface by CGAL's alpha wrap (alpha {:.2f} mm, offset {:.2f} mm): {} triangles",
                                     alpha, offset, w->triangles.size()));
  TriangleMesh out = in_canonical_order(oriented_outward(std::move(*w), r));
  measure_deviation(mesh, out, report);
  return out;
}

std::size_t remove_enclosed_parts(TriangleMesh& mesh) {
  std::vector<TriangleMesh> parts = split_parts(mesh);
  if (parts.size() < 2) return 0;
  std::vector<Eigen::AlignedBox3d> box(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (const auto& v : parts[i].vertices) box[i].extend(v);
  // A part can hold another only if its box holds the other's: a tree is built only for such a
  // part, and as the parts are closed and do not cross, one vertex decides. An enclosed part is
  // no container to test: what it holds, its own container holds too.
  std::vector<std::unique_ptr<SurfaceDistance>> tree(parts.size());
  std::vector<char> enclosed(parts.size(), 0);
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (std::size_t j = 0; j < parts.size() && !enclosed[i]; ++j) {
      if (j == i || enclosed[j] || !box[j].contains(box[i])) continue;
      if (!tree[j]) tree[j] = std::make_unique<SurfaceDistance>(parts[j]);
      enclosed[i] = tree[j]->inside(parts[i].vertices.front());
    }
  std::vector<TriangleMesh> kept;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (!enclosed[i]) kept.push_back(std::move(parts[i]));
  const std::size_t removed = parts.size() - kept.size();
  if (removed) mesh = joined(kept);
  return removed;
}

Result<TriangleMesh> repair_mesh(const TriangleMesh& mesh, const RepairOptions& o, RepairReport& report) {
  report = {};
  report.mode = o.mode;
  if (o.mode == RepairMode::kWrap) return wrap_mesh(mesh, o, report);
  if (o.mode == RepairMode::kNone)
    return make_error(ErrorCode::kInvalidMesh, "the mesh cannot be used as it is, and --repair none was given");
  Attempt a = small_repairs(mesh, o, report);
  if (a.mesh) {
    const MeshReport r = analyze_mesh(*a.mesh);
    if (Status s = check_usable(r); s) {
      report.changed = true;
      // CGAL's union and repairs can give the same triangles in another order from run to run;
      // the frame and the partition follow the order, so it is fixed here (mesh_order.hpp).
      TriangleMesh out = in_canonical_order(oriented_outward(std::move(*a.mesh), r));
      measure_deviation(mesh, out, report);
      return out;
    } else {
      a.failed = "the repaired mesh still cannot be used: " + s.error().message;
    }
  }
  // The wrap starts again from the input: the counts of the abandoned repairs would describe a
  // mesh that is not the result, so only their step lines stay.
  std::vector<std::string> steps = std::move(report.steps);
  steps.push_back("the small repairs did not give a closed solid (" + a.failed + ")");
  report = {};
  report.mode = o.mode;
  report.steps = std::move(steps);
  Result<TriangleMesh> w = wrap_mesh(mesh, o, report);
  if (!w) return make_error(w.error().code, a.failed + "; then " + w.error().message);
  return w;
}

}  // namespace zomefab
