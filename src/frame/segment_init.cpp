#include "zomefab/segment_init.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "zomefab/collision.hpp"

namespace zomefab {

namespace {

// Which segment a point belongs to: the segment of the nearest surface sample (hash grid).
class SegmentLocator {
 public:
  SegmentLocator(const SurfaceSamples& samples, const Segmentation& seg, double cell) : samples_(samples), cell_(cell) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      segment_.push_back(seg.face_segment[static_cast<std::size_t>(samples.triangles[i])]);
      grid_[key(cell_of(samples.points[i]))].push_back(static_cast<int>(i));
    }
  }
  int segment_of(const Eigen::Vector3d& p) const {
    const auto c = cell_of(p);
    double best = std::numeric_limits<double>::infinity();
    int who = -1;
    for (int ring = 0; ring < 64; ++ring) {
      // Every sample outside the rings searched so far is at least ring·cell away.
      if (who >= 0 && best <= (ring - 1) * cell_ * (ring - 1) * cell_) break;
      for (int i = -ring; i <= ring; ++i)
        for (int j = -ring; j <= ring; ++j)
          for (int k = -ring; k <= ring; ++k) {
            if (std::max({std::abs(i), std::abs(j), std::abs(k)}) != ring) continue;
            const auto it = grid_.find(key({c[0] + i, c[1] + j, c[2] + k}));
            if (it == grid_.end()) continue;
            for (int s : it->second) {
              const double d = (samples_.points[static_cast<std::size_t>(s)] - p).squaredNorm();
              if (d < best) {
                best = d;
                who = s;
              }
            }
          }
    }
    return who < 0 ? -1 : segment_[static_cast<std::size_t>(who)];
  }

 private:
  std::array<std::int64_t, 3> cell_of(const Eigen::Vector3d& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell_)), static_cast<std::int64_t>(std::floor(p.y() / cell_)),
            static_cast<std::int64_t>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    return (static_cast<std::uint64_t>(c[0] & 0x1FFFFF) << 42) | (static_cast<std::uint64_t>(c[1] & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(c[2] & 0x1FFFFF);
  }
  const SurfaceSamples& samples_;
  double cell_;
  std::vector<int> segment_;
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;
};

// A frame being assembled: positions, hole use, collision index.
class Assembly {
 public:
  Assembly(const Frame& base, const FreeRegion& region) : f_(base), region_(region), index_(24.0, base.geometry.clearance) {
    // Ids: ball i is i, strut s is kStrutBase + s (index_frame's numbering would clash with
    // the balls added later).
    for (std::size_t i = 0; i < f_.balls.size(); ++i) index_.insert(static_cast<int>(i), ball_shape(f_, static_cast<int>(i)));
    for (std::size_t s = 0; s < f_.struts.size(); ++s) index_.insert(kStrutBase + static_cast<int>(s), strut_shape(f_, static_cast<int>(s)));
    for (std::size_t i = 0; i < f_.balls.size(); ++i) at_.emplace(f_.balls[i].position, static_cast<int>(i));
    holes_.assign(f_.balls.size(), 0);
    for (const Strut& s : f_.struts) {
      holes_[static_cast<std::size_t>(s.ball_a)] |= std::uint64_t{1} << s.hole_a;
      holes_[static_cast<std::size_t>(s.ball_b)] |= std::uint64_t{1} << s.hole_b;
    }
  }
  const Frame& frame() const { return f_; }
  std::optional<int> ball_at(const GVec3& p) const {
    const auto it = at_.find(p);
    return it == at_.end() ? std::nullopt : std::optional<int>(it->second);
  }
  bool ball_fits(const GVec3& p) const {
    if (at_.count(p)) return false;
    const Eigen::Vector3d mm = f_.transform.to_mm(p);
    return region_.holds_sphere(mm, f_.geometry.ball_radius) && index_.is_free({mm, mm, f_.geometry.ball_radius, -7, -7});
  }
  int add_ball(const GVec3& p) {
    const int id = f_.add_ball(p);
    at_.emplace(p, id);
    holes_.push_back(0);
    const Eigen::Vector3d mm = f_.ball_mm(id);
    index_.insert(id, {mm, mm, f_.geometry.ball_radius, id, id});
    return id;
  }
  // Can a strut join ball a (existing, or -1 for a ball about to be placed at `pa`) to ball b?
  std::optional<StrutMatch> strut_fits(int a, const GVec3& pa, int b, const GVec3& pb, const std::vector<StrutPart>& parts) const {
    const auto m = match_strut(pb - pa, parts);
    if (!m) return std::nullopt;
    const int ha = m->hole, hb = hole(m->hole).opposite;
    if (a >= 0 && ((holes_[static_cast<std::size_t>(a)] >> ha) & 1)) return std::nullopt;
    if (b >= 0 && ((holes_[static_cast<std::size_t>(b)] >> hb) & 1)) return std::nullopt;
    const Eigen::Vector3d ma = f_.transform.to_mm(pa), mb = f_.transform.to_mm(pb);
    const double r = f_.geometry.strut_radius(m->part.color);
    if (!region_.holds_capsule(ma, mb, r)) return std::nullopt;
    if (!index_.is_free({ma, mb, r, a >= 0 ? a : -8, b >= 0 ? b : -9})) return std::nullopt;
    return m;
  }
  void add_strut(int a, int b) {
    const auto s = f_.add_strut(a, b);
    const Strut& st = f_.struts[static_cast<std::size_t>(*s)];
    holes_[static_cast<std::size_t>(a)] |= std::uint64_t{1} << st.hole_a;
    holes_[static_cast<std::size_t>(b)] |= std::uint64_t{1} << st.hole_b;
    index_.insert(kStrutBase + *s, strut_shape(f_, *s));
  }

