// Mesh-level clean-up of a cut piece (piece_cleanup.hpp).
#include "shell/piece_cleanup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "mesh/cgal_cleanup.hpp"
#include "mesh/crossings.hpp"
#include "zomefab/mesh_order.hpp"

namespace zomefab::detail {

namespace {

// Each triangle's component (triangle_parts) and each component's signed volume.
struct Components {
  std::vector<int> of_triangle;
  std::map<int, double> volume;
};

Components components_of(const TriangleMesh& m) {
  Components c;
  c.of_triangle = triangle_parts(m);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    c.volume[c.of_triangle[f]] +=
        m.vertices[static_cast<std::size_t>(t[0])].dot(m.vertices[static_cast<std::size_t>(t[1])].cross(m.vertices[static_cast<std::size_t>(t[2])])) / 6;
  }
  return c;
}

// Keeps the triangles of the components `keep` says yes to, and only the vertices they use.
template <class Keep>
void keep_components(TriangleMesh& m, const Components& c, Keep keep) {
  std::vector<std::array<int, 3>> kept;
  kept.reserve(m.triangles.size());
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    if (keep(c.of_triangle[f])) kept.push_back(m.triangles[f]);
  m.triangles = std::move(kept);
  m = numbered_by_triangles(std::move(m));
}

}  // namespace

std::size_t drop_specks(TriangleMesh& m, double min_volume, double* dropped) {
  const Components c = components_of(m);
  if (c.volume.size() < 2) return 0;
  std::size_t removed = 0;
  for (const auto& [root, v] : c.volume)
    if (std::abs(v) < min_volume) ++removed, *dropped += v;
  if (removed == 0) return 0;
  keep_components(m, c, [&](int root) { return std::abs(c.volume.at(root)) >= min_volume; });
  return removed;
}

std::size_t drop_islands(TriangleMesh& m, double max_volume, double* dropped) {
  const Components c = components_of(m);
  if (c.volume.size() < 2) return 0;
  int largest = c.volume.begin()->first;
  for (const auto& [root, v] : c.volume)
    if (v > c.volume.at(largest)) largest = root;
  std::size_t removed = 0;
  for (const auto& [root, v] : c.volume)
    if (root != largest && v > 0 && v < max_volume) ++removed, *dropped += v;
  if (removed == 0) return 0;
  keep_components(m, c, [&](int root) {
    const double v = c.volume.at(root);
    return root == largest || !(v > 0 && v < max_volume);
  });
  return removed;
}

std::vector<TriangleMesh> split_off_parts(TriangleMesh& m) {
  const Components c = components_of(m);
  if (c.volume.size() < 2) return {};
  for (const auto& [root, v] : c.volume)
    if (!(v > 0)) return {};
  std::vector<std::pair<double, int>> by_volume;
  for (const auto& [root, v] : c.volume) by_volume.emplace_back(-v, root);
  std::sort(by_volume.begin(), by_volume.end());
  std::vector<TriangleMesh> parts;
  for (std::size_t k = 1; k < by_volume.size(); ++k) {
    TriangleMesh part = m;
    keep_components(part, c, [&](int root) { return root == by_volume[k].second; });
    parts.push_back(std::move(part));
  }
  keep_components(m, c, [&](int root) { return root == by_volume[0].second; });
  return parts;
}

std::size_t fill_voids(TriangleMesh& m, double* filled) {
  const Components c = components_of(m);
  std::size_t voids = 0;
  double volume = 0;
  bool solid = false;
  for (const auto& [root, v] : c.volume) {
    if (v < 0) ++voids, volume -= v;
    if (v > 0) solid = true;
  }
  if (voids == 0 || !solid) return 0;
  *filled += volume;
  keep_components(m, c, [&](int root) { return c.volume.at(root) > 0; });
  return voids;
}

void remove_crossings(CutPiece& piece, const std::vector<std::array<int, 2>>& pairs) {
  std::size_t left = 0;
  repair_counted_crossings(piece.mesh, pairs, &left);
  piece.repaired_self_intersections = pairs.size() - std::min(left, pairs.size());
  piece.self_intersections = left;
}

// Where two sheets of the surface pass through one voxel, marching cubes' ambiguous cells join
// them: the small steps split the shared edges and vertices, close the slivers of holes that
// leaves and drop flaps; the wrap bridges nothing wider than the mesher could resolve.
void repair_piece(CutPiece& piece, double voxel_mm) {
  const MeshReport before = analyze_mesh(piece.mesh);
  RepairOptions ro;
  Eigen::AlignedBox3d box;
  for (const auto& v : piece.mesh.vertices) box.extend(v);
  ro.max_hole_fraction = std::min(0.5, 10 * voxel_mm / std::max(box.diagonal().norm(), 1e-9));
  ro.alpha_mm = voxel_mm;
  ro.offset_mm = voxel_mm / 20;
  RepairReport rr;
  Result<TriangleMesh> fixed = repair_mesh(piece.mesh, ro, rr);
  if (!fixed) {
    piece.repair = "failed: " + fixed.error().message;
    return;
  }
  MeshReport r = analyze_mesh(*fixed);
  if (r.degenerate_triangles > 0 && remove_degenerate_triangles(*fixed)) r = analyze_mesh(*fixed);
  if (r.degenerate_triangles > 0 && remove_almost_degenerate_triangles(*fixed)) r = analyze_mesh(*fixed);
  std::string steps;
  for (const auto& s : rr.steps) steps += (steps.empty() ? "" : "; ") + s;
  if (steps.empty()) steps = "no repair step applied";
  if (!(r.closed() && r.manifold() && r.consistently_oriented() && r.degenerate_triangles == 0) || r.components != 1 ||
      !(std::abs(r.signed_volume - before.signed_volume) <= 0.01 * std::abs(before.signed_volume))) {
    std::string faults;
    const auto fault = [&](bool bad, const std::string& what) {
      if (bad) faults += (faults.empty() ? "" : ", ") + what;
    };
    fault(!r.closed(), fmt::format("{} open edges", r.open_edges));
    fault(!r.manifold(), fmt::format("{} non-manifold edges, {} vertices", r.nonmanifold_edges, r.nonmanifold_vertices));
    fault(!r.consistently_oriented(), "inconsistently oriented");
    fault(r.degenerate_triangles > 0, fmt::format("{} degenerate triangles", r.degenerate_triangles));
    piece.repair = fmt::format("failed: {} gave {} components, {:.1f} mm³ for {:.1f} mm³{}", steps, r.components, r.signed_volume,
                               before.signed_volume, faults.empty() ? "" : " (" + faults + ")");
    return;
  }
  piece.mesh = std::move(*fixed);
  piece.repair = steps;
  piece.components = 1;
  piece.closed_manifold = true;
}

}  // namespace zomefab::detail
