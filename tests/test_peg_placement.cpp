// Peg directions and pegs (connect.hpp, place_pegs) on frames and plates whose answer is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>

#include "mesh/cgal_intersect.hpp"
#include "shapes.hpp"
#include "zomefab/boolean.hpp"
#include "zomefab/collision.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/peg.hpp"
#include "zomefab/zome.hpp"

namespace zomefab {
namespace {

using test::make_box;

int hole_towards(const Eigen::Vector3d& d) {
  for (const Hole& h : holes())
    if (h.unit.dot(d.normalized()) > 1 - 1e-12) return h.index;
  return -1;
}

// Two balls one B0 apart along x, at z = 0; a 2.5 mm plate over them at z = 30.
struct TwoBalls {
  Frame frame;
  TriangleMesh plate = make_box({-60, -60, 30}, {110, 60, 32.5});
  TwoBalls() {
    frame.add_ball(GVec3{});
    frame.add_ball(strut_vector(0, *find_part("B0")));
    EXPECT_TRUE(frame.add_strut(0, 1).has_value());
  }
};

TEST(PegPlacement, TwoBallsUnderAPlateGiveTwoParallelPegsStraightUp) {
  TwoBalls t;
  const auto r = place_pegs(t.frame, {t.plate});
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 1u);
  const PieceConnectors& c = r->front();
  EXPECT_TRUE(c.problem.empty()) << c.problem;
  EXPECT_EQ(c.direction_index, hole_towards(Eigen::Vector3d::UnitZ()));  // the shortest pegs
  ASSERT_EQ(c.pegs.size(), 2u);
  const double mouth = hole_section(Color::kBlue).mouth_mm;
  for (const Peg& g : c.pegs) {
    EXPECT_EQ(g.hole, c.direction_index);  // parallel: one hole direction for the piece
    EXPECT_NEAR(g.length_mm, 30 - mouth, 1e-9);
    EXPECT_NEAR(g.root_mm, 30 + ConnectOptions{}.shape.sink_mm, 1e-9);
    EXPECT_NEAR(g.landing_angle_deg, 0, 1e-9);
  }
  EXPECT_NE(c.pegs[0].ball, c.pegs[1].ball);
}

TEST(PegPlacement, APieceThatCanGetOnlyOnePegIsReported) {
  Frame one;
  one.add_ball(GVec3{});
  const auto r = place_pegs(one, {make_box({-60, -60, 30}, {60, 60, 32.5})});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->front().pegs.size(), 1u);
  EXPECT_NE(r->front().problem.find("one peg"), std::string::npos);
}

TEST(PegPlacement, APlateOutOfReachGetsNoPegAndSaysWhy) {
  TwoBalls t;
  ConnectOptions o;
  o.max_length_mm = 15;  // the plate is 21 mm from the holes' mouths
  const auto r = place_pegs(t.frame, {t.plate}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->front().pegs.empty());
  EXPECT_NE(r->front().problem.find("no peg"), std::string::npos);
}

TEST(PegPlacement, APieceNoPegFitsIsGluedAndStillGoesOnInOrder) {
  // Out of reach of every hole: no pegs, but a direction it can come in along past the frame
  // (upwards-ish: it lies over the balls), and so a place in the order.
  // (Sweeps test the piece's vertices: a plate fine enough that no ball slips between them.)
  TwoBalls t;
  t.plate = test::make_fine_box({-60, -60, 30}, {110, 60, 32.5}, 80);
  ConnectOptions o;
  o.max_length_mm = 15;
  const auto r = place_pegs(t.frame, {t.plate}, o);
  ASSERT_TRUE(r.ok());
  const PieceConnectors& c = r->front();
  EXPECT_TRUE(c.pegs.empty());
  ASSERT_GE(c.direction_index, 0);
  EXPECT_GT(c.direction.z(), 0.5);
  EXPECT_NEAR(c.direction.norm(), 1, 1e-12);
  EXPECT_FALSE(c.alternatives.empty());
  for (int d : c.alternatives) {
    EXPECT_TRUE(sweep_frame_hits(t.frame, t.plate, t.frame.transform.direction_to_mm(hole(d).unit), {}, o.frame_clearance_mm).empty());
    EXPECT_NE(d, hole_towards(-Eigen::Vector3d::UnitZ()));  // down: through the balls
  }
  const auto plan = plan_assembly(t.frame, {t.plate}, Eigen::Vector3d::UnitZ(), o);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_TRUE(plan->order.complete());
  EXPECT_EQ(plan->order.order, std::vector<int>{0});
  EXPECT_TRUE(plan->connectors.front().pegs.empty());
  EXPECT_NE(plan->connectors.front().problem.find("no peg"), std::string::npos);
}

