#include <gtest/gtest.h>

#include "shapes.hpp"
#include "zomefab/validate.hpp"

using namespace zomefab;

namespace {
bool mentions(const ValidationReport& r, const std::string& word) {
  for (const auto& p : r.problems)
    if (p.find(word) != std::string::npos) return true;
  return false;
}
// A 200 mm box with a B0 cube frame well inside it.
struct Fixture {
  TriangleMesh box = test::make_cube(200);
  SurfaceDistance surface{box};
  Frame frame = test::make_cube_frame("B0", {70, 70, 70});
};
}  // namespace

TEST(Validate, AcceptsAValidCube) {
  Fixture fx;
  const ValidationReport r = validate_frame(fx.frame, &fx.surface);
  EXPECT_TRUE(r.ok()) << r.problems.front();
  EXPECT_EQ(r.balls, 8);
  EXPECT_EQ(r.struts, 12);
  EXPECT_EQ(r.checked_pairs, 20 * 19 / 2);
}

TEST(Validate, RejectsABentStrut) {
  Fixture fx;
  // Move ball 7 by one unit along x: its three struts are no longer Zome vectors.
  fx.frame.balls[7].position = fx.frame.balls[7].position + GVec3{{1, 0}, {0, 0}, {0, 0}};
  const ValidationReport r = validate_frame(fx.frame, &fx.surface);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(mentions(r, "no Zome strut"));
}

TEST(Validate, RejectsAWrongPartOrHole) {
  Fixture fx;
  fx.frame.struts[0].size = 1;  // listed as B1, is a B0
  fx.frame.struts[1].hole_a = 5;
  const ValidationReport r = validate_frame(fx.frame, &fx.surface);
  EXPECT_TRUE(mentions(r, "listed as B1"));
  EXPECT_TRUE(mentions(r, "listed in holes"));
}

TEST(Validate, RejectsACollision) {
  Fixture fx;
  // A ball 10 mm from ball 0 along a yellow-free direction, joined to nothing: it collides.
  Frame& f = fx.frame;
  const GVec3 p = f.balls[0].position + strut_vector(50, *find_part("R00"));  // 27 mm away: free
  const int extra = f.add_ball(p);
  ASSERT_TRUE(f.add_strut(0, extra));
  EXPECT_TRUE(validate_frame(f, &fx.surface).ok()) << validate_frame(f, &fx.surface).problems.front();
  // Now a B1 strut from ball 0 straight through ball 1 (collinear with the B0 edge) to a new ball.
  const int far = f.add_ball(f.balls[0].position + strut_vector(0, *find_part("B1")));
  ASSERT_TRUE(f.add_strut(0, far));
  const ValidationReport r = validate_frame(f, &fx.surface);
  EXPECT_TRUE(mentions(r, "collision")) << (r.problems.empty() ? "no problems" : r.problems.front());
  EXPECT_TRUE(mentions(r, "hole 0 holds two struts"));
}

TEST(Validate, RejectsPartsOutsideTheFreeRegion) {
  Fixture fx;
  fx.frame.transform.translation = {5, 70, 70};  // the cube's balls 5 mm from a face
  const ValidationReport r = validate_frame(fx.frame, &fx.surface);
  EXPECT_TRUE(mentions(r, "below the surface"));
  // The same frame is fine when no surface is given (free region not checked).
  EXPECT_TRUE(validate_frame(fx.frame, nullptr).ok());
}

TEST(Validate, RejectsDisconnectedAndDuplicates) {
  Fixture fx;
  fx.frame.add_ball(fx.frame.balls[0].position + GVec3{{0, 0}, {0, 0}, {10, 0}});
  fx.frame.add_ball(fx.frame.balls[1].position);
  const ValidationReport r = validate_frame(fx.frame, &fx.surface);
  EXPECT_TRUE(mentions(r, "falls apart"));
  EXPECT_TRUE(mentions(r, "same position"));
}
