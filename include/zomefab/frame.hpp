// A Zome frame: balls at exact lattice positions, struts between them, and the one rigid
// transform that places the whole frame in the scaled model (every ball shares one orientation).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/golden.hpp"
#include "zomefab/zome.hpp"

namespace zomefab {

// model_mm = rotation · (scale · p) + translation, p in vZome units. scale is kMmPerUnit:
// real parts have one size, so only the rotation and translation are free.
struct FrameTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double mm_per_unit = kMmPerUnit;

  Eigen::Vector3d to_mm(const GVec3& p) const { return rotation * (mm_per_unit * p.to_double()) + translation; }
  Eigen::Vector3d to_mm(const Eigen::Vector3d& units) const { return rotation * (mm_per_unit * units) + translation; }
  Eigen::Vector3d direction_to_mm(const Eigen::Vector3d& d) const { return rotation * d; }
};

struct Ball {
  GVec3 position;  // vZome units, exact
};

struct Strut {
  int ball_a = -1, ball_b = -1;  // indices into Frame::balls
  int hole_a = -1, hole_b = -1;  // hole used at each end (hole_b == opposite of hole_a)
  Color color = Color::kBlue;
  int size = 0;                  // -1 (R00), 0, 1, 2, 3
  std::string part_name() const;
};

// The settings a frame was built for, carried with it so a validator can re-check it alone.
struct FreeRegionSpec {
  double shell_thickness_mm = 2.5;  // printed shell
  double clearance_mm = 2.0;        // gap between the shell's inner surface and any Zome part
  double depth_mm() const { return shell_thickness_mm + clearance_mm; }
};

struct Frame {
  std::vector<Ball> balls;
  std::vector<Strut> struts;
  FrameTransform transform;
  FreeRegionSpec free_region;
  PartGeometry geometry;

  Eigen::Vector3d ball_mm(int i) const { return transform.to_mm(balls[static_cast<std::size_t>(i)].position); }
  // Adds a strut between two existing balls if their difference is a catalogue part;
  // returns its index or nullopt (the vector is not a Zome strut).
  std::optional<int> add_strut(int a, int b);
  int add_ball(const GVec3& p);
  // Number of struts per part name ("B0" -> 12, ...), in catalogue order when iterated by all_parts().
  std::map<std::string, int> part_counts() const;
  // Connected components of the ball/strut graph (0 for an empty frame).
  int component_count() const;
  // Each ball's component, numbered 0, 1, ... in the order of their first ball.
  std::vector<int> ball_components() const;
  std::vector<int> valence() const;
};

}  // namespace zomefab