TEST(PegPlacement, AGluedPieceThatPassesTheFrameOnlyBetweenHoleDirectionsGetsAFinerOne) {
  // A square sleeve round one ball (inner half-width 11.5 mm, 24 mm long; the ball and the
  // clearance take 9.9): it slides off along its axis, within ~10° of it, and along no hole's
  // direction. The axis: the finer direction farthest from every hole's.
  Frame one;
  one.add_ball(GVec3{});
  int best = -1;
  double best_gap = -1;
  for (int d = kHoleCount; d < kPushDirections; ++d) {
    double gap = 1;
    for (int h = 0; h < kHoleCount; ++h) gap = std::min(gap, 1 - std::abs(push_direction(one, d).dot(push_direction(one, h))));
    if (gap > best_gap) best_gap = gap, best = d;
  }
  const Eigen::Vector3d axis = push_direction(one, best);
  ASSERT_GT(std::acos(1 - best_gap) * 180 / 3.14159265358979, 15.0);  // every hole is > 15° off the axis
  TriangleMesh sleeve;
  const double w = 11.5, t = 2.5, half = 12;
  for (const auto& [lo, hi] : std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>{
           {{w, -w - t, -half}, {w + t, w + t, half}},
           {{-w - t, -w - t, -half}, {-w, w + t, half}},
           {{-w, w, -half}, {w, w + t, half}},
           {{-w, -w - t, -half}, {w, -w, half}}})
    test::append_mesh(sleeve, test::make_fine_box(lo, hi, 40));
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis);
  for (Eigen::Vector3d& v : sleeve.vertices) v = turn * v;
  ConnectOptions o;
  o.max_length_mm = 0.5;  // no peg reaches
  for (int h = 0; h < kHoleCount; ++h)
    EXPECT_FALSE(sweep_frame_hits(one, sleeve, push_direction(one, h), {}, o.frame_clearance_mm).empty()) << "hole " << h;
  const auto r = place_pegs(one, {sleeve}, o);
  ASSERT_TRUE(r.ok());
  const PieceConnectors& c = r->front();
  EXPECT_TRUE(c.pegs.empty());
  ASSERT_GE(c.direction_index, kHoleCount);
  EXPECT_GT(std::abs(c.direction.dot(axis)), std::cos(12 * 3.14159265358979 / 180));
  EXPECT_NEAR(c.direction.norm(), 1, 1e-12);
  ASSERT_FALSE(c.alternatives.empty());
  EXPECT_LE(c.alternatives.size(), static_cast<std::size_t>(kFineAlternatives));
  for (int d : c.alternatives) {
    EXPECT_GT(std::abs(push_direction(one, d).dot(axis)), std::cos(12 * 3.14159265358979 / 180));  // 4.6-9.3° measured
    EXPECT_GE(d, kHoleCount);
    EXPECT_TRUE(sweep_frame_hits(one, sleeve, push_direction(one, d), {}, o.frame_clearance_mm).empty());
  }
  const auto plan = plan_assembly(one, {sleeve}, Eigen::Vector3d::UnitZ(), o);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_TRUE(plan->order.complete());
}

TEST(PegPlacement, AHoleIsUsedOnceAndOnlyWhenFree) {
  // Two plates, one over the other side: every peg in its own free hole.
  TwoBalls t;
  const TriangleMesh under = make_box({-60, -60, -32.5}, {110, 60, -30});
  const auto r = place_pegs(t.frame, {t.plate, under});
  ASSERT_TRUE(r.ok());
  std::set<std::pair<int, int>> used;
  for (const PieceConnectors& c : *r)
    for (const Peg& g : c.pegs) {
      EXPECT_TRUE(used.emplace(g.ball, g.hole).second);
      for (const Strut& s : t.frame.struts) EXPECT_FALSE((s.ball_a == g.ball && s.hole_a == g.hole) || (s.ball_b == g.ball && s.hole_b == g.hole));
    }
  EXPECT_EQ(used.size(), 4u);
  EXPECT_EQ((*r)[1].direction_index, hole_towards(-Eigen::Vector3d::UnitZ()));
}

