#include "zomefab/cube_lattice.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numeric>
#include <map>
#include <optional>
#include <vector>

namespace zomefab {

namespace {

// A box of lattice nodes (i, j, k), with the position of node (i,j,k) = origin + L·(i,j,k)
// along the frame's blue axes, rotated into the model.
struct LatticeBox {
  std::array<int, 3> lo{}, n{};
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i - lo[0]) * static_cast<std::size_t>(n[1]) + static_cast<std::size_t>(j - lo[1])) *
               static_cast<std::size_t>(n[2]) +
           static_cast<std::size_t>(k - lo[2]);
  }
  std::size_t size() const { return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(n[2]); }
  bool contains(int i, int j, int k) const {
    return i >= lo[0] && i < lo[0] + n[0] && j >= lo[1] && j < lo[1] + n[1] && k >= lo[2] && k < lo[2] + n[2];
  }
};

struct Candidate {
  std::vector<std::array<int, 3>> cubes;  // lower corners of the kept cubes
  int balls = 0;
  int discarded = 0;
};

// The lattice nodes and cubes for one translation; returns the largest connected set of cubes in
// each separate part of the model (`parts`; nullptr: one part), since no strut joins two parts.
// With `first_only`, stops at the first cube that fits (for the smallest-size search).
Candidate fill(const FreeRegion& region, const CubeLatticeOptions& opt, const Eigen::Matrix3d& rot,
               const Eigen::Vector3d& origin, double edge_mm, const Eigen::AlignedBox3d& bbox,
               const PartLocator* parts, bool first_only = false) {
  // Lattice range covering the model's box, in lattice coordinates.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner = bbox.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    const Eigen::Vector3d q = rot.transpose() * (corner - origin) / edge_mm;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  LatticeBox box;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = static_cast<int>(std::floor(lo[a]));
    box.n[a] = static_cast<int>(std::ceil(hi[a])) - box.lo[a] + 1;
  }
  const auto node_mm = [&](int i, int j, int k) -> Eigen::Vector3d { return origin + rot * (edge_mm * Eigen::Vector3d(i, j, k)); };

  // 0 unknown, 1 fits, 2 does not.
  std::vector<std::uint8_t> node(box.size(), 0);
  std::vector<std::array<std::uint8_t, 3>> edge(box.size(), {0, 0, 0});
  const double ball_r = opt.geometry.ball_radius;
  const double strut_r = opt.geometry.blue_radius;
  const auto node_ok = [&](int i, int j, int k) {
    std::uint8_t& s = node[box.index(i, j, k)];
    if (s == 0) s = region.holds_sphere(node_mm(i, j, k), ball_r) ? 1 : 2;
    return s == 1;
  };
  const auto edge_ok = [&](int i, int j, int k, int axis) {  // edge from (i,j,k) along +axis
    std::uint8_t& s = edge[box.index(i, j, k)][static_cast<std::size_t>(axis)];
    if (s == 0) {
      std::array<int, 3> e{i, j, k};
      ++e[static_cast<std::size_t>(axis)];
      s = region.holds_capsule(node_mm(i, j, k), node_mm(e[0], e[1], e[2]), strut_r) ? 1 : 2;
    }
    return s == 1;
  };
  static constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  std::vector<std::array<int, 3>> cubes;
  for (int i = box.lo[0]; i + 1 < box.lo[0] + box.n[0]; ++i)
    for (int j = box.lo[1]; j + 1 < box.lo[1] + box.n[1]; ++j)
      for (int k = box.lo[2]; k + 1 < box.lo[2] + box.n[2]; ++k) {
        bool ok = true;
        for (const auto& c : kCorner) ok = ok && node_ok(i + c[0], j + c[1], k + c[2]);
        if (!ok) continue;
        // The 12 edges: from each corner with a 0 in `axis`, along +axis.
        for (const auto& c : kCorner)
          for (int axis = 0; axis < 3 && ok; ++axis)
            if (c[axis] == 0) ok = edge_ok(i + c[0], j + c[1], k + c[2], axis);
        if (ok && opt.cube_filter && !opt.cube_filter(node_mm(i, j, k) + rot * (0.5 * edge_mm * Eigen::Vector3d::Ones()))) ok = false;
        if (ok) {
          cubes.push_back({i, j, k});
          if (first_only) return {cubes, 8, 0};
        }
      }

  // Connected parts of the cubes: two cubes are joined when they share a ball.
  std::vector<int> parent(box.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const auto& q : cubes) {
    const int root = find(static_cast<int>(box.index(q[0], q[1], q[2])));
    for (const auto& c : kCorner) {
      const int r = find(static_cast<int>(box.index(q[0] + c[0], q[1] + c[1], q[2] + c[2])));
      if (r != root) parent[static_cast<std::size_t>(r)] = root;
    }
  }
  // Balls per component, counting each used node once, and the model part each component is in
  // (of its first ball: a component's balls are all in one part).
  std::vector<std::uint8_t> used(box.size(), 0);
  std::vector<int> balls_in(box.size(), 0);
  std::map<int, int> part_of_root;
  for (const auto& q : cubes)
    for (const auto& c : kCorner) {
      const std::size_t id = box.index(q[0] + c[0], q[1] + c[1], q[2] + c[2]);
      if (!used[id]) {
        used[id] = 1;
        const int root = find(static_cast<int>(id));
        ++balls_in[static_cast<std::size_t>(root)];
        if (!part_of_root.count(root))
          part_of_root[root] = parts && parts->parts() > 1 ? parts->part_of(node_mm(q[0] + c[0], q[1] + c[1], q[2] + c[2])) : 0;
      }
    }
  Candidate out;
  if (cubes.empty()) return out;
  // Per part, the component with the most balls (ties: the lowest root, as one part always did).
  std::map<int, int> best_of_part;  // part -> root
  for (const auto& [root, part] : part_of_root) {
    const auto it = best_of_part.find(part);
    if (it == best_of_part.end() || balls_in[static_cast<std::size_t>(root)] > balls_in[static_cast<std::size_t>(it->second)])
      best_of_part[part] = root;
  }
  std::vector<std::uint8_t> kept(box.size(), 0);
  for (const auto& [part, root] : best_of_part) {
    kept[static_cast<std::size_t>(root)] = 1;
    out.balls += balls_in[static_cast<std::size_t>(root)];
  }
  for (const auto& q : cubes) {
    if (kept[static_cast<std::size_t>(find(static_cast<int>(box.index(q[0], q[1], q[2]))))])
      out.cubes.push_back(q);
    else
      ++out.discarded;
  }
  return out;
}

}  // namespace

