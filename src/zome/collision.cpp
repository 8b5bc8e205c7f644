#include "zomefab/collision.hpp"

#include <algorithm>
#include <cmath>

namespace zomefab {

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double segment_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                const Eigen::Vector3d& q1) {
  // Ericson, Real-Time Collision Detection, 5.1.9, with the degenerate cases handled.
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-12;
  double s = 0, t = 0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

bool parts_collide(const PartShape& p, const PartShape& q, double clearance) {
  const bool pb = p.is_ball(), qb = q.is_ball();
  if (pb && qb) {
    if (p.ball_a == q.ball_a) return false;  // the same ball
  } else if (pb || qb) {
    const PartShape& ball = pb ? p : q;
    const PartShape& strut = pb ? q : p;
    if (ball.ball_a == strut.ball_a || ball.ball_a == strut.ball_b) return false;  // its own end
  } else {
    // Struts sharing a ball leave it through different holes and only diverge from there.
    if (p.ball_a == q.ball_a || p.ball_a == q.ball_b || p.ball_b == q.ball_a || p.ball_b == q.ball_b) return false;
  }
  return segment_segment_distance(p.a, p.b, q.a, q.b) < p.radius + q.radius + clearance;
}

PartShape ball_shape(const Frame& frame, int ball) {
  const Eigen::Vector3d c = frame.ball_mm(ball);
  return {c, c, frame.geometry.ball_radius, ball, ball};
}

PartShape strut_shape(const Frame& frame, int strut) {
  const Strut& s = frame.struts[static_cast<std::size_t>(strut)];
  return {frame.ball_mm(s.ball_a), frame.ball_mm(s.ball_b), frame.geometry.strut_radius(s.color), s.ball_a, s.ball_b};
}

CollisionIndex::CollisionIndex(double cell_mm, double clearance_mm) : cell_(cell_mm), clearance_(clearance_mm) {}

template <class F>
void CollisionIndex::for_cells(const PartShape& s, double pad, F&& f) const {
  const Eigen::Vector3d lo = s.a.cwiseMin(s.b).array() - (s.radius + pad);
  const Eigen::Vector3d hi = s.a.cwiseMax(s.b).array() + (s.radius + pad);
  const auto cell_of = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell_)); };
  for (std::int64_t i = cell_of(lo.x()); i <= cell_of(hi.x()); ++i)
    for (std::int64_t j = cell_of(lo.y()); j <= cell_of(hi.y()); ++j)
      for (std::int64_t k = cell_of(lo.z()); k <= cell_of(hi.z()); ++k) {
        // 21 bits per axis: ±1e6 cells of 24 mm is far beyond any model.
        const CellKey key = (static_cast<CellKey>(i & 0x1FFFFF) << 42) | (static_cast<CellKey>(j & 0x1FFFFF) << 21) |
                            static_cast<CellKey>(k & 0x1FFFFF);
        f(key);
      }
}

void CollisionIndex::insert(int id, const PartShape& shape) {
  remove(id);
  shapes_.emplace(id, shape);
  max_radius_ = std::max(max_radius_, shape.radius);
  for_cells(shape, 0.0, [&](CellKey key) { cells_[key].push_back(id); });
}

void CollisionIndex::remove(int id) {
  const auto it = shapes_.find(id);
  if (it == shapes_.end()) return;
  for_cells(it->second, 0.0, [&](CellKey key) {
    auto c = cells_.find(key);
    if (c == cells_.end()) return;
    auto& v = c->second;
    v.erase(std::remove(v.begin(), v.end(), id), v.end());
    if (v.empty()) cells_.erase(c);
  });
  shapes_.erase(it);
}

std::vector<int> CollisionIndex::colliding(const PartShape& shape) const {
  std::vector<int> hits;
  // A stored part is registered in the cells its own box (radius included) covers, so padding
  // the query box by the clearance reaches every part closer than the two radii + clearance.
  for_cells(shape, clearance_, [&](CellKey key) {
    const auto c = cells_.find(key);
    if (c == cells_.end()) return;
    for (int id : c->second) {
      if (std::find(hits.begin(), hits.end(), id) != hits.end()) continue;
      if (parts_collide(shape, shapes_.at(id), clearance_)) hits.push_back(id);
    }
  });
  std::sort(hits.begin(), hits.end());
  return hits;
}

bool CollisionIndex::is_free(const PartShape& shape) const { return colliding(shape).empty(); }

CollisionIndex index_frame(const Frame& frame) {
  CollisionIndex index(24.0, frame.geometry.clearance);
  const int nb = static_cast<int>(frame.balls.size());
  for (int i = 0; i < nb; ++i) index.insert(i, ball_shape(frame, i));
  for (int s = 0; s < static_cast<int>(frame.struts.size()); ++s) index.insert(nb + s, strut_shape(frame, s));
  return index;
}

}  // namespace zomefab