TEST(PegPlacement, APegWhoseBossWouldReachIntoANeighbourAcrossASeamIsNotUsed) {
  // The plate with a 1.8 mm square hole 1.3 mm off ball 0's vertical axis, and in it a 1.2 mm
  // island (another piece, a 0.3 mm kerf round it): the axis and every corner of the boss land on
  // the plate (the island lies within the boss's inscribed radius, 3.04 mm, and off its axis),
  // but the boss would run through the island.
  TwoBalls t;
  const auto holed = mesh_difference(t.plate, make_box({1.3, -0.9, 29}, {3.1, 0.9, 33.5}));
  ASSERT_TRUE(holed.ok()) << holed.error().message;
  const TriangleMesh island = make_box({1.6, -0.6, 30}, {2.8, 0.6, 32.5});
  const int up = hole_towards(Eigen::Vector3d::UnitZ());
  const auto has_up_peg_at_ball_0 = [&](const PieceConnectors& c) {
    for (const Peg& g : c.pegs)
      if (g.ball == 0 && g.hole == up) return true;
    return false;
  };
  // Alone, the holed plate takes ball 0's peg straight up (the hole is only air under the boss).
  const auto alone = place_pegs(t.frame, {*holed});
  ASSERT_TRUE(alone.ok());
  EXPECT_TRUE(has_up_peg_at_ball_0(alone->front()));
  // With the island beside it, not; and no peg of either piece meets the other piece.
  const auto both = place_pegs(t.frame, {*holed, island});
  ASSERT_TRUE(both.ok());
  ASSERT_EQ(both->size(), 2u);
  EXPECT_FALSE(has_up_peg_at_ball_0((*both)[0]));
  EXPECT_FALSE((*both)[0].pegs.empty());  // it still hangs on pegs (another direction, or ball 1)
  const std::vector<TriangleMesh> pieces{*holed, island};
  for (std::size_t p = 0; p < 2; ++p)
    for (const TriangleMesh& peg : peg_solids(t.frame, (*both)[p], ConnectOptions{}.shape)) EXPECT_FALSE(surfaces_intersect(peg, pieces[1 - p]));
  // The straight-up peg at ball 0 as it would have been printed does meet the island.
  bool reaches = false;
  for (const TriangleMesh& peg : peg_solids(t.frame, alone->front(), ConnectOptions{}.shape)) reaches = reaches || surfaces_intersect(peg, island);
  EXPECT_TRUE(reaches);
}

