// The printed peg: its nub fits the hole with exactly the clearance, it is a closed outward
// solid of the volume its prisms add up to, and each hole is turned as zome-system.md says.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/peg.hpp"
#include "zomefab/zome.hpp"

using namespace zomefab;

namespace {

constexpr double kPi = 3.14159265358979323846;
const Color kColors[] = {Color::kBlue, Color::kYellow, Color::kRed};

// Inward distance of p from the line through the counter-clockwise edge a -> b.
double inside_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = (b - a).normalized();
  return e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x());
}

// The hole's shape from zome-system.md, independently of hole_outline: area, perimeter and
// K = Σ cot(α/2) over the corners, so that an inward offset by r has area A - P·r + K·r².
struct PolygonFigures {
  double area, perimeter, k;
};
PolygonFigures reference_figures(Color c) {
  switch (c) {
    case Color::kBlue: return {3.38 * 2.09, 2 * (3.38 + 2.09), 4.0};
    case Color::kYellow: return {std::sqrt(3.0) / 4 * 3.38 * 3.38, 3 * 3.38, 3 * std::sqrt(3.0)};
    case Color::kRed: return {5.0 / 4 * 2.09 * 2.09 / std::tan(kPi / 5), 5 * 2.09, 5 / std::tan(0.3 * kPi)};
  }
  return {};
}

// ∫ A(r) dr from r0 to r1 for the offset area A(r) = A - P·r + K·r².
double offset_area_integral(const PolygonFigures& f, double r0, double r1) {
  const auto prim = [&](double r) { return f.area * r - f.perimeter * r * r / 2 + f.k * r * r * r / 3; };
  return prim(r1) - prim(r0);
}

double analytic_peg_volume(Color c, double root, const PegShapeOptions& o) {
  const PolygonFigures f = reference_figures(c);
  const HoleSection s = hole_section(c);
  const double tip = s.mouth_mm - o.nub_length_mm, shaft_start = s.mouth_mm + o.ball_gap_mm;
  const double nub_area = f.area - f.perimeter * o.clearance_mm + f.k * o.clearance_mm * o.clearance_mm;
  const double chamfer = offset_area_integral(f, o.clearance_mm, o.clearance_mm + o.chamfer_mm);
  const double nub = nub_area * (shaft_start - tip - o.chamfer_mm);
  const double shaft_area = f.area * kPhi * kPhi * o.shaft_scale * o.shaft_scale;
  const double shaft = shaft_area * (root - o.boss_length_mm - shaft_start);
  const double b = o.boss_scale;
  const double boss = shaft_area * o.boss_length_mm * (1 + b + b * b) / 3;  // frustum of similar sections
  return chamfer + nub + shaft + boss;
}

// The axes of `color` at the smallest angle from `axis` (floating point, independent of the
// exact search in hole_frame).
std::vector<Eigen::Vector3d> nearest_axes(const Eigen::Vector3d& axis, Color color) {
  double best = -2;
  for (const Hole& g : holes())
    if (g.color == color) best = std::max(best, g.unit.dot(axis));
  std::vector<Eigen::Vector3d> out;
  for (const Hole& g : holes())
    if (g.color == color && g.unit.dot(axis) > best - 1e-9) out.push_back(g.unit);
  return out;
}

Eigen::Vector3d projected(const Eigen::Vector3d& v, const Eigen::Vector3d& axis) {
  return (v - v.dot(axis) * axis).normalized();
}

Frame turned_frame() {
  Frame f;
  f.add_ball(GVec3{{1, 2}, {-3, 1}, {0, 4}});
  f.transform.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  f.transform.translation = Eigen::Vector3d(12.5, -40, 3);
  return f;
}

}  // namespace

