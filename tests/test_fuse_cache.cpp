// FuseCache and mesh_content_name (src/connect/fuse_cache.hpp): unions remembered by what made
// them, and forgotten oldest first past the byte limit. SweepTestCache (sweep_cache.hpp): sweep
// tests remembered across order searches.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "connect/fuse_cache.hpp"
#include "connect/sweep_cache.hpp"
#include "zomefab/zome.hpp"
#include "shapes.hpp"

namespace zomefab {
namespace {

Peg peg(int ball, double length) {
  Peg g;
  g.ball = ball;
  g.hole = 3;
  g.length_mm = length;
  g.boss_top_mm = {1.0, 1.5};
  return g;
}

TEST(MeshContentName, SameContentSameNameAndAnyChangeAnother) {
  const TriangleMesh a = test::make_box({0, 0, 0}, {1, 2, 3});
  TriangleMesh b = a;
  EXPECT_EQ(mesh_content_name(a), mesh_content_name(b));
  b.vertices[2].x() = std::nextafter(b.vertices[2].x(), 10.0);  // one bit
  EXPECT_NE(mesh_content_name(a), mesh_content_name(b));
  TriangleMesh c = a;
  std::swap(c.triangles[0][0], c.triangles[0][1]);  // the same points, one triangle flipped
  EXPECT_NE(mesh_content_name(a), mesh_content_name(c));
}

TEST(FuseCache, FindsOnlyWhatWasStoredForThatPieceAndThosePegs) {
  FuseCache cache;
  const TriangleMesh fused = test::make_box({0, 0, 0}, {1, 1, 1});
  cache.store(7, {peg(1, 10.0)}, fused);
  const auto hit = cache.find(7, {peg(1, 10.0)});
  ASSERT_TRUE(hit.has_value());
  ASSERT_TRUE(hit->ok());
  EXPECT_EQ(mesh_content_name(**hit), mesh_content_name(fused));
  EXPECT_FALSE(cache.find(8, {peg(1, 10.0)}).has_value());                 // another piece
  EXPECT_FALSE(cache.find(7, {peg(2, 10.0)}).has_value());                 // another ball
  EXPECT_FALSE(cache.find(7, {peg(1, 10.000001)}).has_value());            // another length
  EXPECT_FALSE(cache.find(7, {peg(1, 10.0), peg(2, 10.0)}).has_value());   // one more peg
  Peg tilted = peg(1, 10.0);
  tilted.boss_top_mm[1] = 1.6;
  EXPECT_FALSE(cache.find(7, {tilted}).has_value());                       // another boss
  // A refusal is remembered too (the same union would be refused again).
  cache.store(9, {peg(1, 10.0)}, Result<TriangleMesh>(make_error(ErrorCode::kInternal, "no union")));
  const auto refused = cache.find(9, {peg(1, 10.0)});
  ASSERT_TRUE(refused.has_value());
  EXPECT_FALSE(refused->ok());
  EXPECT_EQ(cache.hits(), 2u);
  EXPECT_EQ(cache.misses(), 5u);
}

TEST(FuseCache, DropsTheOldestPastItsLimit) {
  const TriangleMesh box = test::make_box({0, 0, 0}, {1, 1, 1});  // 8 vertices, 12 triangles: 336 bytes + 64 counted
  FuseCache cache(3 * 400);
  for (int piece = 0; piece < 4; ++piece) cache.store(static_cast<std::uint64_t>(piece), {peg(1, 1.0)}, box);
  EXPECT_FALSE(cache.find(0, {peg(1, 1.0)}).has_value());  // the first went when the fourth came
  for (int piece = 1; piece < 4; ++piece) EXPECT_TRUE(cache.find(static_cast<std::uint64_t>(piece), {peg(1, 1.0)}).has_value()) << piece;
  // A union larger than the whole limit is not kept (and drops nothing).
  FuseCache small(100);
  small.store(1, {peg(1, 1.0)}, box);
  EXPECT_FALSE(small.find(1, {peg(1, 1.0)}).has_value());
}

TEST(SweepTestCache, KeysDifferInEveryField) {
  SweepTestCache cache;
  const SweepTestKey k{1, 2, 3, true};
  cache.store(k, true);
  cache.store({1, 2, 3, false}, false);
  EXPECT_EQ(cache.find(k), std::optional<bool>(true));
  EXPECT_EQ(cache.find({1, 2, 3, false}), std::optional<bool>(false));  // stored, not blocked
  EXPECT_FALSE(cache.find({2, 1, 3, true}).has_value());                // moving and still swapped
  EXPECT_FALSE(cache.find({1, 2, 4, true}).has_value());                // another hole
  EXPECT_EQ(cache.size(), 2u);
}

TEST(SweepTestCache, ASecondSearchOnTheSamePiecesRunsNoSweepAndPlansTheSame) {
  // Two plates stacked over two balls: each one's way on crosses the other, so the search
  // sweeps them against each other.
  Frame frame;
  frame.add_ball(GVec3{});
  frame.add_ball(strut_vector(0, *find_part("B0")));
  ASSERT_TRUE(frame.add_strut(0, 1).has_value());
  const std::vector<TriangleMesh> plates{test::make_fine_box({-60, -60, 30}, {110, 60, 32.5}, 24),
                                         test::make_fine_box({-40, -40, 45}, {90, 40, 47.5}, 24)};
  FuseCache fused;
  SweepTestCache sweeps;
  const ConnectOptions o;
  const auto first = plan_assembly(frame, plates, Eigen::Vector3d::UnitZ(), o, 4, {}, {}, {}, fused, sweeps);
  ASSERT_TRUE(first.ok()) << first.error().message;
  ASSERT_GT(first->sweep_tests, 0u);
  EXPECT_EQ(sweeps.size(), first->sweep_tests);
  const auto second = plan_assembly(frame, plates, Eigen::Vector3d::UnitZ(), o, 4, {}, {}, {}, fused, sweeps);
  ASSERT_TRUE(second.ok()) << second.error().message;
  EXPECT_EQ(second->sweep_tests, 0u);
  EXPECT_EQ(second->order.order, first->order.order);
  EXPECT_EQ(second->order.before, first->order.before);
  ASSERT_EQ(second->connectors.size(), first->connectors.size());
  for (std::size_t i = 0; i < plates.size(); ++i) {
    EXPECT_EQ(second->connectors[i].direction_index, first->connectors[i].direction_index);
    EXPECT_EQ(second->connectors[i].pegs.size(), first->connectors[i].pegs.size());
    EXPECT_EQ(mesh_content_name(second->solids[i]), mesh_content_name(first->solids[i]));
  }
  // Without the shared cache the same search runs its tests again.
  SweepTestCache fresh;
  const auto third = plan_assembly(frame, plates, Eigen::Vector3d::UnitZ(), o, 4, {}, {}, {}, fused, fresh);
  ASSERT_TRUE(third.ok());
  EXPECT_EQ(third->sweep_tests, first->sweep_tests);
}

}  // namespace
}  // namespace zomefab