// On a steep landing the boss runs on past its nearest corner's height (each corner to where its
// own line meets the shell): a ball beside that far part, clear of the shaft and of the boss up
// to root_mm, must keep the peg from being used (beast at 440 mm: a boss passed through a ball).
TEST(PegPlacement, ABallBesideTheFarSideOfATiltedBossKeepsThePegOut) {
  // A 2.5 mm plate tilted 58° about y, over ball 0 at 30 mm up its axis; the far side is +x.
  const double tilt = 58 * std::numbers::pi / 180;
  TriangleMesh plate = make_box({-80, -60, 30}, {80, 60, 32.5});
  for (Eigen::Vector3d& v : plate.vertices) {
    const Eigen::Vector3d d = v - Eigen::Vector3d(0, 0, 30);
    v = Eigen::Vector3d(0, 0, 30) + Eigen::Vector3d(d.x() * std::cos(tilt) - d.z() * std::sin(tilt), d.y(), d.x() * std::sin(tilt) + d.z() * std::cos(tilt));
  }
  const int up = hole_towards(Eigen::Vector3d::UnitZ());
  const std::vector<TriangleMesh> pieces{plate};
  const auto up_peg = [&](const Frame& f) -> std::optional<Peg> {  // ball 0's peg straight up, if it fits
    const PegPlanner planner(f, pieces);
    const auto c = planner.repick(0, up, planner.place_all());
    if (c)
      for (const Peg& g : c->pegs)
        if (g.ball == 0 && g.hole == up) return g;
    return std::nullopt;
  };
  Frame alone;
  alone.add_ball(GVec3{});
  const auto g = up_peg(alone);
  ASSERT_TRUE(g.has_value());
  const double far = *std::max_element(g->boss_top_mm.begin(), g->boss_top_mm.end());
  ASSERT_GT(far - g->root_mm, 8.0);  // the boss's far corner runs well past root_mm
  // A ball on the far side, at the height of the boss's far part, as near the peg's axis as a
  // ball can be without touching the shaft or the boss up to root_mm (ball + boss radius + the
  // clearance, from the axis segment ending at root_mm).
  const PegShapeOptions shape;
  const double clear = ball_shape(alone, 0).radius + peg_boss_radius(g->color, shape) + ConnectOptions{}.frame_clearance_mm;
  const Eigen::Vector3d root_end(0, 0, g->root_mm);
  // The Zome position two struts from ball 0 nearest to the far corner's line past root_mm
  // (beside the far corner), among those that far from the axis up to root_mm.
  std::optional<GVec3> best;
  double best_d = 1e9;
  Frame probe;
  probe.add_ball(GVec3{});
  // The boss's far corner as printed: the peg solid's highest vertex.
  PieceConnectors one;
  one.pegs = {*g};
  Eigen::Vector3d top(0, 0, -1e9);
  for (const TriangleMesh& m : peg_solids(alone, one, shape))
    for (const Eigen::Vector3d& v : m.vertices)
      if (v.z() > top.z()) top = v;
  ASSERT_NEAR(top.z(), far, 1e-6);
  const Eigen::Vector3d far_a(top.x(), top.y(), g->root_mm), far_b = top;
  for (const StrutPart& p1 : all_parts())
    for (const StrutPart& p2 : all_parts())
      for (const Hole& h1 : holes())
        for (const Hole& h2 : holes()) {
          const GVec3 p = strut_vector(h1.index, p1) + strut_vector(h2.index, p2);
          const Eigen::Vector3d x = probe.transform.to_mm(p);
          if (point_segment_distance(x, Eigen::Vector3d::Zero(), root_end) < clear + 0.5) continue;
          const double d = point_segment_distance(x, far_a, far_b);
          if (d < best_d) best_d = d, best = p;
        }
  ASSERT_TRUE(best.has_value());
  Frame beside = alone;
  beside.add_ball(*best);
  const Eigen::Vector3d b = beside.ball_mm(1);
  ASSERT_LT(point_segment_distance(b, far_a, far_b), ball_shape(beside, 1).radius - 1)
      << "the ball at " << b.transpose() << " is not beside the boss's far part";
  // The peg as first found passes through it; with the ball there it is not used.
  EXPECT_FALSE(up_peg(beside).has_value());
}

TEST(PegPlacement, PegsFuseIntoOneSolidWithThePiece) {
  TwoBalls t;
  const auto r = place_pegs(t.frame, {t.plate});
  ASSERT_TRUE(r.ok());
  std::vector<TriangleMesh> parts{t.plate};
  for (TriangleMesh& m : peg_solids(t.frame, r->front(), ConnectOptions{}.shape)) parts.push_back(std::move(m));
  ASSERT_EQ(parts.size(), 3u);
  const auto fused = mesh_union(parts);
  ASSERT_TRUE(fused.ok()) << fused.error().message;
  const MeshReport rep = analyze_mesh(*fused);
  EXPECT_EQ(rep.components, 1u);
  EXPECT_TRUE(rep.closed() && rep.manifold());
  // The pegs add their volume outside the plate: more than the shafts alone, less than if the
  // plate were not there.
  double pegs = 0;
  for (std::size_t i = 1; i < parts.size(); ++i) pegs += analyze_mesh(parts[i]).signed_volume;
  const double added = rep.signed_volume - analyze_mesh(t.plate).signed_volume;
  EXPECT_GT(added, 0.5 * pegs);
  EXPECT_LT(added, pegs);
}

}  // namespace
}  // namespace zomefab