TEST(PegShape, NubLiesInsideTheHoleShrunkByExactlyTheClearance) {
  for (Color c : kColors)
    for (double clearance : {0.0, 0.05, 0.15, 0.3}) {
      PegShapeOptions o;
      o.clearance_mm = clearance;
      const HoleSection s = hole_section(c);
      const TriangleMesh m = peg_mesh_local(c, 20, o);
      const auto hole_ring = hole_outline(c);
      const std::size_t n = hole_ring.size();
      // Every vertex inside the hole (below the mouth) is at least the clearance inside every
      // edge; each edge is approached to exactly the clearance (the nub is not smaller either).
      std::vector<double> closest(n, 1e300);
      int inside = 0;
      for (const auto& v : m.vertices) {
        if (v.z() > s.mouth_mm) continue;
        ++inside;
        EXPECT_GE(v.z(), s.mouth_mm - s.depth_mm) << "the nub bottoms out in the socket";
        for (std::size_t i = 0; i < n; ++i) {
          const double d = inside_distance(v.head<2>(), hole_ring[i], hole_ring[(i + 1) % n]);
          EXPECT_GE(d, clearance - 1e-12) << color_name(c) << " clearance " << clearance << " edge " << i;
          closest[i] = std::min(closest[i], d);
        }
      }
      EXPECT_EQ(inside, 2 * static_cast<int>(n)) << "tip ring and nub ring";
      for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(closest[i], clearance, 1e-12) << color_name(c) << " edge " << i;
    }
}

TEST(PegShape, NubSizesAreTheHoleMinusTwiceTheClearance) {
  const auto blue = nub_outline(Color::kBlue, 0.15);
  EXPECT_NEAR(blue[1].x() - blue[2].x(), 3.08, 1e-12);
  EXPECT_NEAR(blue[1].y() - blue[0].y(), 1.79, 1e-12);
  // A regular polygon's inradius drops by the clearance: side = 2·inradius·tan(π/n).
  const auto yellow = nub_outline(Color::kYellow, 0.10);
  EXPECT_NEAR((yellow[1] - yellow[0]).norm(), 3.38 - 2 * 0.10 * std::tan(kPi / 3), 1e-12);  // 3.03, the authors' tenon
  const auto red = nub_outline(Color::kRed, 0.10);
  EXPECT_NEAR(red[0].norm(), 2.09 / (2 * std::sin(kPi / 5)) - 0.10 / std::cos(kPi / 5), 1e-12);  // 1.65
  EXPECT_NEAR(hole_outline(Color::kRed)[0].norm(), 1.7779, 1e-4);
}

TEST(PegShape, MeshIsClosedManifoldOutwardAndHasItsPrismsVolume) {
  for (Color c : kColors)
    for (double clearance : {0.05, 0.15, 0.3})
      for (double chamfer : {0.0, 0.4}) {
        PegShapeOptions o;
        o.clearance_mm = clearance;
        o.chamfer_mm = chamfer;
        const double root = 24.0;
        const TriangleMesh m = peg_mesh_local(c, root, o);
        const MeshReport r = analyze_mesh(m);
        EXPECT_TRUE(r.closed()) << color_name(c);
        EXPECT_TRUE(r.manifold()) << color_name(c);
        EXPECT_TRUE(r.consistently_oriented()) << color_name(c);
        EXPECT_TRUE(r.outward()) << color_name(c);
        EXPECT_EQ(r.components, 1u);
        EXPECT_EQ(r.degenerate_triangles, 0u);
        const double expected = analytic_peg_volume(c, root, o);
        EXPECT_NEAR(r.signed_volume / expected, 1.0, 1e-9) << color_name(c) << " " << r.signed_volume << " vs " << expected;
        EXPECT_NEAR(r.bbox.min().z(), hole_section(c).mouth_mm - o.nub_length_mm, 1e-12);
        EXPECT_NEAR(r.bbox.max().z(), root, 1e-12);
      }
}

TEST(PegShape, RadiiMatchTheStrutCapsules) {
  const PartGeometry g;
  for (Color c : kColors) EXPECT_NEAR(peg_shaft_radius(c), g.strut_radius(c), 0.01) << color_name(c);
  EXPECT_NEAR(peg_boss_radius(Color::kBlue), 1.8 * peg_shaft_radius(Color::kBlue), 1e-12);
}

