// Swept motion and the assembly order (connect.hpp): boxes whose blocking relation is known.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "connect/sweep_grid.hpp"
#include "shapes.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {
namespace {

using test::make_box;

using test::make_fine_box;

TEST(Sweep, SideBySideBoxesSlideAlongTheirWall) {
  // Two slabs side by side with a 0.3 mm kerf: moving along the wall passes; tilted towards the
  // neighbour it runs into it.
  const TriangleMesh a = make_box({0, 0, 0}, {10, 10, 2.5});
  const TriangleMesh b = make_box({10.3, 0, 0}, {20, 10, 2.5});
  EXPECT_EQ(sweep_blocked(b, Eigen::Vector3d::UnitZ(), a).rays, 0u);
  EXPECT_EQ(sweep_blocked(b, Eigen::Vector3d(1, 0, 1).normalized(), a).rays, 0u);  // tilted away
  EXPECT_GT(sweep_blocked(b, Eigen::Vector3d(-1, 0, 1).normalized(), a).rays, 0u);  // tilted towards
}

TEST(Sweep, TheNearestBlockingRayIsHowFarOutThePiecesFirstMeet) {
  // b's top (z = 2) coming in from +z under a's bottom (z = 10): they meet 8 mm out.
  const TriangleMesh a = make_box({0, 0, 10}, {10, 10, 12}), b = make_box({5, 0, 0}, {15, 10, 2});
  const SweepHit h = sweep_blocked(b, Eigen::Vector3d::UnitZ(), a);
  ASSERT_GT(h.rays, 0u);
  EXPECT_NEAR(h.nearest_mm, 8.0, 1e-9);
  EXPECT_TRUE(std::isinf(sweep_blocked(b, -Eigen::Vector3d::UnitZ(), a).nearest_mm));  // nothing below
}

// Every ray from every vertex, no box or shadow to skip any: what sweep_blocked must count.
std::size_t rays_from_every_vertex(const TriangleMesh& moving, const Eigen::Vector3d& dir, const TriangleMesh& still) {
  const SurfaceRaycaster to_still(still), to_moving(moving);
  std::size_t hits = 0;
  for (const auto& v : moving.vertices) hits += to_still.first_hit(v, dir).has_value();
  for (const auto& v : still.vertices) hits += to_moving.first_hit(v, -dir).has_value();
  return hits;
}

TEST(Sweep, CountsTheRaysEveryVertexWouldCast) {
  // Fine meshes (the shadow grid is built: many candidate rays) coming in along tilted
  // directions past, onto and through an ellipsoid: the skipped rays are only those that miss.
  const TriangleMesh ball = test::make_ellipsoid({0, 0, 0}, {12, 9, 7}, 4);
  const TriangleMesh slab = make_fine_box({-20, -4, 9}, {20, 4, 12}, 24);
  int blocked = 0, free = 0;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(-1, 2, 1), Eigen::Vector3d(0.3, 0.2, -1),
                                   Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0.05)}) {
    const Eigen::Vector3d u = d.normalized();
    for (const auto& [moving, still] : {std::pair{&slab, &ball}, std::pair{&ball, &slab}}) {
      const std::size_t expected = rays_from_every_vertex(*moving, u, *still);
      const SweepHit h = sweep_blocked(*moving, u, *still);
      EXPECT_EQ(h.rays, expected) << u.transpose();
      // The yes-or-no form agrees.
      const SurfaceRaycaster mr(*moving), sr(*still);
      Eigen::AlignedBox3d mb, sb;
      for (const auto& v : moving->vertices) mb.extend(v);
      for (const auto& v : still->vertices) sb.extend(v);
      EXPECT_EQ(sweep_blocked(*moving, mb, mr, u, *still, sb, sr, 1, true).rays > 0, expected > 0);
      (expected > 0 ? blocked : free) += 1;
    }
  }
  // Both kinds of case were tested.
  EXPECT_GT(blocked, 2);
  EXPECT_GT(free, 2);
}

