// The printed peg (the paper's "tenon", §5.2): a nub of the hole's shape that plugs into a free
// hole of a frame ball, on a shaft that runs along the hole's axis to the piece's inner surface,
// widening to a boss where it is fused with the piece. Pure geometry: closed, outward triangle
// meshes built from convex polygon rings (src/connect/peg_shape.cpp).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/zome.hpp"

namespace zomefab {

// Sizes of the hole and of a moulded strut's nub (../shared/reference/zome-system.md).
struct HoleSection {
  double mouth_mm;   // ball centre to the hole's mouth along the axis
  double depth_mm;   // straight socket below the mouth
};
HoleSection hole_section(Color color);

// The hole's outline in its own plane (2D, mm, centred on the axis), counter-clockwise seen from
// outside the ball, with x along the hole's reference direction (hole_frame): the blue golden
// rectangle 3.38 × 2.09 (long side along x), the yellow triangle of side 3.38 (a corner on +x),
// the red pentagon of side 2.09 (a corner on +x).
std::vector<Eigen::Vector2d> hole_outline(Color color);

// How a hole is turned about its own axis, the same on every ball (zome-system.md): `axis` the
// unit hole direction, `ref` a unit vector perpendicular to it: for blue the rectangle's long
// side (towards the two nearest red axes), for yellow and red the direction of one corner
// (towards the nearest red axis, resp. the nearest yellow axis). vZome coordinates (the frame's
// rotation takes them into the model).
struct HoleFrame {
  Eigen::Vector3d axis, ref;
};
HoleFrame hole_frame(int hole);

struct PegShapeOptions {
  // Gap between the nub and the hole's wall, per side, mm. The ZomeFab authors' tenons that fit
  // used about 0.10 mm; `zomefab coupon` prints several so a user can choose.
  double clearance_mm = 0.15;
  double nub_length_mm = 3.2;     // straight part inside the hole, from the mouth (socket 3.4 mm)
  double chamfer_mm = 0.4;        // the tip's edges bevelled by this much, over this length
  double ball_gap_mm = 0.4;       // the shaft stops this far outside the mouth (the nub bridges it)
  // Shaft: the strut's own section (the nub's scaled by φ: blue 5.46 × 3.38 mm) times this.
  double shaft_scale = 1.0;
  // Boss at the root: the shaft widens to boss_scale × its section over boss_length_mm, so it
  // does not snap where it meets the shell.
  double boss_scale = 1.8;
  double boss_length_mm = 4.0;
  double sink_mm = 1.2;           // the root goes this far into the shell beyond its inner surface
};

// A peg in its hole's frame: +z along the hole axis out of the ball (z = 0 at the ball centre),
// +x along HoleFrame::ref. The nub's tip is at mouth - nub_length, the shaft runs from
// mouth + ball_gap to `root_mm` (the shaft's end inside the shell), the boss covers its last
// boss_length_mm. Closed, outward, 2-manifold. root_mm must exceed mouth + ball_gap + boss_length.
TriangleMesh peg_mesh_local(Color color, double root_mm, const PegShapeOptions& options = {});

// The same peg in model millimetres for `ball` and `hole` of `frame`.
TriangleMesh peg_mesh(const Frame& frame, int ball, int hole, double root_mm, const PegShapeOptions& options = {});

// Circumradius of the peg's widest section (the boss), mm: for collision tests as a capsule.
double peg_boss_radius(Color color, const PegShapeOptions& options = {});
double peg_shaft_radius(Color color, const PegShapeOptions& options = {});

}  // namespace zomefab
