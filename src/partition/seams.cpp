// Seams: tortuosity, the exact refinement, seam smoothing and the partition that uses them
// (seams.hpp). No CGAL here: the projection onto the surface is SurfaceDistance's AABB tree.
#include "mesh/triangle_geometry.hpp"
#include "zomefab/seams.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "zomefab/free_region.hpp"
#include "zomefab/printer.hpp"

namespace zomefab {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

const Eigen::Vector3d& corner(const TriangleMesh& m, std::size_t t, std::size_t c) {
  return m.vertices[static_cast<std::size_t>(m.triangles[t][c])];
}

Eigen::Vector3d face_normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (b - a).cross(c - a);
}

// Smallest angle of a triangle, radians (0 if degenerate).
double smallest_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const std::array<Eigen::Vector3d, 3> p{a, b, c};
  double best = M_PI;
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    const double nu = u.norm(), nv = v.norm();
    if (nu == 0 || nv == 0) return 0;
    best = std::min(best, std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0)));
  }
  return best;
}


double polyline_length(const std::vector<Eigen::Vector3d>& p, bool closed) {
  double len = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) len += (p[i + 1] - p[i]).norm();
  if (closed && p.size() > 1) len += (p.front() - p.back()).norm();
  return len;
}

// n + 1 points (open) or n points (closed) equally spaced by arc length along the polyline.
std::vector<Eigen::Vector3d> resample(const std::vector<Eigen::Vector3d>& p, bool closed, std::size_t n) {
  std::vector<Eigen::Vector3d> path = p;
  if (closed) path.push_back(p.front());
  std::vector<double> at(path.size(), 0);
  for (std::size_t i = 1; i < path.size(); ++i) at[i] = at[i - 1] + (path[i] - path[i - 1]).norm();
  const double total = at.back();
  std::vector<Eigen::Vector3d> out;
  const std::size_t count = closed ? n : n + 1;
  std::size_t seg = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(n);
    while (seg + 2 < path.size() && at[seg + 1] < s) ++seg;
    const double span = at[seg + 1] - at[seg];
    const double f = span > 0 ? std::clamp((s - at[seg]) / span, 0.0, 1.0) : 0.0;
    out.push_back(path[seg] + f * (path[seg + 1] - path[seg]));
  }
  if (!closed) out.back() = path.back();
  return out;
}

}  // namespace

double polyline_tortuosity(const std::vector<Eigen::Vector3d>& points, bool closed, const SeamTortuosityOptions& o) {
  if (points.size() < 3) return 1;
  const double length = polyline_length(points, closed);
  if (!(length > 0)) return 1;
  const auto n = static_cast<std::size_t>(std::max(3.0, std::ceil(length / o.step_mm)));
  const double h = length / static_cast<double>(n);
  std::vector<Eigen::Vector3d> x = resample(points, closed, n), y(x.size());
  // Each round adds h²/2 of variance along the curve: 2 sigma² / h² rounds make sigma.
  const auto rounds = static_cast<long>(std::llround(2 * o.sigma_mm * o.sigma_mm / (h * h)));
  const std::size_t m = x.size();
  for (long r = 0; r < rounds; ++r) {
    if (closed) {
      for (std::size_t i = 0; i < m; ++i) y[i] = 0.25 * (x[(i + m - 1) % m] + x[(i + 1) % m]) + 0.5 * x[i];
    } else {
      y.front() = x.front(), y.back() = x.back();
      for (std::size_t i = 1; i + 1 < m; ++i) y[i] = 0.25 * (x[i - 1] + x[i + 1]) + 0.5 * x[i];
    }
    std::swap(x, y);
  }
  const double smoothed = polyline_length(x, closed);
  return smoothed > 0 ? length / smoothed : 1;
}

