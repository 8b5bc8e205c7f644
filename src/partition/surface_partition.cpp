#include <algorithm>
#include <limits>
#include <cmath>
#include <map>
#include <numeric>

#include "zomefab/graph_cut.hpp"
#include "zomefab/partition.hpp"

namespace zomefab {

Result<SurfacePartition> partition_surface(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                           const PartitionOptions& o) {
  if (landings.empty()) return make_error(ErrorCode::kInvalidArgument, "partition: no ball can take a peg (no landing points)");
  if (mesh.triangles.empty()) return make_error(ErrorCode::kInvalidMesh, "partition: the mesh has no triangles");
  if (o.candidates_per_triangle < 1) return make_error(ErrorCode::kInvalidArgument, "partition: candidates per triangle must be >= 1");
  const std::size_t nt = mesh.triangles.size();
  std::vector<Eigen::Vector3d> centroid(nt), normal(nt);
  std::vector<double> area(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    centroid[t] = (a + b + c) / 3;
    const Eigen::Vector3d n = (b - a).cross(c - a);
    area[t] = 0.5 * n.norm();
    normal[t] = area[t] > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  }

  LabelingProblem p;
  p.nodes = static_cast<int>(nt);
  p.labels = static_cast<int>(landings.size());
  p.data.resize(nt);
  // Data cost, paper Eq. 7: -ω log P(p|t) with P = 1/d, d the distance from the triangle to the
  // label's landing point; weighted by the triangle's area so that it does not depend on the
  // tessellation. Each triangle may take its nearest few labels only.
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(o.candidates_per_triangle), landings.size());
  // The start: landings spread by farthest-point order, at least start_spacing_mm apart.
  std::vector<int> start;
  if (o.start_spacing_mm > 0) {
    std::vector<double> gap(landings.size(), std::numeric_limits<double>::infinity());
    int next = 0;
    while (next >= 0) {
      start.push_back(next);
      int far = -1;
      double far_d = o.start_spacing_mm;
      for (std::size_t l = 0; l < landings.size(); ++l) {
        gap[l] = std::min(gap[l], (landings[l].point - landings[static_cast<std::size_t>(next)].point).norm());
        if (gap[l] >= far_d) far_d = gap[l], far = static_cast<int>(l);
      }
      next = far;
    }
  }
  const auto cost = [&](std::size_t t, std::size_t l) {
    return o.data_weight * area[t] * std::log(std::max(1.0, (landings[l].point - centroid[t]).norm()));
  };
  std::vector<std::pair<double, int>> near(landings.size());
  LabelingOptions lo;
  for (std::size_t t = 0; t < nt; ++t) {
    for (std::size_t l = 0; l < landings.size(); ++l) near[l] = {(landings[l].point - centroid[t]).squaredNorm(), static_cast<int>(l)};
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
    for (std::size_t i = 0; i < k; ++i) p.data[t].emplace_back(near[i].second, cost(t, static_cast<std::size_t>(near[i].second)));
    if (!start.empty()) {
      // The nearest start label is always a candidate, and the initial label.
      int best = start.front();
      for (int l : start)
        if ((landings[static_cast<std::size_t>(l)].point - centroid[t]).squaredNorm() <
            (landings[static_cast<std::size_t>(best)].point - centroid[t]).squaredNorm())
          best = l;
      if (std::none_of(p.data[t].begin(), p.data[t].end(), [&](const auto& c) { return c.first == best; }))
        p.data[t].emplace_back(best, cost(t, static_cast<std::size_t>(best)));
      lo.initial.push_back(best);
    }
  }
  // Seams: per mm of edge, cheapest across sharp creases (the dihedral's cosine near -1).
  std::map<std::pair<int, int>, int> first;
  for (std::size_t t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) {
      const int u = mesh.triangles[t][static_cast<std::size_t>(e)], v = mesh.triangles[t][static_cast<std::size_t>((e + 1) % 3)];
      const auto key = std::minmax(u, v);
      const auto [it, fresh] = first.emplace(key, static_cast<int>(t));
      if (fresh) continue;
      const int s = it->second;
      const double len = (mesh.vertices[static_cast<std::size_t>(u)] - mesh.vertices[static_cast<std::size_t>(v)]).norm();
      const double flatness = 0.5 * (1 + normal[t].dot(normal[static_cast<std::size_t>(s)]));
      p.edges.push_back({s, static_cast<int>(t)});
      p.edge_weight.push_back(o.smooth_weight * len * (o.crease_floor + flatness));
    }
  if (o.label_cost > 0) p.label_cost.assign(landings.size(), o.label_cost);

  auto r = alpha_expansion(p, lo);
  if (!r) return r.error();
  SurfacePartition out;
  out.triangle_label = r->label;
  out.energy = r->energy;
  // Keep only the labels used, renumbered in order of first use.
  std::vector<int> remap(landings.size(), -1);
  for (int& l : out.triangle_label) {
    if (remap[static_cast<std::size_t>(l)] < 0) {
      remap[static_cast<std::size_t>(l)] = static_cast<int>(out.labels.size());
      out.labels.push_back(landings[static_cast<std::size_t>(l)]);
    }
    l = remap[static_cast<std::size_t>(l)];
  }
  out.pieces = static_cast<int>(out.labels.size());
  for (std::size_t e = 0; e < p.edges.size(); ++e) {
    const auto [a, b] = p.edges[e];
    if (out.triangle_label[static_cast<std::size_t>(a)] != out.triangle_label[static_cast<std::size_t>(b)]) {
      // Recover the edge length from its weight's definition.
      const double flatness = 0.5 * (1 + normal[static_cast<std::size_t>(a)].dot(normal[static_cast<std::size_t>(b)]));
      out.seam_length_mm += p.edge_weight[e] / (o.smooth_weight * (o.crease_floor + flatness));
    }
  }
  return out;
}

}  // namespace zomefab
