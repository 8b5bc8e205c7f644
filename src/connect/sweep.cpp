// Swept-motion tests: a piece moving in along a straight line against another piece (rays
// against a CGAL AABB tree, through SurfaceRaycaster) and against the frame's capsules (a grid
// in the plane across the motion). See connect.hpp.
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>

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

// Rays from the vertices of `from` along `dir` that hit `to`; vertices whose ray cannot reach
// `to`'s box are skipped without a query.
void count_hits(const TriangleMesh& from, const Eigen::Vector3d& dir, const Eigen::AlignedBox3d& tb, const SurfaceRaycaster& rays,
                std::size_t stride, SweepHit& out) {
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
  if (candidates.empty()) return;
  std::atomic<std::size_t> hits{0};
  std::atomic<std::size_t> first{std::numeric_limits<std::size_t>::max()};
  std::atomic<double> nearest{out.nearest_mm};
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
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
                       const SurfaceRaycaster& still_rays, int stride) {
  SweepHit out;
  const auto step = static_cast<std::size_t>(std::max(1, stride));
  count_hits(moving, dir, still_box, still_rays, step, out);
  count_hits(still, -dir, moving_box, moving_rays, step, out);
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
