// Mesh-level clean-up of a cut piece (src/shell/piece_cleanup.cpp): boxes with exact volumes.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "shapes.hpp"
#include "mesh/cgal_self_intersect.hpp"
#include "mesh/crossings.hpp"
#include "shell/piece_cleanup.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab {
namespace {

TriangleMesh inward(TriangleMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// A 10 mm cube with a 4 mm void inside it.
TriangleMesh cube_with_void() {
  TriangleMesh m = test::make_cube(10);
  test::append_mesh(m, inward(test::make_box({3, 3, 3}, {7, 7, 7})));
  return m;
}

TEST(PieceCleanup, AVoidInsideIsFilled) {
  TriangleMesh m = cube_with_void();
  ASSERT_NEAR(analyze_mesh(m).signed_volume, 1000 - 64, 1e-9);
  double filled = 0;
  EXPECT_EQ(detail::fill_voids(m, &filled), 1u);
  EXPECT_NEAR(filled, 64, 1e-9);
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.components, 1u);
  EXPECT_NEAR(r.signed_volume, 1000, 1e-9);
  EXPECT_EQ(m.vertices.size(), 8u);  // the void's corners are gone too
}

TEST(PieceCleanup, AVoidAloneIsLeftAlone) {
  TriangleMesh m = inward(test::make_cube(4));
  double filled = 0;
  EXPECT_EQ(detail::fill_voids(m, &filled), 0u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(filled, 0);
}

TEST(PieceCleanup, SmallIslandsBesideTheLargestAreDropped) {
  TriangleMesh m = test::make_cube(10);
  test::append_mesh(m, test::make_box({20, 0, 0}, {22, 2, 2}));  // 8 mm³: an island
  test::append_mesh(m, test::make_box({30, 0, 0}, {33, 3, 3}));  // 27 mm³: kept at a limit of 15.6
  double dropped = 0;
  EXPECT_EQ(detail::drop_islands(m, 2.5 * 2.5 * 2.5, &dropped), 1u);
  EXPECT_NEAR(dropped, 8, 1e-9);
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.components, 2u);
  EXPECT_NEAR(r.signed_volume, 1027, 1e-9);
}

TEST(PieceCleanup, TheLargestComponentIsKeptHoweverSmall) {
  TriangleMesh m = test::make_box({0, 0, 0}, {2, 2, 2});
  test::append_mesh(m, test::make_box({5, 0, 0}, {6, 1, 1}));
  test::append_mesh(m, inward(test::make_box({0.5, 0.5, 0.5}, {1, 1, 1})));  // a void: not an island
  double dropped = 0;
  EXPECT_EQ(detail::drop_islands(m, 100, &dropped), 1u);
  EXPECT_NEAR(dropped, 1, 1e-9);
  EXPECT_NEAR(analyze_mesh(m).signed_volume, 8 - 0.125, 1e-9);
}

TEST(PieceCleanup, SpecksBelowTheLimitAreDroppedWhateverTheirSign) {
  TriangleMesh m = test::make_cube(10);
  test::append_mesh(m, test::make_box({20, 0, 0}, {20.5, 0.5, 0.5}));
  test::append_mesh(m, inward(test::make_box({4, 4, 4}, {4.5, 4.5, 4.5})));
  double dropped = 0;
  EXPECT_EQ(detail::drop_specks(m, 1.0, &dropped), 2u);
  EXPECT_NEAR(dropped, 0, 1e-9);  // +0.125 and -0.125
  EXPECT_NEAR(analyze_mesh(m).signed_volume, 1000, 1e-9);
}

TEST(PieceCleanup, SolidPartsAreSplitOffLargestFirstAndVoidsStop) {
  TriangleMesh m = test::make_cube(10);
  test::append_mesh(m, test::make_box({20, 0, 0}, {22, 2, 2}));   // 8 mm³
  test::append_mesh(m, test::make_box({30, 0, 0}, {33, 3, 3}));   // 27 mm³
  std::vector<TriangleMesh> parts = detail::split_off_parts(m);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(analyze_mesh(m).signed_volume, 1000, 1e-9);
  EXPECT_NEAR(analyze_mesh(parts[0]).signed_volume, 27, 1e-9);
  EXPECT_NEAR(analyze_mesh(parts[1]).signed_volume, 8, 1e-9);
  for (const TriangleMesh& p : parts) EXPECT_EQ(p.vertices.size(), 8u);
  EXPECT_TRUE(detail::split_off_parts(m).empty());  // one part left
  // A void means a shell round the frame or a bubble: not split.
  TriangleMesh hollow = cube_with_void();
  test::append_mesh(hollow, test::make_box({20, 0, 0}, {22, 2, 2}));
  EXPECT_TRUE(detail::split_off_parts(hollow).empty());
  EXPECT_EQ(analyze_mesh(hollow).components, 3u);
}

TEST(PieceCleanup, RemoveCrossingsWithTheSnapsCountRepairsAsACountedRepair) {
  // The spiked sphere: CGAL's repair removes the spike. Told the pairs counted, the repair
  // does what repair_crossings does after its own count.
  const TriangleMesh spiked = test::make_spiked_sphere();
  std::vector<std::array<int, 2>> pairs;
  const std::optional<std::size_t> found = crossing_pairs(spiked, pairs);
  ASSERT_TRUE(found.has_value());
  ASSERT_GT(*found, 0u);
  TriangleMesh counted = spiked, own = spiked;
  std::size_t left_counted = 99, left_own = 99;
  EXPECT_EQ(repair_counted_crossings(counted, pairs, &left_counted), *found);
  EXPECT_EQ(repair_crossings(own, &left_own), *found);
  EXPECT_EQ(left_counted, 0u);
  EXPECT_EQ(left_own, 0u);
  EXPECT_EQ(counted.vertices, own.vertices);
  EXPECT_EQ(counted.triangles, own.triangles);
  CutPiece piece;
  piece.mesh = spiked;
  piece.self_intersections = *found;
  detail::remove_crossings(piece, pairs);
  EXPECT_EQ(piece.self_intersections, 0u);
  EXPECT_EQ(piece.repaired_self_intersections, *found);
  EXPECT_EQ(piece.mesh.triangles, own.triangles);
}

TEST(PieceCleanup, CrossingPairsAreTheCountsPairsInTriangleOrder) {
  const TriangleMesh spiked = test::make_spiked_sphere();
  std::vector<SelfIntersection> examples;
  const std::optional<std::size_t> counted = count_self_intersections(spiked, &examples, std::numeric_limits<std::size_t>::max());
  std::vector<std::array<int, 2>> pairs;
  const std::optional<std::size_t> found = crossing_pairs(spiked, pairs);
  ASSERT_TRUE(counted && found);
  EXPECT_EQ(*found, *counted);
  ASSERT_EQ(pairs.size(), examples.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_LT(pairs[i][0], pairs[i][1]);
    EXPECT_EQ(pairs[i], examples[i].triangles);
  }
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
  pairs.push_back({0, 1});  // emptied first
  EXPECT_EQ(crossing_pairs(test::make_box({0, 0, 0}, {1, 1, 1}), pairs), 0u);
  EXPECT_TRUE(pairs.empty());
}

TEST(PieceCleanup, TheRepairToldTheCrossingTrianglesGivesTheWholeMeshRepair) {
  const TriangleMesh spiked = test::make_spiked_sphere();
  std::vector<std::array<int, 2>> pairs;
  ASSERT_GT(crossing_pairs(spiked, pairs).value_or(0), 0u);
  std::vector<int> crossing;
  for (const auto& p : pairs) crossing.insert(crossing.end(), p.begin(), p.end());
  TriangleMesh among = spiked, whole = spiked;
  ASSERT_TRUE(remove_self_intersections_among(among, crossing));
  ASSERT_TRUE(remove_self_intersections(whole));
  EXPECT_EQ(among.vertices, whole.vertices);
  EXPECT_EQ(among.triangles, whole.triangles);
  EXPECT_EQ(count_self_intersections(among, nullptr), 0u);
  // Told none of them, it looks at nothing: the crossings stay (hence repair_crossings' check
  // afterwards and its whole-mesh fallback).
  TriangleMesh none = spiked;
  ASSERT_TRUE(remove_self_intersections_among(none, {}));
  EXPECT_EQ(count_self_intersections(none, nullptr), pairs.size());
}

}  // namespace
}  // namespace zomefab
