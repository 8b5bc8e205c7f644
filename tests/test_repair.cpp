// Mesh repair (repair_mesh, prepare_model's --repair): small generated faults with known answers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <unistd.h>

#include "mesh/cgal_cleanup.hpp"
#include "mesh/enclosed_parts.hpp"
#include "shapes.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab {
namespace {

namespace fs = std::filesystem;
using test::append_mesh;
using test::make_box;
using test::make_ellipsoid;
using test::make_fine_box;

bool usable(const TriangleMesh& m) {
  MeshReport r = analyze_mesh(m);
  check_self_intersections(m, r);
  return check_usable(r).ok() && r.outward() && r.self_intersections_checked && r.self_intersecting_pairs == 0;
}

TEST(Repair, ACubeWithAHoleIsFilledFlat) {
  // A 40 mm cube of 4 × 4 grids per face with two adjacent triangles of the top face removed: one
  // hole of 4 edges (a 10 × 10 mm square, perimeter 40 mm) in a plane.
  TriangleMesh m = make_fine_box({0, 0, 0}, {40, 40, 40}, 4);
  const std::size_t n = m.triangles.size();
  // The top face (axis z, side 1) is the last 32 triangles; its cell (1, 1) is triangles 2*(1*4+1).
  const std::size_t cell = n - 32 + 2 * (1 * 4 + 1);
  m.triangles.erase(m.triangles.begin() + static_cast<std::ptrdiff_t>(cell), m.triangles.begin() + static_cast<std::ptrdiff_t>(cell + 2));
  ASSERT_EQ(analyze_mesh(m).open_edges, 4u);

  RepairReport report;
  Result<TriangleMesh> r = repair_mesh(m, {}, report);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(usable(*r));
  EXPECT_EQ(report.holes_filled, 1u);
  EXPECT_NEAR(report.largest_hole_filled_mm, 40.0, 1e-9);
  EXPECT_FALSE(report.wrapped);
  EXPECT_TRUE(report.changed);
  // The patch lies in the top face's plane: the volume is the cube's. Its points are as far from
  // the input's triangles as from the hole's edge: more than 0, at most half the hole's 10 mm.
  EXPECT_NEAR(analyze_mesh(*r).signed_volume, 64000.0, 1e-6 * 64000.0);
  EXPECT_GT(report.max_deviation_mm, 1.0);
  EXPECT_LE(report.max_deviation_mm, 5.0 + 1e-9);
}

TEST(Repair, TwoOverlappingBoxesAreJoinedByTheirUnion) {
  // Each box closed and outward, the two crossing: check_usable passes, the self-intersection
  // test does not; auto joins them. Union volume: 8 + 8 - 1 × 1.5 × 1.25 (cm, here ×10 mm).
  TriangleMesh m = test::make_overlapping_boxes();
  for (auto& v : m.vertices) v *= 10;
  RepairReport report;
  Result<TriangleMesh> r = repair_mesh(m, {}, report);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(usable(*r));
  const MeshReport a = analyze_mesh(*r);
  EXPECT_EQ(a.components, 1u);
  EXPECT_NEAR(a.signed_volume, 14125.0, 1e-6 * 14125.0);
  EXPECT_EQ(report.parts_joined, 1u);
  EXPECT_FALSE(report.wrapped);
  EXPECT_LT(report.max_deviation_mm, 1e-6);  // the union's surface is made of the input's
}

TEST(Repair, ANonManifoldEdgeIsSplitAndAFlapDropped) {
  // A 10 mm cube with a single triangle hung on one of its edges: that edge has 3 triangles.
  TriangleMesh m = make_box({0, 0, 0}, {10, 10, 10});
  m.vertices.push_back({5, -8, -8});
  m.triangles.push_back({0, 1, 8});  // on the edge from vertex 0 (0,0,0) to 1 (10,0,0)
  const MeshReport before = analyze_mesh(m);
  ASSERT_EQ(before.nonmanifold_edges, 1u);
  ASSERT_FALSE(check_usable(before).ok());

  RepairReport report;
  Result<TriangleMesh> r = repair_mesh(m, {}, report);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(usable(*r));
  EXPECT_GT(report.split_vertices, 0u);
  EXPECT_EQ(report.parts_dropped, 1u);  // the flap, closed by its hole's patch, has no volume
  EXPECT_FALSE(report.wrapped);
  const MeshReport a = analyze_mesh(*r);
  EXPECT_EQ(a.triangles, 12u);
  EXPECT_NEAR(a.signed_volume, 1000.0, 1e-9);
}

TEST(Repair, ASoupIsRebuiltByTheAlphaWrap) {
  // A 20 mm sphere whose triangles share no vertex and are shrunk by 2 % towards their centres:
  // nothing to weld, no part with a volume; only the wrap makes a solid of it.
  const TriangleMesh sphere = make_ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(20), 3);
  TriangleMesh soup;
  for (const auto& t : sphere.triangles) {
    const Eigen::Vector3d c = (sphere.vertices[t[0]] + sphere.vertices[t[1]] + sphere.vertices[t[2]]) / 3.0;
    const int base = static_cast<int>(soup.vertices.size());
    for (int i : t) soup.vertices.push_back(c + 0.98 * (sphere.vertices[i] - c));
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  RepairOptions o;
  o.alpha_mm = 2;
  o.offset_mm = 0.2;
  RepairReport report;
  Result<TriangleMesh> r = repair_mesh(soup, o, report);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(usable(*r));
  EXPECT_TRUE(report.wrapped);
  EXPECT_EQ(report.alpha_mm, 2.0);
  EXPECT_EQ(report.offset_mm, 0.2);
  const MeshReport a = analyze_mesh(*r);
  EXPECT_EQ(a.components, 1u);
  // The icosphere's volume, grown by about the offset: within a few per cent of 4/3 π 20.2³.
  const double inscribed = analyze_mesh(sphere).signed_volume;
  EXPECT_GT(a.signed_volume, inscribed);
  EXPECT_LT(a.signed_volume, 4.0 / 3.0 * std::numbers::pi * std::pow(20.6, 3));
  // Every point of the wrap is near the input: the offset, plus the bridged gaps' sag.
  EXPECT_GT(report.max_deviation_mm, 0.1);
  EXPECT_LT(report.max_deviation_mm, 1.0);
}

TEST(Repair, WrapModeWrapsEvenAGoodMeshAndNoneChangesNothing) {
  const TriangleMesh cube = make_box({0, 0, 0}, {30, 30, 30});
  RepairOptions wrap;
  wrap.mode = RepairMode::kWrap;
  RepairReport report;
  Result<TriangleMesh> r = repair_mesh(cube, wrap, report);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(usable(*r));
  EXPECT_TRUE(report.wrapped);
  // 30 mm cube: alpha from the size (diagonal 52 mm / 250, raised to 1 mm), offset alpha / 10.
  EXPECT_EQ(report.alpha_mm, 1.0);
  EXPECT_NEAR(report.offset_mm, 0.1, 1e-12);

  TriangleMesh open = cube;
  open.triangles.pop_back();
  RepairOptions none;
  none.mode = RepairMode::kNone;
  r = repair_mesh(open, none, report);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidMesh);
  EXPECT_NE(r.error().message.find("--repair none"), std::string::npos) << r.error().message;
}

