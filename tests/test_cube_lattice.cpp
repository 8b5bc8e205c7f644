#include <gtest/gtest.h>

#include "shapes.hpp"
#include "zomefab/cube_lattice.hpp"
#include "zomefab/validate.hpp"

using namespace zomefab;

TEST(CubeLattice, BoxHoldsTheExpectedCubes) {
  // 200 mm box; parts keep ball radius 9.4 + shell 2.5 + clearance 2.0 = 13.9 mm from the faces,
  // so balls lie in a 172.2 mm span: 4 B0 nodes (3 × 46.27 = 138.8) per axis, 27 cubes.
  const TriangleMesh box = test::make_cube(200);
  const SurfaceDistance surface(box);
  CubeLatticeOptions opt;
  auto r = cube_lattice_frame(box, surface, opt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->cubes, 27);
  EXPECT_EQ(r->frame.balls.size(), 64u);
  EXPECT_EQ(r->frame.struts.size(), 144u);
  EXPECT_EQ(r->frame.part_counts(), (std::map<std::string, int>{{"B0", 144}}));
  EXPECT_EQ(r->candidates, 64);
  const ValidationReport v = validate_frame(r->frame, &surface);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  // Valence: corners 3, edges 4, faces 5, inside 6.
  std::map<int, int> hist;
  for (int x : r->frame.valence()) ++hist[x];
  EXPECT_EQ(hist, (std::map<int, int>{{3, 8}, {4, 24}, {5, 24}, {6, 8}}));
}

TEST(CubeLattice, LargerCubesAndThickerShell) {
  const TriangleMesh box = test::make_cube(200);
  const SurfaceDistance surface(box);
  CubeLatticeOptions opt;
  opt.cube_part = "B1";  // 74.9 mm: span 172.2 holds 3 nodes (149.8)
  auto r = cube_lattice_frame(box, surface, opt);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cubes, 8);
  EXPECT_EQ(r->frame.part_counts(), (std::map<std::string, int>{{"B1", 54}}));
  opt.free_region.shell_thickness_mm = 15;  // span 200 - 2·26.4 = 147.2 < 149.8: only 1 B1 cube per axis
  auto r2 = cube_lattice_frame(box, surface, opt);
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->cubes, 1);
}

TEST(CubeLattice, KeepsOnlyTheLargestConnectedPart) {
  // Two boxes joined by a thin bar that cannot hold a strut: one frame per box, the larger kept.
  TriangleMesh m = test::make_box({0, 0, 0}, {200, 200, 200});
  const TriangleMesh small = test::make_box({300, 0, 0}, {480, 180, 180});  // always >= 8 cubes
  const int off = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), small.vertices.begin(), small.vertices.end());
  for (auto t : small.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  const SurfaceDistance surface(m);
  auto r = cube_lattice_frame(m, surface, CubeLatticeOptions{});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cubes, 27);
  EXPECT_GT(r->cubes_discarded, 0);
  EXPECT_EQ(r->frame.component_count(), 1);
}

TEST(CubeLattice, TooSmallIsAnErrorWithTheSmallestSize) {
  const TriangleMesh unit = test::make_cube(1);
  const TriangleMesh tiny = scaled(unit, 60);  // needs 46.27 + 2 × 13.9 = 74.07 mm
  const SurfaceDistance surface(tiny);
  auto r = cube_lattice_frame(tiny, surface, CubeLatticeOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kTooSmall);
  auto s = smallest_scale_for_one_cube(unit, 60, CubeLatticeOptions{});
  ASSERT_TRUE(s);
  EXPECT_GE(*s, 74.07);
  EXPECT_LE(*s, 77.0);
}

TEST(CubeLattice, RejectsNonBlueCube) {
  const TriangleMesh box = test::make_cube(200);
  const SurfaceDistance surface(box);
  CubeLatticeOptions opt;
  opt.cube_part = "R1";
  auto r = cube_lattice_frame(box, surface, opt);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
}