Result<SeamTortuosity> measure_seam_tortuosity(const TriangleMesh& mesh, const std::vector<int>& label, const SeamTortuosityOptions& o) {
  if (label.size() != mesh.triangles.size())
    return make_error(ErrorCode::kInvalidArgument, fmt::format("seams: {} labels for {} triangles", label.size(), mesh.triangles.size()));
  if (!(o.sigma_mm > 0) || !(o.step_mm > 0)) return make_error(ErrorCode::kInvalidArgument, "seams: sigma and step must be > 0");
  // Seam edges by label pair: edges whose two triangles differ.
  std::unordered_map<std::uint64_t, int> first;
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> by_pair;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::size_t e = 0; e < 3; ++e) {
      const int u = mesh.triangles[t][e], v = mesh.triangles[t][(e + 1) % 3];
      const auto [it, fresh] = first.emplace(edge_key(u, v), static_cast<int>(t));
      if (fresh) continue;
      const int a = label[static_cast<std::size_t>(it->second)], b = label[t];
      if (a != b) by_pair[std::minmax(a, b)].emplace_back(std::min(u, v), std::max(u, v));
    }
  SeamTortuosity out;
  std::vector<std::pair<double, double>> weighted;  // (tortuosity, length)
  for (auto& [pair, edges] : by_pair) {
    std::sort(edges.begin(), edges.end());
    std::map<int, std::vector<int>> next;  // vertex -> seam edges at it (indices into edges)
    for (std::size_t i = 0; i < edges.size(); ++i) {
      next[edges[i].first].push_back(static_cast<int>(i));
      next[edges[i].second].push_back(static_cast<int>(i));
    }
    std::vector<char> used(edges.size(), 0);
    const auto walk = [&](int start, int via) {
      SeamCurve c;
      c.label_a = pair.first, c.label_b = pair.second;
      std::vector<int> chain{start};
      int at = start, e = via;
      while (e >= 0) {
        used[static_cast<std::size_t>(e)] = 1;
        at = edges[static_cast<std::size_t>(e)].first == at ? edges[static_cast<std::size_t>(e)].second : edges[static_cast<std::size_t>(e)].first;
        if (at == start) {
          c.closed = true;
          break;
        }
        chain.push_back(at);
        e = -1;
        const auto& here = next[at];
        if (here.size() != 2) break;  // a junction or a touching point ends the chain
        for (int f : here)
          if (!used[static_cast<std::size_t>(f)]) e = f;
      }
      for (int v : chain) c.points.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
      c.length_mm = polyline_length(c.points, c.closed);
      c.tortuosity = polyline_tortuosity(c.points, c.closed, o);
      c.smoothed_length_mm = c.length_mm / c.tortuosity;
      out.seams.push_back(std::move(c));
    };
    // Chains from their ends first, then the closed loops.
    for (const auto& [v, es] : next)
      if (es.size() != 2)
        for (int e : es)
          if (!used[static_cast<std::size_t>(e)]) walk(v, e);
    for (const auto& [v, es] : next)
      for (int e : es)
        if (!used[static_cast<std::size_t>(e)]) walk(v, e);
  }
  std::vector<double> t;
  double sum = 0, weight = 0;
  for (const SeamCurve& c : out.seams) {
    t.push_back(c.tortuosity);
    sum += c.tortuosity * c.length_mm, weight += c.length_mm;
    out.total_length_mm += c.length_mm;
  }
  if (!t.empty()) {
    std::sort(t.begin(), t.end());
    out.median = t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
    out.max = t.back();
    out.length_weighted_mean = weight > 0 ? sum / weight : 1;
  }
  return out;
}

