// FuseCache and mesh_content_name (src/connect/fuse_cache.hpp): unions remembered by what made
// them, and forgotten oldest first past the byte limit.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "connect/fuse_cache.hpp"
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

}  // namespace
}  // namespace zomefab
