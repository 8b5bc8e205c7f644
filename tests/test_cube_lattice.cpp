#include <gtest/gtest.h>

#include "shapes.hpp"
#include "zomefab/boolean.hpp"
#include "zomefab/cube_lattice.hpp"
#include "zomefab/mesh_parts.hpp"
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

TEST(CubeLattice, EachSeparatePartOfTheModelGetsAFrame) {
  // Two boxes 100 mm apart (two figures side by side): no strut crosses the outside between
  // them, so each holds a frame of its own, and the validator, told the model's parts, takes
  // the two pieces as right; without the parts it says the frame falls apart.
  TriangleMesh m = test::make_box({0, 0, 0}, {200, 200, 200});
  test::append_mesh(m, test::make_box({300, 0, 0}, {480, 180, 180}));
  const SurfaceDistance surface(m);
  const PartLocator parts(m);
  ASSERT_EQ(parts.parts(), 2);
  EXPECT_EQ(parts.part_of({100, 100, 100}), 0);
  EXPECT_EQ(parts.part_of({400, 90, 90}), 1);
  EXPECT_EQ(parts.part_of({250, 90, 90}), -1);
  CubeLatticeOptions opt;
  opt.parts = &parts;
  auto r = cube_lattice_frame(m, surface, opt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->frame.component_count(), 2);
  int in_small = 0;
  for (int i = 0; i < static_cast<int>(r->frame.balls.size()); ++i) in_small += r->frame.ball_mm(i).x() > 250;
  EXPECT_GE(in_small, 27);  // at least 2 × 2 × 2 cubes of the 180 mm box (3 × 3 × 3 balls)
  EXPECT_GE(static_cast<int>(r->frame.balls.size()) - in_small, 64);  // the 200 mm box's 27 cubes
  EXPECT_EQ(r->cubes_discarded, 0);
  // The locator built on each call when none is given: the same frame.
  auto again = cube_lattice_frame(m, surface, CubeLatticeOptions{});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->frame.balls.size(), r->frame.balls.size());
  FrameChecks with_parts;
  with_parts.parts = &parts;
  const ValidationReport v = validate_frame(r->frame, &surface, with_parts);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  const ValidationReport one = validate_frame(r->frame, &surface);
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.problems.front().find("falls apart into 2 pieces"), std::string::npos) << one.problems.front();
}

TEST(CubeLattice, KeepsOnlyTheLargestConnectedSetWithinAPart) {
  // One part: two boxes joined by a 20 mm bar that holds no strut (the union is one closed
  // surface). Cubes fit in both boxes but no strut path joins them: the larger set is kept,
  // and the validator finds two pieces of frame in one part.
  auto m = mesh_union({test::make_box({0, 0, 0}, {200, 200, 200}), test::make_box({190, 90, 90}, {310, 110, 110}),
                       test::make_box({300, 0, 0}, {480, 180, 180})});
  ASSERT_TRUE(m) << m.error().message;
  const PartLocator parts(*m);
  ASSERT_EQ(parts.parts(), 1);
  const SurfaceDistance surface(*m);
  auto r = cube_lattice_frame(*m, surface, CubeLatticeOptions{});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cubes, 27);
  EXPECT_GT(r->cubes_discarded, 0);
  EXPECT_EQ(r->frame.component_count(), 1);
  // Both sets together, as a frame that fell apart: refused even knowing the parts.
  Frame two = r->frame;
  const int base = static_cast<int>(two.balls.size());
  const GVec3 e = strut_vector(0, *find_part("B0"));  // along x, 46.27 mm
  two.add_ball(two.balls[0].position + Golden{7, 0} * e);  // 324 mm on: in the second box
  two.add_ball(two.balls[0].position + Golden{8, 0} * e);
  ASSERT_TRUE(two.add_strut(base, base + 1));
  FrameChecks with_parts;
  with_parts.parts = &parts;
  const ValidationReport v = validate_frame(two, nullptr, with_parts);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.problems.front().find("falls apart into 2 pieces"), std::string::npos) << v.problems.front();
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