// A sliver CGAL's exact degenerate-face removal does not see (its corners are not collinear,
// only within 1e-12 of it, which analyze_mesh counts as degenerate): the tetrahedron's edge 0-1
// is met on one side by the sliver (0, 1, m), m 1.4e-12 mm off the edge. What CGAL's
// self-intersection repair left in a spot piece at 250 mm.
TEST(Repair, AnAlmostDegenerateSliverIsCollapsed) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {5, 1e-12, -1e-12}};
  m.triangles = {{0, 2, 1}, {0, 4, 3}, {4, 1, 3}, {0, 1, 4}, {0, 3, 2}, {1, 2, 3}};
  const MeshReport before = analyze_mesh(m);
  ASSERT_TRUE(before.closed() && before.manifold() && before.consistently_oriented());
  ASSERT_EQ(before.degenerate_triangles, 1u);
  EXPECT_TRUE(remove_degenerate_triangles(m));  // nothing exactly degenerate: CGAL changes nothing
  EXPECT_EQ(analyze_mesh(m).degenerate_triangles, 1u);
  ASSERT_TRUE(remove_almost_degenerate_triangles(m));
  const MeshReport after = analyze_mesh(m);
  EXPECT_EQ(after.degenerate_triangles, 0u);
  EXPECT_TRUE(after.closed() && after.manifold() && after.consistently_oriented());
  EXPECT_LE(m.triangles.size(), 6u);  // the edge flipped (or the short one collapsed)
  EXPECT_NEAR(after.signed_volume, 1000.0 / 6, 1e-6);
}

TEST(Repair, ModeNamesRoundTrip) {
  for (RepairMode m : {RepairMode::kAuto, RepairMode::kWrap, RepairMode::kNone})
    EXPECT_EQ(parse_repair_mode(repair_mode_name(m)), m);
  EXPECT_FALSE(parse_repair_mode("Auto").has_value());
  EXPECT_FALSE(parse_repair_mode("").has_value());
}

class RepairFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("zomefab_repair_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write_obj(const std::string& name, const TriangleMesh& m) {
    const fs::path p = dir_ / name;
    std::ofstream f(p);
    for (const auto& v : m.vertices) f << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : m.triangles) f << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    return p;
  }
  fs::path dir_;
};

TEST_F(RepairFiles, PrepareModelRepairsByDefaultAndRefusesWithNone) {
  TriangleMesh open = make_box({0, 0, 0}, {1, 1, 1});
  open.triangles.pop_back();  // a hole of 3 edges
  const fs::path p = write_obj("open.obj", open);
  ScaleRequest req;
  req.height_mm = 50;
  Result<PreparedModel> pm = prepare_model(p, req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_TRUE(pm->repair.changed);
  EXPECT_EQ(pm->repair.holes_filled, 1u);
  EXPECT_NEAR(analyze_mesh(pm->mesh).signed_volume, 125000.0, 1e-6 * 125000.0);
  EXPECT_FALSE(pm->input_report.closed());  // the report is of the file, not of the repair

  RepairOptions none;
  none.mode = RepairMode::kNone;
  pm = prepare_model(p, req, none);
  ASSERT_FALSE(pm.ok());
  EXPECT_EQ(pm.error().code, ErrorCode::kInvalidMesh);
  EXPECT_NE(pm.error().message.find("open mesh"), std::string::npos) << pm.error().message;

  // Overlapping parts in one file: joined, the self-intersections gone with the union.
  TriangleMesh two = make_box({0, 0, 0}, {2, 2, 2});
  append_mesh(two, make_box({1, 0.5, 0.75}, {3, 2.5, 2.75}));
  pm = prepare_model(write_obj("two.obj", two), req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_GT(pm->input_report.self_intersecting_pairs, 0u);
  EXPECT_EQ(pm->repair.parts_joined, 1u);
  EXPECT_EQ(analyze_mesh(pm->mesh).components, 1u);
}

TEST_F(RepairFiles, PartsInsideOthersAreRemovedAndPartsApartKept) {
  // A 40 mm box holding a cavity (an inward box: hollowed as for resin printing), a solid within
  // that cavity and an "eye" within the wall; a box apart from it all stays.
  TriangleMesh m = make_box({0, 0, 0}, {40, 40, 40});
  TriangleMesh cavity = make_box({5, 5, 5}, {35, 35, 35});
  for (auto& t : cavity.triangles) std::swap(t[1], t[2]);
  append_mesh(m, cavity);
  append_mesh(m, make_box({15, 15, 15}, {25, 25, 25}));   // inside the cavity
  append_mesh(m, make_box({1, 1, 1}, {3, 3, 3}));         // inside the wall
  append_mesh(m, make_box({60, 0, 0}, {70, 10, 10}));     // apart
  const MeshReport in = analyze_mesh(m);
  ASSERT_TRUE(check_usable(in).ok());
  ASSERT_EQ(in.components, 5u);
  TriangleMesh direct = m;
  EXPECT_EQ(remove_enclosed_parts(direct), 3u);
  EXPECT_EQ(analyze_mesh(direct).components, 2u);
  EXPECT_NEAR(analyze_mesh(direct).signed_volume, 64000.0 + 1000.0, 1e-6);

  ScaleRequest req;
  req.height_mm = 40;  // scale 1
  Result<PreparedModel> pm = prepare_model(write_obj("nested.obj", m), req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_TRUE(pm->repair.changed);
  EXPECT_EQ(pm->repair.parts, 2u);
  ASSERT_EQ(pm->repair.steps.size(), 1u);
  EXPECT_NE(pm->repair.steps[0].find("removed 3 parts inside another"), std::string::npos) << pm->repair.steps[0];
  EXPECT_NEAR(analyze_mesh(pm->mesh).signed_volume, 65000.0, 1e-6);
  // --repair none takes the mesh as it is.
  RepairOptions none;
  none.mode = RepairMode::kNone;
  pm = prepare_model(write_obj("nested.obj", m), req, none);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_FALSE(pm->repair.changed);
  EXPECT_EQ(analyze_mesh(pm->mesh).components, 5u);
  // Nothing inside anything: untouched.
  TriangleMesh apart = make_box({0, 0, 0}, {10, 10, 10});
  append_mesh(apart, make_box({20, 0, 0}, {30, 10, 10}));
  EXPECT_EQ(remove_enclosed_parts(apart), 0u);
  EXPECT_EQ(apart.triangles.size(), 24u);
}

}  // namespace
}  // namespace zomefab
