// The baseline's plane cuts (baseline.hpp): the fewest cells that fit the printer, and parts
// whose volumes sum to the model's, each fitting the printer.
#include <gtest/gtest.h>

#include "shapes.hpp"
#include "zomefab/baseline.hpp"

namespace zomefab {
namespace {

using test::make_box;
using test::make_ellipsoid;

TEST(BaselineCut, FewestCellsThatFit) {
  const Printer um3{"ultimaker3", Eigen::Vector3d(215, 215, 200)};
  // 400 × 150 × 390 mm: x needs 2 (211 mm usable), y 1, z 2 (198 mm usable): 4 cells.
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(400, 150, 390));
  const PlaneCutGrid g = plane_cut_grid(box, um3);
  EXPECT_EQ(g.cells, Eigen::Vector3i(2, 1, 2));
  EXPECT_EQ(g.count(), 4);
  EXPECT_TRUE(g.cell_mm.isApprox(Eigen::Vector3d(200, 150, 195)));
  // The bed's long side along whichever of x and y it saves cells on: 300 × 230 on a 250 × 210 bed.
  const Printer mk4{"prusa-mk4", Eigen::Vector3d(250, 210, 220)};
  const PlaneCutGrid h = plane_cut_grid(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(300, 230, 100)), mk4);
  EXPECT_EQ(h.count(), 2);  // 300 in two along the 206 side, 230 along the 246 side (2 × 2 the other way)
  EXPECT_EQ(h.cells, Eigen::Vector3i(2, 1, 1));
  const PlaneCutGrid k = plane_cut_grid(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(200, 240, 100)), mk4);
  EXPECT_EQ(k.count(), 1);  // 200 along the 206 side, 240 along the 246 side
  // A small model: one cell, the model itself.
  EXPECT_EQ(plane_cut_grid(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(50, 50, 50)), um3).count(), 1);
}

TEST(BaselineCut, PartsFitAndTheirVolumesSumToTheModels) {
  const Printer um3{"ultimaker3", Eigen::Vector3d(215, 215, 200)};
  // An ellipsoid 500 × 300 × 420 mm (semi-axes 250, 150, 210).
  const TriangleMesh model = make_ellipsoid(Eigen::Vector3d(10, -20, 30), Eigen::Vector3d(250, 150, 210), 4);
  const double volume = analyze_mesh(model).signed_volume;
  Eigen::AlignedBox3d box;
  for (const auto& v : model.vertices) box.extend(v);
  const PlaneCutGrid g = plane_cut_grid(box, um3);
  EXPECT_EQ(g.cells, Eigen::Vector3i(3, 2, 3));
  auto parts = cut_by_planes(model, g);
  ASSERT_TRUE(parts.ok()) << parts.error().message;
  EXPECT_EQ(parts->size(), 18u);  // every cell reaches the ellipsoid (its corner cells' inner corners are inside)
  double sum = 0;
  for (const auto& p : *parts) {
    const MeshReport r = analyze_mesh(p);
    EXPECT_TRUE(r.closed() && r.manifold() && r.outward());
    sum += r.signed_volume;
    const Eigen::Vector3d size = r.bbox.sizes();
    EXPECT_LE(std::min(size.x(), size.y()), 211.0 + 1e-6);
    EXPECT_LE(std::max(size.x(), size.y()), 211.0 + 1e-6);
    EXPECT_LE(size.z(), 198.0 + 1e-6);
  }
  EXPECT_NEAR(sum, volume, 1e-6 * volume);
}

TEST(BaselineCut, StoodUprightPutsUpOnZ) {
  const TriangleMesh m = make_box({0, 0, 0}, {10, 20, 30});
  const auto size = [](const TriangleMesh& t) { return analyze_mesh(t).bbox.sizes().eval(); };
  EXPECT_TRUE(size(stood_upright(m, Axis::kY)).isApprox(Eigen::Vector3d(10, 30, 20)));
  EXPECT_TRUE(size(stood_upright(m, Axis::kX)).isApprox(Eigen::Vector3d(30, 20, 10)));
  EXPECT_TRUE(size(stood_upright(m, Axis::kZ)).isApprox(Eigen::Vector3d(10, 20, 30)));
  // A proper rotation: still outward.
  EXPECT_GT(analyze_mesh(stood_upright(m, Axis::kY)).signed_volume, 0);
  EXPECT_GT(analyze_mesh(stood_upright(m, Axis::kX)).signed_volume, 0);
}

}  // namespace
}  // namespace zomefab
