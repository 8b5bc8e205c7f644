// Exact mesh booleans (boolean.hpp): volumes of unions and differences of boxes, exactly known.
#include <gtest/gtest.h>

#include "shapes.hpp"
#include "zomefab/boolean.hpp"

namespace zomefab {
namespace {

using test::make_box;

TEST(Boolean, UnionOfOverlappingBoxesHasTheUnionsVolume) {
  // Two 10 mm cubes overlapping in a 5 × 10 × 10 slab: 1500 mm³.
  const auto u = mesh_union({make_box({0, 0, 0}, {10, 10, 10}), make_box({5, 0, 0}, {15, 10, 10})});
  ASSERT_TRUE(u.ok()) << u.error().message;
  const MeshReport r = analyze_mesh(*u);
  EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented());
  EXPECT_EQ(r.components, 1u);
  EXPECT_NEAR(r.signed_volume, 1500.0, 1e-6);
}

TEST(Boolean, ApartOperandsJoinInOneCorefinement) {
  // A plate with three posts standing in it (the posts apart from each other): one solid.
  std::vector<TriangleMesh> parts{make_box({0, 0, 0}, {30, 10, 2})};
  for (int i = 0; i < 3; ++i) parts.push_back(make_box({2.0 + 10 * i, 3, 1}, {6.0 + 10 * i, 7, 8}));
  const auto u = mesh_union(parts);
  ASSERT_TRUE(u.ok()) << u.error().message;
  const MeshReport r = analyze_mesh(*u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_NEAR(r.signed_volume, 600.0 + 3 * 16.0 * 6.0, 1e-6);
}

TEST(Boolean, DifferenceEngraves) {
  const auto d = mesh_difference(make_box({0, 0, 0}, {10, 10, 10}), make_box({2, 2, 9}, {8, 8, 11}));
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_NEAR(analyze_mesh(*d).signed_volume, 1000.0 - 36.0, 1e-6);
}

TEST(Boolean, OpenOperandIsRefusedWithAReason) {
  TriangleMesh open = make_box({0, 0, 0}, {1, 1, 1});
  open.triangles.pop_back();
  const auto u = mesh_union({make_box({0, 0, 0}, {2, 2, 2}), open});
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.error().message.find("not a closed"), std::string::npos);
}

}  // namespace
}  // namespace zomefab
