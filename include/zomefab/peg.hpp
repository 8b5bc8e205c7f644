// The printed peg (the paper's "tenon", §5.2): a nub of the hole's shape that plugs into a free
// hole of a frame ball, on a shaft that runs along the hole's axis to the piece's inner surface,
// widening to a boss where it is fused with the piece. Pure geometry: closed, outward triangle
// meshes built from convex polygon rings (src/connect/peg_shape.cpp).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"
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
//
// The rule names a set of nearest axes (found exactly: the largest golden dot product with the
// hole's axis); `ref` is the projection of the one with the lowest hole index. For blue the two
// nearest red axes project to +ref and -ref (their sum is the blue axis itself: a blue axis is
// the midpoint of an icosahedron edge whose ends are the red axes), for yellow the three to
// corners 120° apart, for red the five to corners 72° apart. Of an antipodal pair the lower
// index chooses and hole(h).opposite gets {-axis, -ref}: the pegs of the two holes are then
// point reflections of each other through the ball centre, as the ball is.
struct HoleFrame {
  Eigen::Vector3d axis, ref;
};
HoleFrame hole_frame(int hole);
// Columns ref, axis × ref, axis: the hole's local frame (peg_mesh_local's x, y, z) in vZome axes.
Eigen::Matrix3d hole_rotation(int hole);

// A convex counter-clockwise polygon with every edge moved `distance` inwards (corners stay on
// the bisectors: a rectangle shrinks by 2·distance per side length, a regular polygon keeps its
// shape). distance must be less than the nearest edge's distance from the centre.
std::vector<Eigen::Vector2d> offset_inward(const std::vector<Eigen::Vector2d>& ring, double distance);
double polygon_area(const std::vector<Eigen::Vector2d>& ring);  // > 0 counter-clockwise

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

// The nub's section: hole_outline shrunk by the clearance on every side (blue 3.38 × 2.09 at
// 0.15 mm: 3.08 × 1.79). The shaft's: hole_outline × φ × shaft_scale (blue 5.47 × 3.38).
std::vector<Eigen::Vector2d> nub_outline(Color color, double clearance_mm);
std::vector<Eigen::Vector2d> shaft_outline(Color color, const PegShapeOptions& options = {});

// Why these options cannot make a peg of `color` ending at root_mm (negative sizes, a chamfer
// as long as the nub, a tip that would vanish, a root short of the boss), or OK. peg_mesh_local
// and peg_mesh throw std::invalid_argument on such options: check first where they come from a
// user.
Status check_peg_options(Color color, double root_mm, const PegShapeOptions& options = {});

// A peg in its hole's frame: +z along the hole axis out of the ball (z = 0 at the ball centre),
// +x along HoleFrame::ref. The nub's tip is at mouth - nub_length, the shaft runs from
// mouth + ball_gap to `root_mm` (the shaft's end inside the shell), the boss covers its last
// boss_length_mm. Closed, outward, 2-manifold. root_mm must exceed mouth + ball_gap + boss_length.
TriangleMesh peg_mesh_local(Color color, double root_mm, const PegShapeOptions& options = {});

// Rings from the tip: the tip (nub offset by a further chamfer_mm) at mouth - nub_length, the
// nub at tip + chamfer and at mouth + ball_gap, the shaft from there (a flat shoulder facing the
// ball) to root - boss_length, the boss (shaft × boss_scale) at root; caps fanned. Every side
// quad is planar (neighbouring rings have parallel edges).
//
// The same peg in model millimetres for `ball` and `hole` of `frame`: frame.transform.rotation ·
// hole_rotation(hole) · p + frame.ball_mm(ball) (the peg's millimetres are not scaled).
TriangleMesh peg_mesh(const Frame& frame, int ball, int hole, double root_mm, const PegShapeOptions& options = {});

// Circumradius of the peg's widest section (the boss), mm: for collision tests as a capsule.
double peg_boss_radius(Color color, const PegShapeOptions& options = {});
double peg_shaft_radius(Color color, const PegShapeOptions& options = {});

}  // namespace zomefab
