// Swept-motion tests: a piece moving in along a straight line against another piece (rays
// against a CGAL AABB tree, through SurfaceRaycaster) and against the frame's capsules (a grid
// in the plane across the motion). See connect.hpp.
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <vector>

#include "connect/sweep_grid.hpp"
#include "zomefab/collision.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {

Eigen::AlignedBox3d box_of(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

// The highest point of `to` (along the basis's direction) over each cell of a grid across it:
// a ray from p along the direction can only hit `to` where the cell under p holds a triangle
// that reaches at least as high as p. Each triangle marks the cells of its flat bounding box
// (padded a little), so the test is conservative: the rays it skips would have missed.
class ShadowGrid {
 public:
  ShadowGrid(const TriangleMesh& to, const SweepBasis& basis, const Eigen::AlignedBox2d& flat) : basis_(basis), lo_(flat.min()) {
    const Eigen::Vector2d size = flat.sizes();
    const double side = std::max({size.x(), size.y(), 1e-9});
    // About two triangles a cell: finer than the triangles only adds cells each one marks.
    const double cells = std::clamp(std::sqrt(static_cast<double>(to.triangles.size()) / 2.0), 8.0, 1024.0);
    cell_ = side / cells;
    nx_ = static_cast<int>(std::floor(size.x() / cell_)) + 1;
    ny_ = static_cast<int>(std::floor(size.y() / cell_)) + 1;
    top_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), -std::numeric_limits<double>::infinity());
    constexpr double kPad = 1e-6;  // mm: rounding between the projections and the ray's hit
    for (const auto& t : to.triangles) {
      Eigen::AlignedBox2d b;
      double high = -std::numeric_limits<double>::infinity();
      for (int k : t) {
        const Eigen::Vector3d& v = to.vertices[static_cast<std::size_t>(k)];
        b.extend(basis_.flat(v));
        high = std::max(high, v.dot(basis_.dir));
      }
      const int i0 = ix(b.min().x() - kPad), i1 = ix(b.max().x() + kPad), j0 = iy(b.min().y() - kPad), j1 = iy(b.max().y() + kPad);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          double& c = top_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
          c = std::max(c, high + kPad);
        }
    }
  }
  bool may_hit(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d f = basis_.flat(p);
    return p.dot(basis_.dir) <= top_[static_cast<std::size_t>(iy(f.y())) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix(f.x()))];
  }

 private:
  int ix(double x) const { return std::clamp(static_cast<int>(std::floor((x - lo_.x()) / cell_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(static_cast<int>(std::floor((y - lo_.y()) / cell_)), 0, ny_ - 1); }
  const SweepBasis& basis_;
  Eigen::Vector2d lo_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<double> top_;
};

// Rays from the vertices of `from` along `dir` that hit `to`; vertices whose ray cannot reach
// `to` (outside its box seen along dir, or off its shadow grid) are skipped without a query.
// With `first_only`, stops at the first hit (rays counts at least one, `at` and `nearest_mm`
// are then whichever ray came first).
void count_hits(const TriangleMesh& from, const Eigen::Vector3d& dir, const TriangleMesh& to, const Eigen::AlignedBox3d& tb,
                const SurfaceRaycaster& rays, std::size_t stride, bool first_only, SweepHit& out) {
  if (tb.isEmpty()) return;
  const SweepBasis basis(dir);
  // The target's box seen along dir: a 2D box and the largest height.
  Eigen::AlignedBox2d flat;
  double top = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner = tb.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    flat.extend(basis.flat(corner));
    top = std::max(top, corner.dot(dir));
  }
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < from.vertices.size(); i += stride) {
    const Eigen::Vector3d& p = from.vertices[i];
    if (p.dot(dir) > top || !flat.contains(basis.flat(p))) continue;
    candidates.push_back(i);
  }
  // Worth a grid when the rays it may save outnumber the triangles it costs (a ray through the
  // AABB tree costs some ten times a triangle's marking).
  if (candidates.size() * 10 > to.triangles.size()) {
    const ShadowGrid shadow(to, basis, flat);
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(), [&](std::size_t i) { return !shadow.may_hit(from.vertices[i]); }),
                     candidates.end());
  }
  if (candidates.empty()) return;
  std::atomic<std::size_t> hits{0};
  std::atomic<std::size_t> first{std::numeric_limits<std::size_t>::max()};
  std::atomic<double> nearest{out.nearest_mm};
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
    if (first_only && hits.load(std::memory_order_relaxed) > 0) return;
    const std::size_t i = candidates[k];
    if (const auto h = rays.first_hit(from.vertices[i], dir)) {
      ++hits;
      for (double cur = nearest.load(); h->t < cur && !nearest.compare_exchange_weak(cur, h->t);) {
      }
      std::size_t cur = first.load();
      while (i < cur && !first.compare_exchange_weak(cur, i)) {
      }
    }
  });
  out.rays += hits.load();
  out.nearest_mm = nearest.load();
  if (hits.load() > 0 && out.at == Eigen::Vector3d::Zero()) out.at = from.vertices[first.load()];
}

}  // namespace