Result<RefinedMesh> refine_long_edges(const TriangleMesh& mesh, double max_edge_mm) {
  if (!(max_edge_mm > 0)) return make_error(ErrorCode::kInvalidArgument, "refine: the longest edge kept must be > 0 mm");
  RefinedMesh out;
  out.mesh = mesh;
  out.parent.resize(mesh.triangles.size());
  std::iota(out.parent.begin(), out.parent.end(), 0);
  auto& tris = out.mesh.triangles;
  auto& verts = out.mesh.vertices;
  // Edge -> up to two triangles. A third would be a non-manifold edge: refused.
  std::unordered_map<std::uint64_t, std::array<int, 2>> at_edge;
  const auto attach = [&](int t) {
    for (std::size_t e = 0; e < 3; ++e) {
      auto [it, fresh] = at_edge.try_emplace(edge_key(tris[static_cast<std::size_t>(t)][e], tris[static_cast<std::size_t>(t)][(e + 1) % 3]),
                                             std::array<int, 2>{-1, -1});
      (it->second[0] < 0 ? it->second[0] : it->second[1]) = t;
    }
  };
  const auto detach = [&](int t) {
    for (std::size_t e = 0; e < 3; ++e) {
      auto it = at_edge.find(edge_key(tris[static_cast<std::size_t>(t)][e], tris[static_cast<std::size_t>(t)][(e + 1) % 3]));
      if (it == at_edge.end()) continue;
      for (int& s : it->second)
        if (s == t) s = -1;
      if (it->second[0] < 0 && it->second[1] < 0) at_edge.erase(it);
    }
  };
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (std::size_t e = 0; e < 3; ++e) {
      const auto it = at_edge.find(edge_key(tris[t][e], tris[t][(e + 1) % 3]));
      if (it != at_edge.end() && it->second[0] >= 0 && it->second[1] >= 0)
        return make_error(ErrorCode::kInternal, "refine: an edge is shared by more than two triangles");
    }
    attach(static_cast<int>(t));
  }
  // Longest first; ties by the vertex pair, so the order (and the output) is deterministic.
  using Item = std::pair<double, std::uint64_t>;
  std::priority_queue<Item> queue;
  const auto length = [&](std::uint64_t k) {
    return (verts[static_cast<std::size_t>(k >> 32)] - verts[static_cast<std::size_t>(k & 0xffffffffu)]).norm();
  };
  for (const auto& [k, ts] : at_edge)
    if (const double l = length(k); l > max_edge_mm) queue.emplace(l, k);
  while (!queue.empty()) {
    const auto [len, key] = queue.top();
    queue.pop();
    const auto it = at_edge.find(key);
    if (it == at_edge.end()) continue;  // already split
    const int u = static_cast<int>(key >> 32), v = static_cast<int>(key & 0xffffffffu);
    const int m = static_cast<int>(verts.size());
    verts.push_back(0.5 * (verts[static_cast<std::size_t>(u)] + verts[static_cast<std::size_t>(v)]));
    const std::array<int, 2> sides = it->second;
    for (int t : sides) {
      if (t < 0) continue;
      detach(t);
      std::array<int, 3> tri = tris[static_cast<std::size_t>(t)];
      // Rotate so the split edge is (tri[0], tri[1]); the corner opposite is tri[2].
      while (!((tri[0] == u && tri[1] == v) || (tri[0] == v && tri[1] == u))) tri = {tri[1], tri[2], tri[0]};
      const int next_t = static_cast<int>(tris.size());
      tris[static_cast<std::size_t>(t)] = {tri[0], m, tri[2]};
      tris.push_back({m, tri[1], tri[2]});
      out.parent.push_back(out.parent[static_cast<std::size_t>(t)]);
      attach(t), attach(next_t);
      for (const int t2 : {t, next_t})
        for (std::size_t e = 0; e < 3; ++e) {
          const int a = tris[static_cast<std::size_t>(t2)][e], b = tris[static_cast<std::size_t>(t2)][(e + 1) % 3];
          if (a != m && b != m) continue;
          const std::uint64_t k = edge_key(a, b);
          if (const double l = length(k); l > max_edge_mm && (a == tri[2] || b == tri[2])) queue.emplace(l, k);
        }
    }
    for (const int half : {u, v})
      if (const double l = length(edge_key(half, m)); l > max_edge_mm) queue.emplace(l, edge_key(half, m));
    ++out.split_edges;
  }
  return out;
}

// Area of each label's triangles, indexed by label (labels are >= 0).
std::vector<double> label_areas(const TriangleMesh& mesh, const std::vector<int>& label) {
  std::vector<double> area;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto l = static_cast<std::size_t>(std::max(0, label[t]));
    if (area.size() <= l) area.resize(l + 1, 0);
    area[l] += 0.5 * face_normal(corner(mesh, t, 0), corner(mesh, t, 1), corner(mesh, t, 2)).norm();
  }
  return area;
}