TEST(PegShape, HoleFrameFollowsTheTurningRule) {
  int checked[3] = {0, 0, 0};
  for (const Hole& h : holes()) {
    const HoleFrame f = hole_frame(h.index);
    EXPECT_NEAR((f.axis - h.unit).norm(), 0, 1e-15);
    EXPECT_NEAR(f.ref.norm(), 1, 1e-12);
    EXPECT_NEAR(f.ref.dot(f.axis), 0, 1e-12);
    const Eigen::Matrix3d rot = hole_rotation(h.index);
    EXPECT_NEAR((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(rot.determinant(), 1, 1e-12);

    const Color target = h.color == Color::kRed ? Color::kYellow : Color::kRed;
    const auto nearest = nearest_axes(h.unit, target);
    const std::size_t expected_count = h.color == Color::kBlue ? 2 : h.color == Color::kYellow ? 3 : 5;
    ASSERT_EQ(nearest.size(), expected_count) << "hole " << h.index;
    // The angle to the nearest axes: blue-red 31.72°, yellow-red and red-yellow 37.38°.
    const double angle = std::acos(std::clamp(nearest[0].dot(h.unit), -1.0, 1.0)) * 180 / kPi;
    EXPECT_NEAR(angle, h.color == Color::kBlue ? 31.7175 : 37.3774, 1e-3);

    if (h.color == Color::kBlue) {
      // The two nearest red axes sum to the blue axis itself (they are the ends of the
      // icosahedron edge the blue axis bisects): their projections are +ref and -ref, the
      // rectangle's long side.
      EXPECT_NEAR((nearest[0] + nearest[1]).normalized().cross(h.unit).norm(), 0, 1e-12);
      const double d0 = projected(nearest[0], h.unit).dot(f.ref), d1 = projected(nearest[1], h.unit).dot(f.ref);
      EXPECT_NEAR(std::abs(d0), 1, 1e-12);
      EXPECT_NEAR(d0 + d1, 0, 1e-12);
    } else {
      // Each corner of the outline, turned into the ball, points at one nearest axis's
      // projection, and each nearest axis has its corner: the ref turned by the hole's symmetry
      // (120° or 72°) gives the others.
      const auto outline = hole_outline(h.color);
      ASSERT_EQ(outline.size(), expected_count);
      std::vector<bool> used(nearest.size(), false);
      for (const auto& corner : outline) {
        const Eigen::Vector3d dir = (rot * Eigen::Vector3d(corner.x(), corner.y(), 0)).normalized();
        int hits = 0;
        for (std::size_t k = 0; k < nearest.size(); ++k)
          if ((projected(nearest[k], h.unit) - dir).norm() < 1e-9) {
            ++hits;
            used[k] = true;
          }
        EXPECT_EQ(hits, 1) << "hole " << h.index;
      }
      for (std::size_t k = 0; k < nearest.size(); ++k) EXPECT_TRUE(used[k]) << "hole " << h.index;
      const double step = 2 * kPi / static_cast<double>(expected_count);
      for (std::size_t k = 0; k < expected_count; ++k) {
        const Eigen::Vector3d turned = Eigen::AngleAxisd(step * static_cast<double>(k), h.unit) * f.ref;
        bool found = false;
        for (const auto& a : nearest) found = found || (projected(a, h.unit) - turned).norm() < 1e-9;
        EXPECT_TRUE(found) << "hole " << h.index << " turned " << k;
      }
    }
    // Antipodal holes: opposite axis, opposite ref.
    const HoleFrame o = hole_frame(h.opposite);
    EXPECT_NEAR((o.axis + f.axis).norm(), 0, 1e-15);
    EXPECT_NEAR((o.ref + f.ref).norm(), 0, 1e-15);
    ++checked[static_cast<int>(h.color)];
  }
  EXPECT_EQ(checked[0], 30);
  EXPECT_EQ(checked[1], 20);
  EXPECT_EQ(checked[2], 12);
}

TEST(PegShape, HoleFramesAreCarriedByTheBallsSymmetries) {
  // A rotation of the icosahedral group maps every hole to a hole of its colour; the rule is
  // stated in terms of the axes alone, so it must carry the turned outline along too: the turned
  // hole's outline corners (as 3D directions) map onto the image hole's corners.
  // A five-fold and a three-fold turn generate the whole rotation group.
  for (const Eigen::Matrix3d& turn : {Eigen::AngleAxisd(2 * kPi / 5, hole(50).unit).toRotationMatrix(),
                                           Eigen::AngleAxisd(2 * kPi / 3, hole(30).unit).toRotationMatrix()})
  for (const Hole& h : holes()) {
    const Eigen::Vector3d image_axis = turn * h.unit;
    int image = -1;
    for (const Hole& g : holes())
      if ((g.unit - image_axis).norm() < 1e-9) image = g.index;
    ASSERT_GE(image, 0);
    ASSERT_EQ(hole(image).color, h.color);
    const auto outline = hole_outline(h.color);
    for (const auto& corner : outline) {
      const Eigen::Vector3d mapped = turn * hole_rotation(h.index) * Eigen::Vector3d(corner.x(), corner.y(), 0);
      double best = 1e300;
      for (const auto& other : outline)
        best = std::min(best, (hole_rotation(image) * Eigen::Vector3d(other.x(), other.y(), 0) - mapped).norm());
      EXPECT_LT(best, 1e-9) << "hole " << h.index << " -> " << image;
    }
  }
}

TEST(PegShape, PegsOfOppositeHolesArePointReflections) {
  const Frame frame = turned_frame();
  const Eigen::Vector3d centre = frame.ball_mm(0);
  for (const Hole& h : holes()) {
    const TriangleMesh a = peg_mesh(frame, 0, h.index, 22);
    const TriangleMesh b = peg_mesh(frame, 0, h.opposite, 22);
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    for (const auto& v : b.vertices) {
      double best = 1e300;
      for (const auto& u : a.vertices) best = std::min(best, (2 * centre - u - v).norm());
      EXPECT_LT(best, 1e-9) << "hole " << h.index;
    }
    EXPECT_NEAR(analyze_mesh(a).signed_volume, analyze_mesh(b).signed_volume, 1e-9);
    EXPECT_TRUE(analyze_mesh(b).outward());
  }
}

TEST(PegShape, PegMeshSitsOnItsHoleAxisInTheModel) {
  const Frame frame = turned_frame();
  const Eigen::Vector3d centre = frame.ball_mm(0);
  for (int hi : {0, 7, 33, 55}) {
    const Hole& h = hole(hi);
    const Eigen::Vector3d axis = frame.transform.rotation * h.unit;
    const TriangleMesh m = peg_mesh(frame, 0, hi, 22);
    double lo = 1e300, hi_z = -1e300;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& v : m.vertices) {
      const double t = (v - centre).dot(axis);
      lo = std::min(lo, t);
      hi_z = std::max(hi_z, t);
      mean += v - centre - t * axis;
    }
    EXPECT_NEAR(lo, hole_section(h.color).mouth_mm - PegShapeOptions{}.nub_length_mm, 1e-9);
    EXPECT_NEAR(hi_z, 22, 1e-9);
    // Regular polygons and the rectangle are centred: the off-axis parts cancel ring by ring.
    EXPECT_LT(mean.norm() / static_cast<double>(m.vertices.size()), 1e-9);
  }
}

TEST(PegShape, BadOptionsAreRefused) {
  PegShapeOptions o;
  EXPECT_TRUE(check_peg_options(Color::kBlue, 20, o));
  EXPECT_FALSE(check_peg_options(Color::kBlue, 10, o));  // root short of the boss
  o.clearance_mm = -0.1;
  EXPECT_FALSE(check_peg_options(Color::kBlue, 20, o));
  o.clearance_mm = 0.8;  // the blue nub is 2.09 mm thin
  EXPECT_FALSE(check_peg_options(Color::kBlue, 20, o));
  EXPECT_THROW(peg_mesh_local(Color::kBlue, 20, o), std::invalid_argument);
  o = {};
  o.chamfer_mm = o.nub_length_mm;
  EXPECT_FALSE(check_peg_options(Color::kRed, 20, o));
  o = {};
  o.boss_scale = 0.5;
  EXPECT_FALSE(check_peg_options(Color::kYellow, 20, o));
}