TEST(AssemblyOrder, APieceThatStandsInAnothersWayGoesOnAfterIt) {
  // b lies under a's overhang: coming in from +z, b would pass through a, so b goes first,
  // although the tie-break (lowest along `up` = -z first) would put a first.
  const std::vector<TriangleMesh> pieces{make_box({0, 0, 10}, {10, 10, 12}), make_box({5, 0, 0}, {15, 10, 2})};
  const std::vector<Eigen::Vector3d> dirs{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()};
  const AssemblyOrder o = assembly_order(pieces, dirs, -Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(o.complete());
  EXPECT_EQ(o.order, (std::vector<int>{1, 0}));
  ASSERT_EQ(o.before.size(), 1u);
  EXPECT_EQ(o.before.front(), std::make_pair(1, 0));
  // Without the overhang the tie-break decides.
  const std::vector<TriangleMesh> apart{make_box({0, 0, 10}, {10, 10, 12}), make_box({20, 0, 0}, {30, 10, 2})};
  EXPECT_EQ(assembly_order(apart, dirs, -Eigen::Vector3d::UnitZ()).order, (std::vector<int>{0, 1}));
}

TEST(AssemblyOrder, PiecesThatBlockEachOtherAreReported) {
  // a comes in from +z under b; b comes in from -z over a: each needs the other gone.
  const std::vector<TriangleMesh> pieces{make_box({0, 0, 0}, {10, 10, 2}), make_box({5, 0, 10}, {15, 10, 12})};
  const std::vector<Eigen::Vector3d> dirs{Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  const AssemblyOrder o = assembly_order(pieces, dirs, Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(o.complete());
  EXPECT_EQ(o.unplaced, (std::vector<int>{0, 1}));
  EXPECT_TRUE(o.order.empty());
  EXPECT_EQ(o.problems.size(), 1u);
}

TEST(AssemblyOrder, PiecesGluedIntoASubassemblyGoOnTogether) {
  // 0 and 1 stand in each other's way; 2 must go before 0, 3 after 1. Alone, 0, 1 and 3 have no
  // place; glued together, 0 and 1 go on as one, after 2 and before 3, in the subassembly's order.
  const std::vector<std::pair<int, int>> before{{0, 1}, {1, 0}, {2, 0}, {1, 3}};
  const std::vector<double> height{0, 1, 2, -1};
  const std::vector<char> moves(4, 1);
  const AssemblyOrder alone = topological_order(before, height, moves);
  EXPECT_EQ(alone.order, (std::vector<int>{2}));
  EXPECT_EQ(alone.unplaced, (std::vector<int>{0, 1, 3}));
  // Left over, still in steps: the cycle (lowest first), then 3, which only it held up.
  EXPECT_EQ(alone.unplaced_steps, (std::vector<std::vector<int>>{{0, 1}, {3}}));
  Subassembly s;
  s.pieces = {1, 0};
  s.join_direction = {Eigen::Vector3d::UnitX()};
  const AssemblyOrder glued = topological_order(before, height, moves, {s});
  ASSERT_TRUE(glued.complete());
  EXPECT_EQ(glued.order, (std::vector<int>{2, 1, 0, 3}));
  ASSERT_EQ(glued.subassemblies.size(), 1u);
  // A subassembly with a piece that does not move does not go on.
  std::vector<char> stuck = moves;
  stuck[0] = 0;
  EXPECT_EQ(topological_order(before, height, stuck, {s}).order, (std::vector<int>{2}));
}

TEST(AssemblyOrder, PiecesACycleHoldsUpGoOnInStepsAfterIt) {
  // 0 goes on freely; 1 -> 2 -> 3 -> 1 is a cycle; 4 must follow 1 and 5 must follow 4; 6 and 7
  // block each other and 7 must follow 5; 8 must follow 2 but precede 6. What is left over goes
  // on in steps: each cycle together, each other piece alone, every step after all it needs.
  const std::vector<std::pair<int, int>> before{{1, 2}, {2, 3}, {3, 1}, {1, 4}, {4, 5}, {6, 7}, {7, 6}, {5, 7}, {2, 8}, {8, 6}};
  const std::vector<double> height{0, 5, 4, 3, 2, 1, 0, 1, 9};
  const AssemblyOrder o = topological_order(before, height, std::vector<char>(9, 1));
  EXPECT_EQ(o.order, (std::vector<int>{0}));
  EXPECT_EQ(o.unplaced, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  // After the first cycle, 4 (height 2) and 8 (height 9) are both free: the lower first.
  EXPECT_EQ(o.unplaced_steps, (std::vector<std::vector<int>>{{3, 2, 1}, {4}, {5}, {8}, {6, 7}}));
  // Every "before" pair holds between steps, and within a step only pieces of that step block.
  std::vector<int> step_of(9, -1);
  for (std::size_t k = 0; k < o.unplaced_steps.size(); ++k)
    for (int p : o.unplaced_steps[k]) step_of[static_cast<std::size_t>(p)] = static_cast<int>(k);
  for (const auto& [a, b] : before) EXPECT_LE(step_of[static_cast<std::size_t>(a)], step_of[static_cast<std::size_t>(b)]);
  // Without cycles there is nothing left over.
  const AssemblyOrder plain = topological_order({{0, 1}, {1, 2}}, {2, 1, 0}, std::vector<char>(3, 1));
  EXPECT_EQ(plain.order, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(plain.unplaced_steps.empty());
}

TEST(AssemblyOrder, APieceWithNoDirectionIsLeftOverInNoStep) {
  // 1 and 2 block each other; 3 cannot move at all (no direction free of the frame): it is left
  // over like the cycle but in no step, since no sweep of it is checked, and the problems say
  // which is which.
  const std::vector<std::pair<int, int>> before{{1, 2}, {2, 1}};
  const AssemblyOrder o = topological_order(before, {0, 1, 2, 3}, {1, 1, 1, 0});
  EXPECT_EQ(o.order, (std::vector<int>{0}));
  EXPECT_EQ(o.unplaced, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(o.unplaced_steps, (std::vector<std::vector<int>>{{1, 2}}));
  ASSERT_EQ(o.problems.size(), 2u);
  EXPECT_NE(o.problems[0].find("2 piece(s) block each other"), std::string::npos) << o.problems[0];
  EXPECT_NE(o.problems[1].find("1 piece(s) have no direction to come in along (piece indices: 3)"), std::string::npos) << o.problems[1];
  // Alone, a still piece is left over with no step at all.
  const AssemblyOrder alone = topological_order({}, {0, 1}, {1, 0});
  EXPECT_EQ(alone.order, (std::vector<int>{0}));
  EXPECT_EQ(alone.unplaced, (std::vector<int>{1}));
  EXPECT_TRUE(alone.unplaced_steps.empty());
}

TEST(Sweep, FrameHitsAreTheBallsInTheWay) {
  // A cube frame; a plate over it moving in from +z (the frame's +z side) touches nothing, a
  // plate under the frame coming in from +z must pass through it.
  const Frame f = test::make_cube_frame();
  const double e = f.ball_mm(7).z();  // the cube's edge, mm
  const TriangleMesh above = make_fine_box({-20, -20, e + 15}, {e + 20, e + 20, e + 17.5}, 60);
  const TriangleMesh below = make_fine_box({-20, -20, -17.5}, {e + 20, e + 20, -15}, 60);
  ASSERT_GT(analyze_mesh(below).signed_volume, 0);
  ASSERT_TRUE(analyze_mesh(below).closed());
  EXPECT_TRUE(sweep_frame_hits(f, above, Eigen::Vector3d::UnitZ(), {}, 0.5).empty());
  EXPECT_FALSE(sweep_frame_hits(f, below, Eigen::Vector3d::UnitZ(), {}, 0.5).empty());
  EXPECT_TRUE(sweep_frame_hits(f, below, -Eigen::Vector3d::UnitZ(), {}, 0.5).empty());
}

}  // namespace
}  // namespace zomefab
