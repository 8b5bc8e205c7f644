// The shell's inner surface (OpenVDB offset, src/shell/offset_shell.cpp): generated shapes with
// known answers (a cube, an ellipsoid, a slab thinner than twice the thickness, a wedge that is
// partly too thin), option errors, and a shared model at 400 mm.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

#include "shapes.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/shell.hpp"

namespace zomefab {
namespace {

void expect_good_inner(const Shell& s, double voxel) {
  ASSERT_FALSE(s.inner.triangles.empty());
  const MeshReport r = analyze_mesh(s.inner);
  EXPECT_TRUE(r.closed()) << r.open_edges << " open edges";
  EXPECT_TRUE(r.manifold()) << r.nonmanifold_edges << " non-manifold edges, " << r.nonmanifold_vertices << " vertices";
  EXPECT_TRUE(r.consistently_oriented());
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_LT(r.signed_volume, 0) << "inner triangles must face into the hollow";
  EXPECT_NEAR(-r.signed_volume, s.inner_volume_mm3, 1e-6 * s.inner_volume_mm3);
  EXPECT_EQ(s.flipped_triangles, 0u);
  EXPECT_LE(s.inner_offset_error_mm, voxel);
  EXPECT_NEAR(s.shell_volume_mm3, s.outer_volume_mm3 - s.inner_volume_mm3, 1e-9 * s.outer_volume_mm3);
  EXPECT_EQ(s.inner_components, r.components);
}

TEST(Shell, CubeInnerIsTheOffsetCube) {
  const TriangleMesh cube = test::make_cube(100);
  auto s = make_shell(cube, ShellOptions{2.5, 0.5, 0.0});
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_good_inner(*s, 0.5);
  EXPECT_NEAR(s->outer_volume_mm3, 1e6, 1e-6);
  EXPECT_NEAR(s->inner_volume_mm3, 95.0 * 95.0 * 95.0, 0.01 * 95.0 * 95.0 * 95.0);
  EXPECT_EQ(s->inner_components, 1u);
  // The outer surface is the input, unchanged.
  EXPECT_EQ(s->outer.vertices, cube.vertices);
  EXPECT_EQ(s->outer.triangles, cube.triangles);
  // The inner surface lies within [2.5, 97.5]^3 up to a voxel, and reaches it.
  Eigen::AlignedBox3d box;
  for (const auto& v : s->inner.vertices) box.extend(v);
  EXPECT_NEAR(box.min().maxCoeff(), 2.5, 0.5);
  EXPECT_NEAR(box.max().minCoeff(), 97.5, 0.5);
}

TEST(Shell, EllipsoidInnerBetweenKnownBodies) {
  const double a = 60, b = 40, c = 30, t = 2.5;
  const TriangleMesh e = test::make_ellipsoid(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(a, b, c), 5);
  auto s = make_shell(e, ShellOptions{t, 0.5, 0.0});
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_good_inner(*s, 0.5);
  EXPECT_EQ(s->inner_components, 1u);
  // The inner parallel body P of an ellipsoid E lies inside E(a-t, b-t, c-t) (support functions)
  // and contains E scaled by 1 - t/c about its centre (E holds the ball of radius c). The mesh is
  // an inscribed polyhedron, slightly smaller than E: allow 1 %.
  const double ve = 4.0 / 3.0 * std::numbers::pi * a * b * c;
  EXPECT_LE(s->inner_volume_mm3, 4.0 / 3.0 * std::numbers::pi * (a - t) * (b - t) * (c - t));
  EXPECT_GE(s->inner_volume_mm3, 0.99 * std::pow(1 - t / c, 3) * ve);
  EXPECT_GT(s->shell_volume_mm3, 0);
}

TEST(Shell, SlabThinnerThanTwiceTheThicknessIsSolid) {
  const TriangleMesh slab = test::make_box(Eigen::Vector3d::Zero(), Eigen::Vector3d(100, 80, 4));
  auto s = make_shell(slab, ShellOptions{2.5, 0.5, 0.0});
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(s->inner.triangles.empty());
  EXPECT_EQ(s->inner_components, 0u);
  EXPECT_EQ(s->inner_volume_mm3, 0.0);
  EXPECT_NEAR(s->shell_volume_mm3, 100.0 * 80 * 4, 1e-6);
}

TEST(Shell, WedgeIsSolidWhereThin) {
  // z from 0 to 2 + 0.18 x over x in [0, 100], y in [0, 50]: thicker than 2 x 2.5 mm (measured
  // along the top's normal) only for x > 16.9 mm; solid before.
  TriangleMesh w = test::make_box(Eigen::Vector3d::Zero(), Eigen::Vector3d(100, 50, 1));
  for (auto& v : w.vertices)
    if (v.z() > 0.5) v.z() = 2 + 0.18 * v.x();
  auto s = make_shell(w, ShellOptions{2.5, 0.5, 0.0});
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_good_inner(*s, 0.5);
  EXPECT_EQ(s->inner_components, 1u);
  Eigen::AlignedBox3d box;
  for (const auto& v : s->inner.vertices) box.extend(v);
  EXPECT_GE(box.min().x(), 16.9 - 0.5);
  // The hollow's tip is a 10-degree knife edge: the voxels resolve it once it is about a voxel
  // thick, 0.5 / 0.18 = 2.8 mm further on.
  EXPECT_LE(box.min().x(), 16.9 + 4.0);
  EXPECT_NEAR(box.max().x(), 97.5, 0.5);
  EXPECT_GT(s->inner_volume_mm3, 0);
  EXPECT_LT(s->inner_volume_mm3, s->outer_volume_mm3);
}

TEST(Shell, BadOptionsAreErrors) {
  const TriangleMesh cube = test::make_cube(20);
  for (const ShellOptions& o : {ShellOptions{0, 0.5, 0}, ShellOptions{-1, 0.5, 0}, ShellOptions{2.5, 0, 0}, ShellOptions{2.5, -0.5, 0},
                                ShellOptions{std::nan(""), 0.5, 0}, ShellOptions{2.5, std::nan(""), 0}, ShellOptions{2.5, 2.0, 0},
                                ShellOptions{2.5, 0.5, -0.1}, ShellOptions{2.5, 0.5, 1.5}}) {
    auto s = make_shell(cube, o);
    ASSERT_FALSE(s.ok()) << o.thickness_mm << " " << o.voxel_mm << " " << o.adaptivity;
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  }
  EXPECT_FALSE(make_shell(TriangleMesh{}).ok());
}

TEST(Shell, VoxelGuardNamesAVoxelThatFits) {
  const TriangleMesh cube = test::make_cube(200);
  ShellOptions o;
  o.thickness_mm = 5;
  o.max_voxels = 1e6;
  auto s = make_shell(cube, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  const std::string& m = s.error().message;
  const auto at = m.find("at least ");
  ASSERT_NE(at, std::string::npos) << m;
  const double ok = std::stod(m.substr(at + 9));
  EXPECT_GT(ok, o.voxel_mm);
  EXPECT_LE(ok, 2.5);
  o.voxel_mm = ok;
  // The named size passes the guard and builds.
  auto s2 = make_shell(cube, o);
  EXPECT_TRUE(s2.ok()) << s2.error().message;
}

TEST(Shell, SpotAt400mm) {
  const std::filesystem::path path = ZOMEFAB_SHARED_DIR "/meshes/spot.obj";
  ASSERT_TRUE(std::filesystem::exists(path)) << "the shared meshes are missing: " << path;
  auto m = prepare_model(path, ScaleRequest{400.0, std::nullopt, Axis::kY});
  ASSERT_TRUE(m.ok()) << m.error().message;
  auto s = make_shell(m->mesh);
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_good_inner(*s, 0.5);
  EXPECT_GT(s->shell_volume_mm3, 0);
  EXPECT_LT(s->shell_volume_mm3, 0.2 * s->outer_volume_mm3);
}

}  // namespace
}  // namespace zomefab