 private:
  static constexpr int kStrutBase = 1 << 26;
  Frame f_;
  const FreeRegion& region_;
  CollisionIndex index_;
  std::unordered_map<GVec3, int, GVec3Hash> at_;
  std::vector<std::uint64_t> holes_;
};

}  // namespace

Result<SegmentFillResult> fill_segments(const Frame& base, const TriangleMesh& mesh, const SurfaceDistance& surface,
                                        const Segmentation& seg, const SurfaceSamples& samples, const CubeLatticeOptions& lattice,
                                        const SegmentFillOptions& options) {
  if (base.balls.empty()) return make_error(ErrorCode::kInvalidArgument, "no base frame to add segments to");
  if (samples.triangles.size() != samples.size()) return make_error(ErrorCode::kInvalidArgument, "samples carry no triangles");
  SegmentFillResult out;
  const FreeRegion region(surface, base.free_region, lattice.field);
  const SegmentLocator locate(samples, seg, 15.0);
  const auto part = find_part(lattice.cube_part);
  if (!part) return make_error(ErrorCode::kInvalidArgument, "unknown cube part " + lattice.cube_part);

  // Offsets of a segment's lattice from the base lattice: zero and every short strut vector, so
  // that a segment's balls sit one strut from where base balls would be.
  std::vector<GVec3> offsets{GVec3{}};
  for (const char* name : {"B0", "Y0", "R0", "R00"})
    for (const Hole& h : holes())
      if (h.color == find_part(name)->color) offsets.push_back(strut_vector(h.index, *find_part(name)));

  Assembly as(base, region);
  double total_area = 0;
  for (double a : seg.area) total_area += a;
  for (int s = 0; s < seg.count; ++s) {
    if (seg.area[static_cast<std::size_t>(s)] < options.min_area_fraction * total_area) continue;
    Eigen::AlignedBox3d box;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (seg.face_segment[static_cast<std::size_t>(samples.triangles[i])] == s) box.extend(samples.points[i]);
    if (box.isEmpty()) continue;
    CubeLatticeOptions one = lattice;
    one.rotations = {base.transform.rotation};
    one.base_origin_mm = base.transform.translation;
    one.exact_offsets = offsets;
    one.box = box;
    one.cube_filter = [&](const Eigen::Vector3d& c) { return locate.segment_of(c) == s; };
    auto r = cube_lattice_frame(mesh, surface, one);
    if (!r) continue;  // nothing fits in this segment
    const Frame& sf = r->frame;
    // Merge: reuse balls at the same exact place, add the others where they are free.
    std::vector<int> id(sf.balls.size(), -1);
    int added = 0;
    for (std::size_t i = 0; i < sf.balls.size(); ++i) {
      const GVec3& p = sf.balls[i].position;
      if (auto e = as.ball_at(p)) {
        id[i] = *e;
      } else if (as.ball_fits(p)) {
        id[i] = as.add_ball(p);
        ++added;
      }
    }
    for (const Strut& st : sf.struts) {
      const int a = id[static_cast<std::size_t>(st.ball_a)], b = id[static_cast<std::size_t>(st.ball_b)];
      if (a < 0 || b < 0) continue;
      if (as.strut_fits(a, as.frame().balls[static_cast<std::size_t>(a)].position, b,
                        as.frame().balls[static_cast<std::size_t>(b)].position, catalogue(options.join_parts)))
        as.add_strut(a, b);
    }
    if (added > 0) {
      ++out.segments_filled;
      out.balls_added += added;
    }
  }

  // Join every piece to a piece holding the base frame, by one strut or two. The base frame has
  // one piece per separate part of the model (cube_lattice.hpp); its balls come first.
  const auto base_roots = [&](const std::vector<int>& comp) {
    std::set<int> roots;
    for (std::size_t i = 0; i < base.balls.size(); ++i) roots.insert(comp[i]);
    return roots;
  };
  const std::vector<StrutPart> parts = catalogue(options.join_parts);
  std::vector<GVec3> step;
  for (const Hole& h : holes())
    for (const StrutPart& p : parts)
      if (p.color == h.color) step.push_back(strut_vector(h.index, p));
  bool progress = true;
  while (progress) {
    progress = false;
    const std::vector<int> comp = as.frame().ball_components();
    const std::set<int> main = base_roots(comp);
    std::map<int, std::vector<int>> pieces;
    for (std::size_t i = 0; i < comp.size(); ++i)
      if (!main.count(comp[i])) pieces[comp[i]].push_back(static_cast<int>(i));
    if (pieces.empty()) break;
    std::vector<std::vector<int>> order;
    for (auto& [root, balls] : pieces) order.push_back(balls);
    std::stable_sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
    const auto in_main = [&](int b) { return main.count(comp[static_cast<std::size_t>(b)]) > 0; };
    for (const auto& piece : order) {
      bool joined = false;
      for (int b : piece) {
        const GVec3 pb = as.frame().balls[static_cast<std::size_t>(b)].position;
        for (const GVec3& v : step) {  // one strut
          const auto a = as.ball_at(pb + v);
          if (!a || !in_main(*a)) continue;
          if (as.strut_fits(b, pb, *a, pb + v, parts)) {
            as.add_strut(b, *a);
            out.join_struts += 1;
            joined = true;
            break;
          }
        }
        if (joined) break;
      }
      for (std::size_t i = 0; i < piece.size() && !joined && options.max_join_struts >= 2; ++i) {
        const int b = piece[i];
        const GVec3 pb = as.frame().balls[static_cast<std::size_t>(b)].position;
        for (std::size_t u = 0; u < step.size() && !joined; ++u) {  // two struts through a new ball x
          const GVec3 x = pb + step[u];
          if (!as.ball_fits(x)) continue;
          if (!as.strut_fits(b, pb, -1, x, parts)) continue;
          for (const GVec3& w : step) {
            const auto a = as.ball_at(x + w);
            if (!a || !in_main(*a)) continue;
            if (!as.strut_fits(-1, x, *a, x + w, parts)) continue;
            const int xi = as.add_ball(x);
            // Re-check the first strut against the new ball's own neighbourhood is not needed:
            // the ball was free of every part, and both struts end in it.
            as.add_strut(b, xi);
            as.add_strut(xi, *a);
            out.join_struts += 2;
            out.join_balls += 1;
            joined = true;
            break;
          }
        }
      }
      if (joined) {
        ++out.pieces_joined;
        progress = true;
        break;  // the main piece changed: recompute
      }
    }
  }

  // Keep the base frame's pieces only.
  const Frame& f = as.frame();
  const std::vector<int> comp = f.ball_components();
  const std::set<int> main = base_roots(comp);
  Frame kept;
  kept.transform = f.transform;
  kept.geometry = f.geometry;
  kept.free_region = f.free_region;
  std::vector<int> id(f.balls.size(), -1);
  std::map<int, int> dropped;
  for (std::size_t i = 0; i < f.balls.size(); ++i) {
    if (main.count(comp[i])) id[i] = kept.add_ball(f.balls[i].position);
    else ++dropped[comp[i]];
  }
  for (const Strut& s : f.struts)
    if (id[static_cast<std::size_t>(s.ball_a)] >= 0) kept.add_strut(id[static_cast<std::size_t>(s.ball_a)], id[static_cast<std::size_t>(s.ball_b)]);
  out.pieces_dropped = static_cast<int>(dropped.size());
  out.frame = std::move(kept);
  return out;
}

}  // namespace zomefab