SweepBasis::SweepBasis(const Eigen::Vector3d& d) : dir(d.normalized()) {
  const Eigen::Vector3d a = std::abs(dir.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = dir.cross(a).normalized();
  e2 = dir.cross(e1);
}

SweepHit sweep_blocked(const TriangleMesh& moving, const Eigen::Vector3d& dir, const TriangleMesh& still) {
  const Eigen::Vector3d d = dir.normalized();
  const SurfaceRaycaster moving_rays(moving), still_rays(still);
  return sweep_blocked(moving, box_of(moving), moving_rays, d, still, box_of(still), still_rays);
}

SweepHit sweep_blocked(const TriangleMesh& moving, const Eigen::AlignedBox3d& moving_box, const SurfaceRaycaster& moving_rays,
                       const Eigen::Vector3d& dir, const TriangleMesh& still, const Eigen::AlignedBox3d& still_box,
                       const SurfaceRaycaster& still_rays, int stride, bool first_only) {
  SweepHit out;
  const auto step = static_cast<std::size_t>(std::max(1, stride));
  count_hits(moving, dir, still, still_box, still_rays, step, first_only, out);
  if (first_only && out.rays > 0) return out;
  count_hits(still, -dir, moving, moving_box, moving_rays, step, first_only, out);
  return out;
}

bool swept_boxes_meet(const Eigen::AlignedBox3d& moving, const Eigen::Vector3d& dir, const Eigen::AlignedBox3d& still) {
  Eigen::AlignedBox3d swept = moving;
  swept.extend(moving.min() + 1e4 * dir);
  swept.extend(moving.max() + 1e4 * dir);
  return swept.intersects(still);
}

FrameSweepGrid::FrameSweepGrid(const Frame& frame, const Eigen::Vector3d& dir, double clearance_mm, double cell_mm)
    : basis_(dir), cell_(cell_mm), clearance_(clearance_mm), balls_(static_cast<int>(frame.balls.size())) {
  for (int i = 0; i < balls_; ++i) parts_.push_back(ball_shape(frame, i));
  for (int s = 0; s < static_cast<int>(frame.struts.size()); ++s) parts_.push_back(strut_shape(frame, s));
  top_ = -std::numeric_limits<double>::infinity();
  for (int id = 0; id < static_cast<int>(parts_.size()); ++id) {
    const PartShape& p = parts_[static_cast<std::size_t>(id)];
    const double pad = p.radius + clearance_;
    top_ = std::max({top_, p.a.dot(basis_.dir) + pad, p.b.dot(basis_.dir) + pad});
    const Eigen::Vector2d a = basis_.flat(p.a), b = basis_.flat(p.b);
    const Eigen::Vector2d lo = a.cwiseMin(b).array() - pad, hi = a.cwiseMax(b).array() + pad;
    for (auto i = cell(lo.x()); i <= cell(hi.x()); ++i)
      for (auto j = cell(lo.y()); j <= cell(hi.y()); ++j) cells_[key(i, j)].push_back(id);
  }
}

std::vector<int> FrameSweepGrid::hits(const TriangleMesh& moving, const std::vector<int>& own_balls, int stride) const {
  // A piece's own pegs sit in their balls, beside that ball's struts: near such a ball (within
  // kOwnBallReach of its centre) the ball and its struts are not obstacles; farther out they are.
  constexpr double kOwnBallReach = 15.0;
  std::vector<char> own(static_cast<std::size_t>(balls_), 0);
  std::vector<Eigen::Vector3d> own_centres;
  for (int b : own_balls)
    if (b >= 0 && b < balls_) own[static_cast<std::size_t>(b)] = 1, own_centres.push_back(parts_[static_cast<std::size_t>(b)].a);
  const auto exempt = [&](const PartShape& s, const Eigen::Vector3d& p) {
    for (int b : {s.ball_a, s.ball_b}) {
      if (b < 0 || !own[static_cast<std::size_t>(b)]) continue;
      if ((p - parts_[static_cast<std::size_t>(b)].a).norm() < kOwnBallReach) return true;
    }
    return false;
  };
  std::vector<char> hit(parts_.size(), 0);
  const std::size_t step = static_cast<std::size_t>(std::max(1, stride));
  for (std::size_t v = 0; v < moving.vertices.size(); v += step) {
    const Eigen::Vector3d& p = moving.vertices[v];
    const double h = p.dot(basis_.dir);
    if (h > top_) continue;
    const Eigen::Vector2d f = basis_.flat(p);
    const auto c = cells_.find(key(cell(f.x()), cell(f.y())));
    if (c == cells_.end()) continue;
    const Eigen::Vector3d far = p + (top_ - h + 1.0) * basis_.dir;
    for (int id : c->second) {
      if (hit[static_cast<std::size_t>(id)]) continue;
      const PartShape& s = parts_[static_cast<std::size_t>(id)];
      if (exempt(s, p)) continue;
      if (segment_segment_distance(p, far, s.a, s.b) < s.radius + clearance_) hit[static_cast<std::size_t>(id)] = 1;
    }
  }
  std::vector<int> out;
  for (int id = 0; id < static_cast<int>(hit.size()); ++id)
    if (hit[static_cast<std::size_t>(id)]) out.push_back(id);
  return out;
}

std::vector<int> sweep_frame_hits(const Frame& frame, const TriangleMesh& moving, const Eigen::Vector3d& dir,
                                  const std::vector<int>& own_balls, double clearance_mm, int stride) {
  return FrameSweepGrid(frame, dir, clearance_mm).hits(moving, own_balls, stride);
}

}  // namespace zomefab