Result<std::size_t> remove_seam_teeth(const TriangleMesh& mesh, std::vector<int>& label, const std::vector<int>& fixed_triangles,
                                      double min_label_area_mm2) {
  const std::size_t nt = mesh.triangles.size();
  if (label.size() != nt)
    return make_error(ErrorCode::kInvalidArgument, fmt::format("seams: {} labels for {} triangles", label.size(), nt));
  if (std::any_of(label.begin(), label.end(), [](int l) { return l < 0; }))
    return make_error(ErrorCode::kInvalidArgument, "seams: labels must be >= 0");
  std::vector<double> area = label_areas(mesh, label);
  std::vector<std::array<int, 3>> neighbour(nt, {-1, -1, -1});
  std::unordered_map<std::uint64_t, int> first;
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t e = 0; e < 3; ++e) {
      const auto [it, fresh] = first.emplace(edge_key(mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3]), static_cast<int>(t));
      if (fresh) continue;
      const auto s = static_cast<std::size_t>(it->second);
      neighbour[t][e] = it->second;
      for (std::size_t f = 0; f < 3; ++f)
        if (edge_key(mesh.triangles[s][f], mesh.triangles[s][(f + 1) % 3]) == it->first) neighbour[s][f] = static_cast<int>(t);
    }
  std::vector<char> fixed(nt, 0);
  for (int t : fixed_triangles)
    if (t >= 0 && static_cast<std::size_t>(t) < nt) fixed[static_cast<std::size_t>(t)] = 1;
  std::size_t moved = 0;
  // Triangles in ascending order, repeated until a pass changes nothing: deterministic.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t t = 0; t < nt; ++t) {
      if (fixed[t]) continue;
      const int own = label[t];
      std::array<int, 3> l{};
      int same = 0;
      for (std::size_t e = 0; e < 3; ++e) {
        l[e] = neighbour[t][e] < 0 ? -1 : label[static_cast<std::size_t>(neighbour[t][e])];
        same += l[e] == own;
      }
      if (same > 1) continue;
      int other = -1;
      for (std::size_t e = 0; e < 3 && other < 0; ++e)
        if (l[e] >= 0 && l[e] != own && (l[e] == l[(e + 1) % 3] || l[e] == l[(e + 2) % 3])) other = l[e];
      if (other < 0 || same == 0) continue;  // same == 0: the whole piece, or a lone triangle the partition left
      const double a = 0.5 * face_normal(corner(mesh, t, 0), corner(mesh, t, 1), corner(mesh, t, 2)).norm();
      if (area[static_cast<std::size_t>(own)] - a < min_label_area_mm2) continue;
      area[static_cast<std::size_t>(own)] -= a, area[static_cast<std::size_t>(other)] += a;
      label[t] = other;
      ++moved;
      changed = true;
    }
  }
  return moved;
}

