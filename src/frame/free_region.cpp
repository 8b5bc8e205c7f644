// The free region's tests (holds_sphere, holds_capsule): the sampled field's guaranteed bounds
// first, the exact surface distance (SurfaceDistance) when they cannot decide.
#include <algorithm>
#include <vector>

#include "zomefab/distance_field.hpp"
#include "zomefab/free_region.hpp"

namespace zomefab {

bool FreeRegion::holds_sphere(const Eigen::Vector3d& c, double radius) const {
  const double need = radius + spec_.depth_mm();
  if (field_) {
    // Guaranteed bounds decide unless the true distance may be on either side of `need`.
    const DistanceField::Bounds d = field_->bounds(c);
    if (d.lower >= need) return true;
    if (d.upper < need) return false;
  }
  return surface_->signed_distance(c) >= need;
}

bool FreeRegion::holds_capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const {
  const double need = radius + spec_.depth_mm();
  // The signed distance is 1-Lipschitz: if it is >= need + h at the midpoint of a piece of
  // half-length h, the whole piece is fine. Bisect until that holds or a point fails.
  // With a field, its bounds are tried first at every midpoint: lower >= need + h proves the
  // piece (the exact test would pass it too), upper < need disproves the capsule (the exact
  // distance there is < need). Undecided pieces are split while h >= one voxel; shorter ones
  // ask the exact distance, as the exact-only version does. The pieces are the same binary tree
  // as the exact-only version's, so the answers agree except where the exact version accepts a
  // piece of h < 0.05 mm by its midpoint (the documented slack).
  const double field_split = field_ ? std::max(field_->voxel_mm(), 0.05) : 0.0;
  struct Piece {
    Eigen::Vector3d a, b;
  };
  std::vector<Piece> stack{{a, b}};
  int budget = 1 << 16;
  while (!stack.empty()) {
    if (--budget < 0) return false;  // cannot prove it: treat as outside
    const Piece piece = stack.back();
    stack.pop_back();
    const Eigen::Vector3d m = 0.5 * (piece.a + piece.b);
    const double h = 0.5 * (piece.b - piece.a).norm();
    if (field_) {
      const DistanceField::Bounds fb = field_->bounds(m);
      if (fb.upper < need) return false;
      if (fb.lower >= need + h) continue;
      if (h >= field_split) {
        stack.push_back({piece.a, m});
        stack.push_back({m, piece.b});
        continue;
      }
    }
    const double d = surface_->signed_distance(m);
    if (d < need) return false;
    // Pieces shorter than 0.1 mm are judged by their midpoint: at most 0.05 mm of slack.
    if (d >= need + h || h < 0.05) continue;
    stack.push_back({piece.a, m});
    stack.push_back({m, piece.b});
  }
  return true;
}

}  // namespace zomefab
