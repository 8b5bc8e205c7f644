// Collision geometry of Zome parts and a spatial index over them, so that "is this new part
// free of every other part" is a query over a few neighbours instead of the whole frame.
// Parts are capsules in model millimetres: a ball is a sphere (segment of zero length), a strut
// shaft is a segment between its two ball centres with the circumradius of its cross-section.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/zome.hpp"

namespace zomefab {

// Closest distance between segments [p0,p1] and [q0,q1] (either may be a point).
double segment_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);
double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// One part as the collision model sees it. Struts carry their end balls: a strut never
// collides with its own end balls, and two struts that share a ball meet inside it (each in
// its own hole: a ball can hold all 62 holes at once), so such pairs are not tested.
struct PartShape {
  Eigen::Vector3d a, b;  // centres; a == b for a ball
  double radius = 0;
  int ball_a = -1, ball_b = -1;  // for a ball: its own id in both
  bool is_ball() const { return ball_a == ball_b; }
};

// Do two parts overlap, given the clearance they must keep?
bool parts_collide(const PartShape& p, const PartShape& q, double clearance);

// The shape of ball i / strut s of a frame, in model millimetres.
PartShape ball_shape(const Frame& frame, int ball);
PartShape strut_shape(const Frame& frame, int strut);

// A uniform hash grid of parts. Ids are the caller's (ball id, or strut id offset by the caller).
class CollisionIndex {
 public:
  explicit CollisionIndex(double cell_mm = 24.0, double clearance_mm = 1.0);
  void insert(int id, const PartShape& shape);
  void remove(int id);
  bool contains(int id) const { return shapes_.count(id) != 0; }
  // Ids of stored parts that collide with `shape` (ignoring those that share an end ball).
  std::vector<int> colliding(const PartShape& shape) const;
  bool is_free(const PartShape& shape) const;
  std::size_t size() const { return shapes_.size(); }

 private:
  using CellKey = std::uint64_t;
  template <class F>
  void for_cells(const PartShape& s, double pad, F&& f) const;
  double cell_;
  double clearance_;
  double max_radius_ = 0;
  std::unordered_map<CellKey, std::vector<int>> cells_;
  std::unordered_map<int, PartShape> shapes_;
};

// An index of every ball (id = ball) and strut (id = balls.size() + strut) of a frame.
CollisionIndex index_frame(const Frame& frame);

}  // namespace zomefab