Result<CubeLatticeResult> cube_lattice_frame(const TriangleMesh& mesh, const SurfaceDistance& surface,
                                             const CubeLatticeOptions& options, const ProgressFn& progress) {
  const auto part = find_part(options.cube_part);
  if (!part || part->color != Color::kBlue || part->size < 0 || part->size > 2)
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("cube edge must be B0, B1 or B2 (got '{}')", options.cube_part));
  if (options.offset_steps < 1 || options.offset_steps > 16)
    return make_error(ErrorCode::kInvalidArgument, "offset steps must be between 1 and 16");
  if (mesh.triangles.empty()) return make_error(ErrorCode::kInvalidMesh, "model has no triangles");

  Eigen::AlignedBox3d bbox;
  for (const auto& v : mesh.vertices) bbox.extend(v);
  if (options.box) bbox = bbox.intersection(*options.box);
  if (bbox.isEmpty()) return make_error(ErrorCode::kTooSmall, "the box to fill is empty");
  const FreeRegion region(surface, options.free_region, options.field);
  std::optional<PartLocator> own_parts;
  const PartLocator* parts = options.parts;
  if (!parts) parts = &own_parts.emplace(mesh);
  const double edge_mm = part->length_mm;
  const int steps = options.offset_steps;

  if (options.rotations.empty()) return make_error(ErrorCode::kInvalidArgument, "no frame orientation to try");
  const bool exact = options.base_origin_mm.has_value();
  if (exact && options.exact_offsets.empty()) return make_error(ErrorCode::kInvalidArgument, "no exact offsets to try");
  const int per_rotation = exact ? static_cast<int>(options.exact_offsets.size()) : steps * steps * steps;
  Candidate best;
  Eigen::Vector3d best_origin = bbox.min();
  int best_rotation = 0;
  GVec3 best_offset{};
  int tried = 0;
  const int total = per_rotation * static_cast<int>(options.rotations.size());
  // Candidate c: rotation c / per_rotation, translation c % per_rotation.
  const auto origin_of = [&](int c, GVec3& offset) -> Eigen::Vector3d {
    const Eigen::Matrix3d& rot = options.rotations[static_cast<std::size_t>(c / per_rotation)];
    const int n = c % per_rotation;
    if (exact) {
      offset = options.exact_offsets[static_cast<std::size_t>(n)];
      return *options.base_origin_mm + rot * (kMmPerUnit * offset.to_double());
    }
    offset = GVec3{};
    const Eigen::Vector3d frac(n / (steps * steps), (n / steps) % steps, n % steps);
    return bbox.min() + rot * (edge_mm / steps * frac);
  };
  // The candidates are filled side by side, a chunk at a time (the region's queries are const;
  // cheburashka at 400 mm spent 21 s on one core here), and compared in their order: the first
  // with the most balls wins, as in one pass.
  constexpr int kChunk = 32;
  std::vector<Candidate> chunk(static_cast<std::size_t>(kChunk));
  std::atomic<int> filled{0};
  for (int c0 = 0; c0 < total; c0 += kChunk) {
    const int c1 = std::min(total, c0 + kChunk);
    tbb::parallel_for(c0, c1, [&](int c) {
      GVec3 offset{};
      const Eigen::Vector3d origin = origin_of(c, offset);
      chunk[static_cast<std::size_t>(c - c0)] =
          fill(region, options, options.rotations[static_cast<std::size_t>(c / per_rotation)], origin, edge_mm, bbox, parts);
      report(progress, "cube lattice", static_cast<double>(++filled) / total);
    });
    for (int c = c0; c < c1; ++c) {
      Candidate& cand = chunk[static_cast<std::size_t>(c - c0)];
      ++tried;
      if (cand.balls > best.balls) {
        GVec3 offset{};
        const Eigen::Vector3d origin = origin_of(c, offset);
        best = std::move(cand);
        best_origin = exact ? *options.base_origin_mm : origin;
        best_offset = offset;
        best_rotation = c / per_rotation;
      }
    }
  }
  if (best.cubes.empty())
    return make_error(ErrorCode::kTooSmall, fmt::format("no {} cube fits inside the model's free region", part->name));

  // Exact frame: node (i,j,k) is i·ex + j·ey + k·ez with e the cube strut along the blue axes.
  CubeLatticeResult out;
  Frame& f = out.frame;
  f.transform.rotation = options.rotations[static_cast<std::size_t>(best_rotation)];
  f.transform.translation = best_origin;
  f.free_region = options.free_region;
  f.geometry = options.geometry;
  const std::array<GVec3, 3> e = {strut_vector(0, *part), strut_vector(1, *part), strut_vector(2, *part)};
  std::vector<std::array<int, 3>> nodes;
  for (const auto& q : best.cubes)
    for (int c = 0; c < 8; ++c) nodes.push_back({q[0] + (c & 1), q[1] + ((c >> 1) & 1), q[2] + ((c >> 2) & 1)});
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  const auto node_id = [&](const std::array<int, 3>& n) {
    return static_cast<int>(std::lower_bound(nodes.begin(), nodes.end(), n) - nodes.begin());
  };
  for (const auto& n : nodes) f.add_ball(best_offset + Golden{n[0], 0} * e[0] + Golden{n[1], 0} * e[1] + Golden{n[2], 0} * e[2]);
  std::vector<std::array<int, 4>> edges;  // (i, j, k, axis), each once
  for (const auto& q : best.cubes)
    for (int c = 0; c < 8; ++c) {
      const std::array<int, 3> n{q[0] + (c & 1), q[1] + ((c >> 1) & 1), q[2] + ((c >> 2) & 1)};
      for (int axis = 0; axis < 3; ++axis)
        if (((c >> axis) & 1) == 0) edges.push_back({n[0], n[1], n[2], axis});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& ed : edges) {
    std::array<int, 3> from{ed[0], ed[1], ed[2]}, to = from;
    ++to[static_cast<std::size_t>(ed[3])];
    if (!f.add_strut(node_id(from), node_id(to)))
      return make_error(ErrorCode::kInvalidFrame, "internal: a cube edge is not a Zome strut");
  }
  out.cubes = static_cast<int>(best.cubes.size());
  out.cubes_discarded = best.discarded;
  out.candidates = tried;
  out.rotation_index = best_rotation;
  out.exact_offset = best_offset;
  return out;
}

