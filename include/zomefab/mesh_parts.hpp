// Which separate part of a model holds a point. A model of several closed parts (two figures
// side by side, a figure beside its base) gets one frame per part: a strut cannot cross the
// outside between them. Shared by the frame's lattice (cube_lattice.cpp) and the validator.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

class PartLocator {
 public:
  // `mesh` closed and outward; its parts as triangle_parts numbers them.
  explicit PartLocator(const TriangleMesh& mesh);
  int parts() const { return parts_; }
  // The first part (in triangle_parts' order) whose closed surface holds `p`; -1 if none.
  // A cavity belongs to no part; a part within another's cavity is found as itself. With one
  // part, 0 without a query (the caller knows `p` is inside).
  int part_of(const Eigen::Vector3d& p) const;

 private:
  int parts_ = 0;
  std::vector<Eigen::AlignedBox3d> boxes_;
  std::vector<SurfaceDistance> surfaces_;  // one per part, when there is more than one
};

}  // namespace zomefab