Result<SeamSmoothingResult> smooth_seams(TriangleMesh& mesh, const std::vector<int>& label, const std::vector<int>& fixed_triangles,
                                         const SeamSmoothingOptions& o) {
  if (label.size() != mesh.triangles.size())
    return make_error(ErrorCode::kInvalidArgument, fmt::format("seams: {} labels for {} triangles", label.size(), mesh.triangles.size()));
  if (std::any_of(label.begin(), label.end(), [](int l) { return l < 0; }))
    return make_error(ErrorCode::kInvalidArgument, "seams: labels must be >= 0");
  SeamSmoothingResult out;
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  std::vector<double> area = label_areas(mesh, label);
  // Per vertex: its triangles; per edge: its two triangles.
  std::vector<std::vector<int>> star(nv);
  std::unordered_map<std::uint64_t, std::array<int, 2>> at_edge;
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t e = 0; e < 3; ++e) {
      star[static_cast<std::size_t>(mesh.triangles[t][e])].push_back(static_cast<int>(t));
      auto [it, fresh] = at_edge.try_emplace(edge_key(mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3]), std::array<int, 2>{-1, -1});
      (it->second[0] < 0 ? it->second[0] : it->second[1]) = static_cast<int>(t);
    }
  std::vector<Eigen::Vector3d> normal0(nt);
  for (std::size_t t = 0; t < nt; ++t) normal0[t] = face_normal(corner(mesh, t, 0), corner(mesh, t, 1), corner(mesh, t, 2)).normalized();
  std::vector<char> fixed(nv, 0);
  for (int t : fixed_triangles)
    if (t >= 0 && static_cast<std::size_t>(t) < nt)
      for (int v : mesh.triangles[static_cast<std::size_t>(t)]) fixed[static_cast<std::size_t>(v)] = 1;
  // Seam vertices: exactly two labels around and exactly two seam edges, not both on a crease.
  const double crease_cos = std::cos(o.crease_angle_deg * M_PI / 180);
  std::vector<std::array<int, 2>> seam_next(nv, {-1, -1});
  std::vector<int> movable;
  for (std::size_t v = 0; v < nv; ++v) {
    if (fixed[v] || star[v].empty()) continue;
    std::vector<int> labels;
    for (int t : star[v]) labels.push_back(label[static_cast<std::size_t>(t)]);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    if (labels.size() != 2) continue;
    std::vector<int> ends;
    int creased = 0;
    bool open = false;
    for (int t : star[v])
      for (std::size_t e = 0; e < 3; ++e) {
        const int a = mesh.triangles[static_cast<std::size_t>(t)][e], b = mesh.triangles[static_cast<std::size_t>(t)][(e + 1) % 3];
        if (a != static_cast<int>(v)) continue;  // each edge at v once: as the edge leaving v
        const auto& ts = at_edge.at(edge_key(a, b));
        if (ts[0] < 0 || ts[1] < 0) {
          open = true;
          continue;
        }
        if (label[static_cast<std::size_t>(ts[0])] == label[static_cast<std::size_t>(ts[1])]) continue;
        ends.push_back(b);
        if (normal0[static_cast<std::size_t>(ts[0])].dot(normal0[static_cast<std::size_t>(ts[1])]) < crease_cos) ++creased;
      }
    if (open || ends.size() != 2 || creased == 2) continue;
    seam_next[v] = {ends[0], ends[1]};
    movable.push_back(static_cast<int>(v));
  }
  out.seam_vertices = movable.size();
  if (o.rounds <= 0 || movable.empty()) return out;

  // The surface before smoothing, to project onto and to measure the deviation from.
  const TriangleMesh before = mesh;
  const SurfaceDistance surface(before);
  const double min_angle = o.min_angle_deg * M_PI / 180;
  // A move of v to q, judged on the mesh as it is (nothing written, so moves are judged side by
  // side): whether its star stays within the normal, angle and deviation limits, the largest
  // deviation, and the area each of the two labels around v would gain (the label-area limit is
  // applied when the move is made, on the areas as they are then).
  struct Trial {
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    bool ok = false;
    double deviation = 0;
    std::array<std::pair<int, double>, 2> gain{};
  };
  const auto judge = [&](int v, const Eigen::Vector3d& q) {
    Trial r;
    r.q = q;
    r.gain = {std::pair<int, double>{-1, 0.0}, std::pair<int, double>{-1, 0.0}};
    auto& gain = r.gain;
    for (int t : star[static_cast<std::size_t>(v)]) {
      const auto ts = static_cast<std::size_t>(t);
      auto& g = gain[0].first < 0 || gain[0].first == label[ts] ? gain[0] : gain[1];
      g.first = label[ts];
      g.second -= 0.5 * face_normal(corner(mesh, ts, 0), corner(mesh, ts, 1), corner(mesh, ts, 2)).norm();
    }
    const auto moved_corner = [&](std::size_t ts, int i) -> const Eigen::Vector3d& {
      const int u = mesh.triangles[ts][static_cast<std::size_t>(i)];
      return u == v ? q : mesh.vertices[static_cast<std::size_t>(u)];
    };
    r.ok = true;
    for (int t : star[static_cast<std::size_t>(v)]) {
      const auto ts = static_cast<std::size_t>(t);
      const Eigen::Vector3d &a = moved_corner(ts, 0), &b = moved_corner(ts, 1), &c = moved_corner(ts, 2);
      const Eigen::Vector3d n = face_normal(a, b, c);
      (gain[0].first == label[ts] ? gain[0] : gain[1]).second += 0.5 * n.norm();
      if (!(n.norm() > 0) || n.normalized().dot(normal0[ts]) < 0.5) {
        r.ok = false;
        break;
      }
      const double angle = smallest_angle(a, b, c);
      // Below the smallest angle only where the triangle was already that thin and does not get thinner.
      if (angle < min_angle && angle < smallest_angle(corner(mesh, ts, 0), corner(mesh, ts, 1), corner(mesh, ts, 2))) {
        r.ok = false;
        break;
      }
      const Eigen::Vector3d samples[] = {(a + b + c) / 3, 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)};
      for (const Eigen::Vector3d& s : samples) r.deviation = std::max(r.deviation, surface.unsigned_distance(s));
      if (r.deviation > o.max_deviation_mm) {
        r.ok = false;
        break;
      }
    }
    return r;
  };
  const auto areas_allow = [&](const Trial& r) {
    for (const auto& [l, g] : r.gain)
      if (l >= 0 && g < 0 && area[static_cast<std::size_t>(l)] + g < o.min_label_area_mm2) return false;
    return true;
  };
  // The moves v tries, smallest step last: the point each step reaches on the surface (none once
  // the step no longer moves it), judged in order until one passes the geometric limits (or all
  // of them when `all`).
  const auto trials_of = [&](int v, bool all) {
    std::vector<Trial> out_trials;
    const auto vs = static_cast<std::size_t>(v);
    const Eigen::Vector3d p = mesh.vertices[vs];
    const Eigen::Vector3d mid = 0.5 * (mesh.vertices[static_cast<std::size_t>(seam_next[vs][0])] + mesh.vertices[static_cast<std::size_t>(seam_next[vs][1])]);
    for (double f = o.step; f > o.step / 8; f *= 0.5) {
      const Eigen::Vector3d q = surface.closest_point(p + f * (mid - p));
      if ((q - p).norm() < 1e-6) break;
      out_trials.push_back(judge(v, q));
      if (out_trials.back().ok && !all) break;
    }
    return out_trials;
  };
  std::vector<char> moved(nv, 0);
  // A vertex is tried again only when it or a seam neighbour moved in the last round.
  std::vector<int> moved_in(nv, 0);
  const auto skipped = [&](std::size_t vs, int round) {
    return round > 0 && moved_in[vs] < round && moved_in[static_cast<std::size_t>(seam_next[vs][0])] < round &&
           moved_in[static_cast<std::size_t>(seam_next[vs][1])] < round;
  };
  // Gauss-Seidel in the order of `movable`, its moves judged ahead side by side in batches: a
  // vertex takes the judgement made ahead unless a vertex of its star moved in the batch before
  // its turn (then it is judged again, as a sequential pass would), and the label areas are
  // checked on the areas of its turn; so the result is the sequential pass's, move for move.
  // (The judging is the deviation's distance queries: 18 s on one core at max-planck 1 m.)
  constexpr std::size_t kBatch = 256;
  std::vector<int> moved_batch(nv, -1);
  std::vector<std::vector<Trial>> ahead(kBatch);
  std::vector<char> judged(kBatch, 0);
  int batch_id = 0;
  for (int round = 0; round < o.rounds; ++round) {
    bool any = false;
    for (std::size_t b0 = 0; b0 < movable.size(); b0 += kBatch, ++batch_id) {
      const std::size_t b1 = std::min(movable.size(), b0 + kBatch);
      tbb::parallel_for(b0, b1, [&](std::size_t i) {
        const auto vs = static_cast<std::size_t>(movable[i]);
        judged[i - b0] = !skipped(vs, round);
        if (judged[i - b0]) ahead[i - b0] = trials_of(movable[i], false);
      });
      for (std::size_t i = b0; i < b1; ++i) {
        const int v = movable[i];
        const auto vs = static_cast<std::size_t>(v);
        if (skipped(vs, round)) continue;
        bool stale = !judged[i - b0];
        for (int t : star[vs])
          for (int u : mesh.triangles[static_cast<std::size_t>(t)]) stale = stale || moved_batch[static_cast<std::size_t>(u)] == batch_id;
        std::vector<Trial>& trials = ahead[i - b0];
        if (stale) trials = trials_of(v, false);
        // The first step that passes both limits; a step that passes the geometric ones only
        // (the label would fall below its area) lets the smaller steps be tried.
        for (std::size_t k = 0; k < trials.size(); ++k) {
          if (!trials[k].ok) continue;
          if (!areas_allow(trials[k])) {
            if (k + 1 == trials.size()) {
              // The steps after it were not judged ahead: judge them all now.
              std::vector<Trial> rest = trials_of(v, true);
              trials.insert(trials.end(), rest.begin() + static_cast<std::ptrdiff_t>(k + 1), rest.end());
            }
            continue;
          }
          const Trial& r = trials[k];
          mesh.vertices[vs] = r.q;
          for (const auto& [l, g] : r.gain)
            if (l >= 0) area[static_cast<std::size_t>(l)] += g;
          moved_in[vs] = round + 1;
          moved_batch[vs] = batch_id;
          out.largest_deviation_mm = std::max(out.largest_deviation_mm, r.deviation);
          moved[vs] = 1;
          any = true;
          break;
        }
      }
    }
    if (!any) break;
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (moved[v]) {
      ++out.moved_vertices;
      out.largest_move_mm = std::max(out.largest_move_mm, (mesh.vertices[v] - before.vertices[v]).norm());
    }
  return out;
}