std::vector<Eigen::Matrix3d> spread_rotations(int count) {
  const auto halton = [](int i, int base) {
    double f = 1, r = 0;
    for (; i > 0; i /= base) {
      f /= base;
      r += f * (i % base);
    }
    return r;
  };
  std::vector<Eigen::Matrix3d> out{Eigen::Matrix3d::Identity()};
  for (int i = 1; static_cast<int>(out.size()) < count; ++i) {
    // Shoemake: (u1, u2, u3) uniform in the unit cube -> a uniform unit quaternion.
    const double u1 = halton(i, 2), u2 = halton(i, 3), u3 = halton(i, 5);
    const double two_pi = 6.283185307179586;
    const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(two_pi * u3), std::sqrt(1 - u1) * std::sin(two_pi * u2),
                               std::sqrt(1 - u1) * std::cos(two_pi * u2), std::sqrt(u1) * std::sin(two_pi * u3));
    out.push_back(q.normalized().toRotationMatrix());
  }
  return out;
}

Result<double> smallest_scale_for_one_cube(const TriangleMesh& unit_mesh, double from_scale,
                                           const CubeLatticeOptions& options) {
  const auto part = find_part(options.cube_part);
  if (!part) return make_error(ErrorCode::kInvalidArgument, "unknown cube part " + options.cube_part);
  const int steps = std::min(options.offset_steps, 3);
  // Does any placement hold one cube? Stops at the first that does.
  const auto fits = [&](double s) {
    const TriangleMesh m = scaled(unit_mesh, s);
    const SurfaceDistance surface(m);
    // A coarse field of this scaled mesh (never options.field: that is another mesh) makes the
    // many free-region tests cheap; answers stay exact.
    auto field = DistanceField::build(m, 3.0);
    const FreeRegion region(surface, options.free_region, field ? &*field : nullptr);
    Eigen::AlignedBox3d bbox;
    for (const auto& v : m.vertices) bbox.extend(v);
    for (const Eigen::Matrix3d& rot : options.rotations)
      for (int a = 0; a < steps; ++a)
        for (int b = 0; b < steps; ++b)
          for (int c = 0; c < steps; ++c) {
            const Eigen::Vector3d origin = bbox.min() + rot * (part->length_mm / steps * Eigen::Vector3d(a, b, c));
            if (!fill(region, options, rot, origin, part->length_mm, bbox, nullptr, true).cubes.empty()) return true;
          }
    return false;
  };
  double lo = from_scale, hi = from_scale * 2;
  while (!fits(hi)) {
    lo = hi;
    hi *= 2;
    if (hi > from_scale * 1000) return make_error(ErrorCode::kTooSmall, "no cube fits at any size up to 1000 times this one");
  }
  while (hi / lo > 1.02) {
    const double mid = std::sqrt(lo * hi);
    (fits(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace zomefab
