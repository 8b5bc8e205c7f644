// simplified_for_view (simplify.hpp): the report's view meshes, from generated shapes.
#include <gtest/gtest.h>

#include "shapes.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/simplify.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {
namespace {

TEST(SimplifyForView, AFineEllipsoidComesDownToTheTargetClosedAndClose) {
  // 81,920 triangles (past four times the target: both stages run) to 6,000.
  const TriangleMesh fine = test::make_ellipsoid({0, 0, 0}, {80, 60, 40}, 6);
  ASSERT_EQ(fine.triangles.size(), 81920u);
  const TriangleMesh view = simplified_for_view(fine, 6000);
  EXPECT_LE(view.triangles.size(), 6000u);
  EXPECT_GE(view.triangles.size(), 5900u);
  const MeshReport r = analyze_mesh(view);
  EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented());
  EXPECT_EQ(r.components, 1u);
  EXPECT_NEAR(r.signed_volume, analyze_mesh(fine).signed_volume, 0.01 * analyze_mesh(fine).signed_volume);
  // Both ways within 1 mm: the view's corners on the shape, the shape's on the view.
  const SurfaceDistance to_fine(fine), to_view(view);
  double worst = 0;
  for (const auto& v : view.vertices) worst = std::max(worst, to_fine.unsigned_distance(v));
  for (const auto& v : fine.vertices) worst = std::max(worst, to_view.unsigned_distance(v));
  EXPECT_LT(worst, 1.0);
}

TEST(SimplifyForView, AMeshAtOrBelowTheTargetIsKeptAsItIs) {
  const TriangleMesh coarse = test::make_ellipsoid({0, 0, 0}, {80, 60, 40}, 3);  // 1,280
  const TriangleMesh view = simplified_for_view(coarse, 1280);
  EXPECT_EQ(view.vertices, coarse.vertices);
  EXPECT_EQ(view.triangles, coarse.triangles);
}

}  // namespace
}  // namespace zomefab
