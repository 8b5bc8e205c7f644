// Whether two closed triangle meshes overlap as solids (private to the library; the validator's
// test of printed pieces). CGAL lives in cgal_intersect.cpp only.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab {

// True when the surfaces of `a` and `b` intersect (touching counts; exact predicates) or one
// solid contains the other. The containment test assumes closed meshes (inside by ray casting);
// for open ones it is a best guess.
bool solids_intersect(const TriangleMesh& a, const TriangleMesh& b);

// True when the surfaces of `a` and `b` meet (touching counts; exact predicates), without the
// containment test: for callers that know neither solid can hold the other (a peg, whose nub
// sits in a ball hole, against a shell piece), so no distance tree is built.
bool surfaces_intersect(const TriangleMesh& a, const TriangleMesh& b);

// One mesh's triangles boxed once, for surfaces_intersect against many small meshes (each
// candidate peg against the pieces near it: boxing a 30k-triangle piece anew for every
// candidate was most of the pegs' time). Keeps a pointer: the mesh must outlive it.
class TriangleBoxes {
 public:
  explicit TriangleBoxes(const TriangleMesh& mesh);
  // surfaces_intersect(other, mesh)
  bool meets(const TriangleMesh& other) const;
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }

 private:
  const TriangleMesh* mesh_;
  std::vector<Eigen::AlignedBox3d> boxes_;  // of the valid triangles
  std::vector<std::size_t> index_;          // their indices in mesh_->triangles
  Eigen::AlignedBox3d bounds_;
};

}  // namespace zomefab
