// Small generated shapes with exactly known properties, shared by the tests.
#pragma once
#include <cmath>
#include <numbers>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab::test {

// An axis-aligned box [lo, hi], outward, 12 triangles.
inline TriangleMesh make_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

inline TriangleMesh make_cube(double side) { return make_box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(side)); }

// A frame of one Zome cube with edge `part` (B0 by default), placed with its first ball at `at` mm.
inline Frame make_cube_frame(const std::string& part = "B0", const Eigen::Vector3d& at = Eigen::Vector3d::Zero()) {
  Frame f;
  f.transform.translation = at;
  const auto p = *find_part(part);
  const GVec3 ex = strut_vector(0, p), ey = strut_vector(1, p), ez = strut_vector(2, p);
  for (int c = 0; c < 8; ++c) {
    GVec3 v{};
    if (c & 1) v = v + ex;
    if (c & 2) v = v + ey;
    if (c & 4) v = v + ez;
    f.add_ball(v);
  }
  for (int c = 0; c < 8; ++c)
    for (int axis = 0; axis < 3; ++axis)
      if (((c >> axis) & 1) == 0) f.add_strut(c, c | (1 << axis));
  return f;
}

}  // namespace zomefab::test