Result<SmoothSeamPartition> partition_with_smooth_seams(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                                        const PartitionOptions& po, const SeamOptions& o) {
  if (!(o.max_edge_mm >= 0) || o.smoothing.rounds < 0 || !(o.smoothing.step > 0 && o.smoothing.step <= 1) ||
      !(o.smoothing.max_deviation_mm >= 0))
    return make_error(ErrorCode::kInvalidArgument,
                      "seams: the longest edge (--seam-edge) and the smoothing rounds must be >= 0, the step in (0, 1], the "
                      "deviation >= 0");
  SmoothSeamPartition out;
  auto t0 = Clock::now();
  std::vector<PegLanding> on_refined = landings;
  if (o.max_edge_mm > 0) {
    auto refined = refine_long_edges(mesh, o.max_edge_mm);
    if (!refined) return refined.error();
    out.mesh = std::move(refined->mesh);
    out.parent = std::move(refined->parent);
    out.split_edges = refined->split_edges;
    // Each landing's triangle: of the input triangle's children, the one nearest its point.
    std::vector<std::vector<int>> children(mesh.triangles.size());
    for (std::size_t t = 0; t < out.parent.size(); ++t) children[static_cast<std::size_t>(out.parent[t])].push_back(static_cast<int>(t));
    for (PegLanding& l : on_refined) {
      if (l.triangle < 0 || static_cast<std::size_t>(l.triangle) >= mesh.triangles.size()) continue;
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int c : children[static_cast<std::size_t>(l.triangle)]) {
        const auto cs = static_cast<std::size_t>(c);
        const double d = (closest_point_on_triangle(l.point, corner(out.mesh, cs, 0), corner(out.mesh, cs, 1), corner(out.mesh, cs, 2)) - l.point).squaredNorm();
        if (d < best_d) best_d = d, best = c;
      }
      l.triangle = best;
    }
  } else {
    out.mesh = mesh;
    out.parent.resize(mesh.triangles.size());
    std::iota(out.parent.begin(), out.parent.end(), 0);
  }
  out.seconds_refine = since(t0);

  t0 = Clock::now();
  auto partition = partition_surface(out.mesh, on_refined, po);
  if (!partition) return partition.error();
  out.partition = std::move(*partition);
  out.seconds_partition = since(t0);

  report(po.progress, "partition: smoothing seams", 0);
  t0 = Clock::now();
  SurfacePartition& p = out.partition;
  if ((o.smoothing.rounds > 0 || o.remove_teeth) && p.problems.empty()) {
    const TriangleMesh unsmoothed = out.mesh;
    const std::vector<int> unrelabelled = p.triangle_label;
    std::vector<int> fixed;
    for (const PegLanding& l : p.labels) fixed.push_back(l.triangle);
    if (o.remove_teeth) {
      auto teeth = remove_seam_teeth(out.mesh, p.triangle_label, fixed, po.min_piece_area_mm2);
      if (!teeth) return teeth.error();
      out.teeth_removed = *teeth;
    }
    SeamSmoothingOptions so = o.smoothing;
    so.min_label_area_mm2 = std::max(so.min_label_area_mm2, po.min_piece_area_mm2);
    auto smoothing = smooth_seams(out.mesh, p.triangle_label, fixed, so);
    if (!smoothing) return smoothing.error();
    out.smoothing = *smoothing;
    // Re-check the hard constraints (partition_surface) on the result: every piece fits the
    // shrunk printer, keeps the minimum area, is one edge-connected patch and holds its landing
    // triangle. A piece that fails is put back as the partition left it (its triangles' labels
    // and its vertices), which touches its neighbours: repeat; as a last resort, all of it.
    std::optional<Printer> shrunk = po.printer;
    if (shrunk) shrunk->build_mm -= Eigen::Vector3d::Constant(2 * po.solid_growth_mm);
    const auto patch = [&](const std::vector<int>& ts) {
      TriangleMesh m;
      std::map<int, int> index;
      for (int t : ts)
        for (int v : out.mesh.triangles[static_cast<std::size_t>(t)]) index.emplace(v, 0);
      for (auto& [v, i] : index) i = static_cast<int>(m.vertices.size()), m.vertices.push_back(out.mesh.vertices[static_cast<std::size_t>(v)]);
      for (int t : ts) {
        const auto& tri = out.mesh.triangles[static_cast<std::size_t>(t)];
        m.triangles.push_back({index[tri[0]], index[tri[1]], index[tri[2]]});
      }
      return m;
    };
    const auto area = [&](const std::vector<int>& ts) {
      double a = 0;
      for (int t : ts) {
        const auto s = static_cast<std::size_t>(t);
        a += 0.5 * face_normal(corner(out.mesh, s, 0), corner(out.mesh, s, 1), corner(out.mesh, s, 2)).norm();
      }
      return a;
    };
    std::unordered_map<std::uint64_t, std::array<int, 2>> at_edge;
    for (std::size_t t = 0; t < out.mesh.triangles.size(); ++t)
      for (std::size_t e = 0; e < 3; ++e) {
        auto [it, fresh] = at_edge.try_emplace(edge_key(out.mesh.triangles[t][e], out.mesh.triangles[t][(e + 1) % 3]), std::array<int, 2>{-1, -1});
        (it->second[0] < 0 ? it->second[0] : it->second[1]) = static_cast<int>(t);
      }
    const auto connected = [&](const std::vector<int>& ts, int l) {
      if (ts.empty()) return false;
      std::vector<char> seen(out.mesh.triangles.size(), 0);
      std::vector<int> todo{ts.front()};
      seen[static_cast<std::size_t>(ts.front())] = 1;
      std::size_t reached = 1;
      while (!todo.empty()) {
        const auto t = static_cast<std::size_t>(todo.back());
        todo.pop_back();
        for (std::size_t e = 0; e < 3; ++e) {
          const auto& pair = at_edge.at(edge_key(out.mesh.triangles[t][e], out.mesh.triangles[t][(e + 1) % 3]));
          for (int n : pair)
            if (n >= 0 && !seen[static_cast<std::size_t>(n)] && p.triangle_label[static_cast<std::size_t>(n)] == l)
              seen[static_cast<std::size_t>(n)] = 1, ++reached, todo.push_back(n);
        }
      }
      return reached == ts.size();
    };
    bool all_ok = false;
    for (int pass = 0; pass < 8 && !all_ok; ++pass) {
      std::vector<std::vector<int>> tris(p.labels.size());
      for (std::size_t t = 0; t < p.triangle_label.size(); ++t) tris[static_cast<std::size_t>(p.triangle_label[t])].push_back(static_cast<int>(t));
      std::vector<int> failed;
      for (std::size_t i = 0; i < tris.size(); ++i) {
        PartitionPiece& info = p.piece_info[i];
        const int l = static_cast<int>(i);
        info.triangles = static_cast<int>(tris[i].size());
        info.area_mm2 = area(tris[i]);
        bool ok = info.area_mm2 >= po.min_piece_area_mm2 && connected(tris[i], l) &&
                  p.triangle_label[static_cast<std::size_t>(p.labels[i].triangle)] == l;
        if (ok && shrunk) {
          // The partition's test first: the search on the patch's vertices alone (a subset of the
          // full search's candidates, so "fits" there means fits in the full one); the full
          // search (support counted, as the partition reports it) only for the pieces it doubts.
          TriangleMesh cloud = patch(tris[i]);
          std::vector<std::array<int, 3>> faces;
          std::swap(faces, cloud.triangles);
          if (!best_print_orientation(cloud, *shrunk, po.orientation).fits) {
            std::swap(faces, cloud.triangles);
            info.orientation = best_print_orientation(cloud, *shrunk, po.orientation);
            ok = info.orientation.fits;
          }
        }
        if (!ok) failed.push_back(l);
      }
      all_ok = failed.empty();
      if (all_ok) break;
      if (pass == 6) {  // should not happen: the partition's pieces met every constraint
        out.reverted_vertices += out.smoothing.moved_vertices;
        out.mesh = unsmoothed, p.triangle_label = unrelabelled, out.teeth_removed = 0;
        continue;
      }
      for (int l : failed) {
        for (std::size_t t = 0; t < p.triangle_label.size(); ++t) {
          if ((p.triangle_label[t] != l && unrelabelled[t] != l) || p.triangle_label[t] == unrelabelled[t]) continue;
          p.triangle_label[t] = unrelabelled[t];
          --out.teeth_removed;
        }
        for (std::size_t t = 0; t < p.triangle_label.size(); ++t) {
          if (p.triangle_label[t] != l) continue;
          for (int v : out.mesh.triangles[t]) {
            const auto vs = static_cast<std::size_t>(v);
            if (out.mesh.vertices[vs] != unsmoothed.vertices[vs]) out.mesh.vertices[vs] = unsmoothed.vertices[vs], ++out.reverted_vertices;
          }
        }
      }
    }
    p.support_area_mm2 = 0;
    for (const PartitionPiece& info : p.piece_info) p.support_area_mm2 += info.orientation.support_area_mm2;
  }
  out.seconds_smooth = since(t0);

  auto tortuosity = measure_seam_tortuosity(out.mesh, p.triangle_label, o.measure);
  if (!tortuosity) return tortuosity.error();
  out.tortuosity = std::move(*tortuosity);
  // The seam length of the final surface (the kerf's volume is counted from it).
  p.seam_length_mm = out.tortuosity.total_length_mm;
  return out;
}

}  // namespace zomefab
