// The frame's parts seen along one direction (private to src/connect): a grid in the plane
// across the direction, so that a ray from a piece vertex along it is tested against the few
// parts whose shadow covers the vertex.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "zomefab/collision.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab {

// An orthonormal basis with `dir` as its third axis.
struct SweepBasis {
  explicit SweepBasis(const Eigen::Vector3d& d);
  Eigen::Vector3d dir, e1, e2;
  Eigen::Vector2d flat(const Eigen::Vector3d& p) const { return {p.dot(e1), p.dot(e2)}; }
};

// sweep_blocked with the boxes and ray trees already built (the order search tests many pairs).
// `stride` > 1 casts rays from every stride-th vertex only (a screening test: a contact a few
// rays wide can slip through). `first_only` stops at the first blocking ray (for a yes or no:
// `rays` is then at least 1, `at` and `nearest_mm` those of the rays cast).
SweepHit sweep_blocked(const TriangleMesh& moving, const Eigen::AlignedBox3d& moving_box, const SurfaceRaycaster& moving_rays,
                       const Eigen::Vector3d& dir, const TriangleMesh& still, const Eigen::AlignedBox3d& still_box,
                       const SurfaceRaycaster& still_rays, int stride = 1, bool first_only = false);

// Whether `moving`'s box, stretched far along +dir, meets `still`'s: the pairs worth a sweep test.
bool swept_boxes_meet(const Eigen::AlignedBox3d& moving, const Eigen::Vector3d& dir, const Eigen::AlignedBox3d& still);

// A topological order of the relation `before` ((a, b): a goes on before b) over the pieces
// that move (`moves[i]`), the lowest along `up` (`height[i]`) first among those free to go;
// pieces on or after a cycle, and those that do not move, are left unplaced. The pieces of a
// subassembly go as one (pairs within it are ignored), when all of them move, at the height of
// the lowest.
AssemblyOrder topological_order(const std::vector<std::pair<int, int>>& before, const std::vector<double>& height,
                                const std::vector<char>& moves, const std::vector<Subassembly>& subassemblies = {});

class FrameSweepGrid {
 public:
  FrameSweepGrid(const Frame& frame, const Eigen::Vector3d& dir, double clearance_mm, double cell_mm = 8.0);
  // Parts (balls, then struts offset by the ball count) that rays from every stride-th vertex
  // of `moving` along +dir come within a part's radius + clearance of; the balls of `own_balls`
  // (those the piece's pegs plug into) and their struts are exempt for vertices within 15 mm of
  // such a ball's centre (the peg's nub and shaft root), and obstacles farther out.
  std::vector<int> hits(const TriangleMesh& moving, const std::vector<int>& own_balls, int stride = 1) const;

 private:
  std::int64_t cell(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
  static std::uint64_t key(std::int64_t i, std::int64_t j) {
    return (static_cast<std::uint64_t>(i & 0xFFFFFFFF) << 32) | static_cast<std::uint64_t>(j & 0xFFFFFFFF);
  }
  SweepBasis basis_;
  double cell_, clearance_, top_ = 0;
  int balls_ = 0;
  std::vector<PartShape> parts_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

}  // namespace zomefab
