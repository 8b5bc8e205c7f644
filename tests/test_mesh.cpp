// Mesh intake: analysis of small generated shapes with exact expectations, reading files
// (good and garbage), scaling, and the facts of the shared test meshes (meshes/INDEX.md).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "shapes.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/mesh_order.hpp"

namespace zomefab {
namespace {

namespace fs = std::filesystem;

// ---- Generated shapes --------------------------------------------------------------------

// Appends an axis-aligned box, wound outward, with its own 8 vertices.
void add_box(TriangleMesh& m, Eigen::Vector3d lo, Eigen::Vector3d size) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(lo + Eigen::Vector3d((i & 1) ? size.x() : 0, (i & 2) ? size.y() : 0, (i & 4) ? size.z() : 0));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({base + q[0], base + q[1], base + q[2]});
    m.triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

TriangleMesh unit_cube() {
  TriangleMesh m;
  add_box(m, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  return m;
}

void add_tetrahedron(TriangleMesh& m, Eigen::Vector3d at) {
  const int b = static_cast<int>(m.vertices.size());
  m.vertices.push_back(at);
  m.vertices.push_back(at + Eigen::Vector3d(1, 0, 0));
  m.vertices.push_back(at + Eigen::Vector3d(0, 1, 0));
  m.vertices.push_back(at + Eigen::Vector3d(0, 0, 1));
  m.triangles.push_back({b + 0, b + 2, b + 1});
  m.triangles.push_back({b + 0, b + 1, b + 3});
  m.triangles.push_back({b + 0, b + 3, b + 2});
  m.triangles.push_back({b + 1, b + 2, b + 3});
}

// Joins vertices with identical coordinates (so that separately built parts touch).
TriangleMesh weld(const TriangleMesh& in) {
  TriangleMesh out;
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(in.vertices.size());
  for (std::size_t i = 0; i < in.vertices.size(); ++i) {
    const auto& p = in.vertices[i];
    auto [it, inserted] = index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(out.vertices.size()));
    if (inserted) out.vertices.push_back(p);
    remap[i] = it->second;
  }
  for (auto t : in.triangles) {
    for (int& v : t) v = remap[v];
    out.triangles.push_back(t);
  }
  return out;
}

TriangleMesh inside_out(TriangleMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// ---- Files -------------------------------------------------------------------------------

class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("zomefab_mesh_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  fs::path dir_;
};

std::string obj_text(const TriangleMesh& m) {
  std::string s = "# test\n";
  for (const auto& v : m.vertices) s += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& t : m.triangles)
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  return s;
}

std::string ascii_stl(const TriangleMesh& m) {
  std::string s = "solid test\n";
  for (const auto& t : m.triangles) {
    s += "facet normal 0 0 0\n outer loop\n";
    for (int v : t) {
      const auto& p = m.vertices[v];
      s += "  vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
    s += " endloop\nendfacet\n";
  }
  return s + "endsolid test\n";
}

std::string binary_stl(const TriangleMesh& m, std::uint32_t claimed_count = UINT32_MAX) {
  std::string s(80, ' ');
  s.replace(0, 11, "binary test");
  const std::uint32_t n = claimed_count == UINT32_MAX ? static_cast<std::uint32_t>(m.triangles.size()) : claimed_count;
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : m.triangles) {
    float f[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) f[3 + 3 * k + c] = static_cast<float>(m.vertices[t[k]][c]);
    s.append(reinterpret_cast<const char*>(f), sizeof f);
    s.append(2, '\0');
  }
  return s;
}

std::string ply_text(const TriangleMesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.vertices.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) s += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& t : m.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

std::string off_text(const TriangleMesh& m) {
  std::string s = "OFF\n" + std::to_string(m.vertices.size()) + " " + std::to_string(m.triangles.size()) + " 0\n";
  for (const auto& v : m.vertices) s += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& t : m.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---- Analysis of generated shapes --------------------------------------------------------

TEST(MeshAnalysis, UnitCubeIsClosedManifoldWithVolumeOne) {
  const MeshReport r = analyze_mesh(unit_cube());
  EXPECT_EQ(r.triangles, 12u);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_FALSE(r.has_nan);
  EXPECT_EQ(r.signed_volume, 1.0);
  EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented() && r.outward());
  EXPECT_EQ(r.bbox.min(), Eigen::Vector3d::Zero());
  EXPECT_EQ(r.bbox.max(), Eigen::Vector3d::Ones());
  EXPECT_TRUE(check_usable(r).ok());
}

// Parts numbered by their first triangle; a shared vertex alone joins two parts.
TEST(MeshAnalysis, TrianglePartsFollowSharedVertices) {
  TriangleMesh m = test::make_box({5, 0, 0}, {6, 1, 1});
  test::append_mesh(m, test::make_cube(1));
  std::vector<int> want(24, 0);
  std::fill(want.begin() + 12, want.end(), 1);
  EXPECT_EQ(triangle_parts(m), want);
  // A triangle from the first box's corner (5, 0, 0), vertex 0, to the cube's: one part.
  m.vertices.push_back({3, 0.5, 0.5});
  m.triangles.push_back({0, 8 + 1, static_cast<int>(m.vertices.size()) - 1});
  const std::vector<int> joined = triangle_parts(m);
  EXPECT_TRUE(std::all_of(joined.begin(), joined.end(), [](int p) { return p == 0; }));
  EXPECT_TRUE(triangle_parts(TriangleMesh{}).empty());
}

TEST(MeshAnalysis, VolumeScalesWithBox) {
  TriangleMesh m;
  add_box(m, Eigen::Vector3d(-3, 5, 2), Eigen::Vector3d(2, 3, 4));
  EXPECT_NEAR(analyze_mesh(m).signed_volume, 24.0, 1e-12);
}

TEST(MeshAnalysis, CubeMissingOneTriangleHasThreeOpenEdges) {
  TriangleMesh m = unit_cube();
  m.triangles.pop_back();  // (1, 7, 5) of the +x face
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.triangles, 11u);
  EXPECT_EQ(r.open_edges, 3u);
  EXPECT_FALSE(r.closed());
  ASSERT_EQ(r.open_edge_examples.size(), 3u);
  EXPECT_EQ(r.open_edge_examples[0], (std::array<int, 2>{1, 5}));
  EXPECT_EQ(r.open_edge_examples[1], (std::array<int, 2>{1, 7}));
  EXPECT_EQ(r.open_edge_examples[2], (std::array<int, 2>{5, 7}));
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidMesh);
  EXPECT_TRUE(contains(s.error().message, "open mesh: 3 open edges (e.g. vertices 1-5, 1-7, 5-7)"))
      << s.error().message;
  EXPECT_TRUE(contains(s.error().message, "--repair auto")) << s.error().message;
  EXPECT_FALSE(contains(s.error().message, "\n"));
}

TEST(MeshAnalysis, InsideOutCubeHasNegativeVolumeAndIsFixed) {
  const TriangleMesh m = inside_out(unit_cube());
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.signed_volume, -1.0);
  EXPECT_TRUE(r.consistently_oriented());
  EXPECT_FALSE(r.outward());
  EXPECT_TRUE(check_usable(r).ok());  // inward is fixable, not a fault
  const TriangleMesh fixed = oriented_outward(m, r);
  EXPECT_EQ(analyze_mesh(fixed).signed_volume, 1.0);
  // An outward mesh is left alone.
  const TriangleMesh cube = unit_cube();
  EXPECT_EQ(oriented_outward(cube, analyze_mesh(cube)).triangles, cube.triangles);
}

TEST(MeshAnalysis, TwoCubesSharingAnEdgeGiveANonManifoldEdge) {
  TriangleMesh m;
  add_box(m, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Ones());
  add_box(m, Eigen::Vector3d(1, 1, 0), Eigen::Vector3d::Ones());
  const MeshReport r = analyze_mesh(weld(m));
  EXPECT_EQ(r.vertices, 14u);
  EXPECT_EQ(r.triangles, 24u);
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  ASSERT_EQ(r.nonmanifold_edge_examples.size(), 1u);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);  // the two ends are joined through the edge itself
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.signed_volume, 2.0);
  EXPECT_FALSE(r.manifold());
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "1 non-manifold edge")) << s.error().message;
}

TEST(MeshAnalysis, TwoTetrahedraSharingAVertexGiveANonManifoldVertex) {
  TriangleMesh m;
  add_tetrahedron(m, Eigen::Vector3d(0, 0, 0));
  add_tetrahedron(m, Eigen::Vector3d(-1, 0, 0));  // its second corner is the first one's origin
  const TriangleMesh w = weld(m);
  ASSERT_EQ(w.vertices.size(), 7u);
  const MeshReport r = analyze_mesh(w);
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  ASSERT_EQ(r.nonmanifold_vertex_examples.size(), 1u);
  EXPECT_EQ(w.vertices[r.nonmanifold_vertex_examples[0]], Eigen::Vector3d::Zero());
  EXPECT_EQ(r.components, 2u);
  EXPECT_NEAR(r.signed_volume, 2.0 / 6.0, 1e-15);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "1 non-manifold vertex")) << s.error().message;
}

TEST(MeshAnalysis, OneFlippedTriangleGivesThreeMisorientedEdges) {
  TriangleMesh m = unit_cube();
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.misoriented_edges, 3u);
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_TRUE(r.manifold());
  EXPECT_FALSE(r.consistently_oriented());
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "inconsistent orientation: 3 edges")) << s.error().message;
}

TEST(MeshAnalysis, SeparateCubesAreTwoComponents) {
  TriangleMesh m;
  add_box(m, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Ones());
  add_box(m, Eigen::Vector3d(3, 0, 0), Eigen::Vector3d::Ones());
  m.vertices.emplace_back(100, 100, 100);  // unreferenced: not in the bbox
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.vertices, 16u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.signed_volume, 2.0);
  EXPECT_EQ(r.bbox.max(), Eigen::Vector3d(4, 1, 1));
  EXPECT_TRUE(check_usable(r).ok());
}

TEST(MeshAnalysis, DegenerateTrianglesAreCounted) {
  TriangleMesh m = unit_cube();
  m.triangles.push_back({0, 0, 1});                // repeated vertex
  m.vertices.emplace_back(0.5, 0, 0);              // on the edge 0-1: zero area
  m.triangles.push_back({0, 8, 1});
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.degenerate_triangles, 2u);
}

TEST(MeshAnalysis, NanCoordinateIsRefused) {
  TriangleMesh m = unit_cube();
  m.vertices[3].y() = std::numeric_limits<double>::quiet_NaN();
  const MeshReport r = analyze_mesh(m);
  EXPECT_TRUE(r.has_nan);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidMesh);
  EXPECT_TRUE(contains(s.error().message, "NaN")) << s.error().message;

  m.vertices[3].y() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(analyze_mesh(m).has_nan);
}

TEST(MeshAnalysis, FlatClosedSheetHasNoVolume) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 1}};
  const MeshReport r = analyze_mesh(m);
  EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented());
  EXPECT_EQ(r.signed_volume, 0.0);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "model has no volume (|signed volume| = 0")) << s.error().message;
}

TEST(MeshAnalysis, EmptyMeshIsRefused) {
  const MeshReport r = analyze_mesh(TriangleMesh{});
  EXPECT_EQ(r.triangles, 0u);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidMesh);
}

TEST(MeshAnalysis, ExamplesAreCappedAtTen) {
  TriangleMesh m;
  for (int i = 0; i < 20; ++i) {
    m.vertices.emplace_back(i, 0, 0);
    m.vertices.emplace_back(i, 1, 0);
    m.vertices.emplace_back(i, 0, 1);
    m.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
  }
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.open_edges, 60u);
  EXPECT_EQ(r.components, 20u);
  EXPECT_EQ(r.open_edge_examples.size(), 10u);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "60 open edges (e.g. vertices 0-1, 0-2, 1-2, ...);")) << s.error().message;
}

TEST(MeshAnalysis, FormatReport) {
  const std::string text = format_report(analyze_mesh(unit_cube()));
  EXPECT_TRUE(contains(text, "triangles: 12\n")) << text;
  EXPECT_TRUE(contains(text, "vertices: 8\n")) << text;
  EXPECT_TRUE(contains(text, "components: 1\n")) << text;
  EXPECT_TRUE(contains(text, "open edges: 0\n")) << text;
  EXPECT_TRUE(contains(text, "non-manifold edges: 0 / vertices: 0\n")) << text;
  EXPECT_TRUE(contains(text, "orientation: consistent, outward (signed volume 1)\n")) << text;
  EXPECT_TRUE(contains(text, "bounding box: 1 x 1 x 1 (min (0, 0, 0), max (1, 1, 1))\n")) << text;
  EXPECT_TRUE(contains(text, "usable: yes\n")) << text;

  TriangleMesh open = unit_cube();
  open.triangles.pop_back();
  const std::string bad = format_report(analyze_mesh(open));
  EXPECT_TRUE(contains(bad, "open edges: 3\n")) << bad;
  EXPECT_TRUE(contains(bad, "usable: no: open mesh: 3 open edges")) << bad;

  const std::string inward = format_report(analyze_mesh(inside_out(unit_cube())));
  EXPECT_TRUE(contains(inward, "orientation: consistent, inward (signed volume -1)\n")) << inward;
}

// ---- Self-intersections ------------------------------------------------------------------

MeshReport self_intersection_report(const TriangleMesh& m) {
  MeshReport r = analyze_mesh(m);
  check_self_intersections(m, r);
  return r;
}

// On the surface of the box [lo, hi]: within it and on one of its face planes.
bool on_box_surface(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  constexpr double eps = 1e-9;
  if (((p - lo).array() < -eps).any() || ((p - hi).array() > eps).any()) return false;
  return ((p - lo).array().abs() < eps).any() || ((p - hi).array().abs() < eps).any();
}

TEST(MeshSelfIntersection, BoxAndSphereHaveNone) {
  for (const TriangleMesh& m : {unit_cube(), test::make_cube(3), test::make_ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d(3, 2, 1))}) {
    const MeshReport r = self_intersection_report(m);
    EXPECT_TRUE(r.self_intersections_checked);
    EXPECT_EQ(r.self_intersecting_pairs, 0u);
    EXPECT_TRUE(r.self_intersection_examples.empty());
  }
  EXPECT_TRUE(contains(format_report(self_intersection_report(unit_cube())), "self-intersections: none\n"));
}

TEST(MeshSelfIntersection, OverlappingBoxesCrossEachOther) {
  const TriangleMesh m = test::make_overlapping_boxes();
  const MeshReport r = self_intersection_report(m);
  ASSERT_TRUE(r.closed() && r.manifold() && r.consistently_oriented());
  EXPECT_EQ(r.components, 2u);
  ASSERT_TRUE(r.self_intersections_checked);
  EXPECT_GT(r.self_intersecting_pairs, 0u);
  ASSERT_EQ(r.self_intersection_examples.size(), std::min<std::size_t>(10, r.self_intersecting_pairs));
  ASSERT_EQ(r.self_intersection_points.size(), r.self_intersection_examples.size());
  for (std::size_t i = 0; i < r.self_intersection_examples.size(); ++i) {
    // One triangle of each box (each box alone is clean), met where both surfaces are.
    const auto& t = r.self_intersection_examples[i];
    EXPECT_LT(t[0], 12);
    EXPECT_GE(t[1], 12);
    const Eigen::Vector3d& p = r.self_intersection_points[i];
    EXPECT_TRUE(on_box_surface(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(2))) << p.transpose();
    EXPECT_TRUE(on_box_surface(p, Eigen::Vector3d(1, 0.5, 0.75), Eigen::Vector3d(3, 2.5, 2.75))) << p.transpose();
  }
  // Sorted: the first example is the smallest pair.
  EXPECT_TRUE(std::is_sorted(r.self_intersection_examples.begin(), r.self_intersection_examples.end()));
}

TEST(MeshSelfIntersection, CornerPushedThroughTheOppositeFace) {
  const MeshReport r = self_intersection_report(test::make_pierced_cube());
  ASSERT_TRUE(r.closed() && r.manifold() && r.consistently_oriented());
  EXPECT_EQ(r.components, 1u);
  ASSERT_TRUE(r.self_intersections_checked);
  EXPECT_GT(r.self_intersecting_pairs, 0u);
  ASSERT_FALSE(r.self_intersection_examples.empty());
  for (std::size_t i = 0; i < r.self_intersection_examples.size(); ++i) {
    // Each pair holds a bottom triangle (0 or 1, z = 0) and is met on the bottom face.
    EXPECT_LE(r.self_intersection_examples[i][0], 1);
    const Eigen::Vector3d& p = r.self_intersection_points[i];
    EXPECT_NEAR(p.z(), 0.0, 1e-12);
    EXPECT_TRUE(p.x() > 0 && p.x() < 1 && p.y() > 0 && p.y() < 1) << p.transpose();
  }
  const std::string text = format_report(r);
  EXPECT_TRUE(contains(text, fmt::format("self-intersections: {} triangle pairs (e.g. triangles {} and {} at (", r.self_intersecting_pairs,
                                         r.self_intersection_examples[0][0], r.self_intersection_examples[0][1])))
      << text;
  EXPECT_TRUE(contains(text, "usable: yes\n")) << text;  // the pipeline repairs (or refuses) them itself
}

TEST(MeshSelfIntersection, OnlyClosedManifoldOrientedMeshesAreChecked) {
  // Not a halfedge mesh CGAL can take (or not one the pipeline would use): not checked, 0.
  TriangleMesh open = test::make_pierced_cube();
  open.triangles.pop_back();
  TriangleMesh flipped_one = test::make_pierced_cube();
  std::swap(flipped_one.triangles[5][1], flipped_one.triangles[5][2]);
  TriangleMesh pinched;  // two tetrahedra sharing a vertex
  add_tetrahedron(pinched, Eigen::Vector3d::Zero());
  add_tetrahedron(pinched, Eigen::Vector3d(1, 0, 0));
  pinched = weld(pinched);
  for (const TriangleMesh& m : {open, flipped_one, pinched}) {
    const MeshReport r = self_intersection_report(m);
    ASSERT_FALSE(r.closed() && r.manifold() && r.consistently_oriented());
    EXPECT_FALSE(r.self_intersections_checked);
    EXPECT_EQ(r.self_intersecting_pairs, 0u);
    EXPECT_TRUE(contains(format_report(r), "self-intersections: not checked (needs a closed, manifold, consistently oriented mesh)\n"));
  }
  // analyze_mesh alone does not look.
  const MeshReport plain = analyze_mesh(test::make_pierced_cube());
  EXPECT_FALSE(plain.self_intersections_checked);
  EXPECT_EQ(plain.self_intersecting_pairs, 0u);
  EXPECT_TRUE(contains(format_report(plain), "self-intersections: not checked\n"));
}

// ---- Scaling -----------------------------------------------------------------------------

TEST(MeshScale, HeightAlongUpAxisAndSize) {
  TriangleMesh m;
  add_box(m, Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 4, 1));
  const MeshReport r = analyze_mesh(m);
  ScaleRequest req;
  req.height_mm = 100;
  Result<double> f = scale_factor(r, req);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_DOUBLE_EQ(*f, 25.0);  // y extent 4
  req.up = Axis::kZ;
  f = scale_factor(r, req);
  ASSERT_TRUE(f.ok());
  EXPECT_DOUBLE_EQ(*f, 100.0);  // z extent 1
  req.up = Axis::kX;
  EXPECT_DOUBLE_EQ(*scale_factor(r, req), 50.0);

  ScaleRequest size;
  size.size_mm = 200;
  size.up = Axis::kZ;  // irrelevant for --size
  f = scale_factor(r, size);
  ASSERT_TRUE(f.ok());
  EXPECT_DOUBLE_EQ(*f, 50.0);  // largest extent 4

  const TriangleMesh s = scaled(m, 10);
  EXPECT_EQ(s.vertices[0], Eigen::Vector3d(10, 10, 10));  // about the origin
  EXPECT_EQ(s.triangles, m.triangles);
  EXPECT_NEAR(analyze_mesh(s).signed_volume, 8000.0, 1e-9);
}

TEST(MeshScale, BadRequestsAreErrors) {
  const MeshReport r = analyze_mesh(unit_cube());
  ScaleRequest none;
  Result<double> f = scale_factor(r, none);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(f.error().message, "give exactly one of --height or --size");

  ScaleRequest both;
  both.height_mm = 10;
  both.size_mm = 10;
  f = scale_factor(r, both);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().message, "give exactly one of --height or --size");

  for (double bad : {0.0, -5.0, std::numeric_limits<double>::quiet_NaN()}) {
    ScaleRequest req;
    req.height_mm = bad;
    f = scale_factor(r, req);
    ASSERT_FALSE(f.ok());
    EXPECT_EQ(f.error().code, ErrorCode::kInvalidArgument);
    EXPECT_TRUE(contains(f.error().message, "must be positive")) << f.error().message;
    ScaleRequest sreq;
    sreq.size_mm = bad;
    f = scale_factor(r, sreq);
    ASSERT_FALSE(f.ok());
    EXPECT_TRUE(contains(f.error().message, "--size must be positive")) << f.error().message;
  }
}

TEST(MeshScale, ZeroExtentIsAnError) {
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 1}};
  const MeshReport r = analyze_mesh(flat);
  ScaleRequest req;
  req.height_mm = 10;
  req.up = Axis::kZ;
  Result<double> f = scale_factor(r, req);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().message, "model has zero extent along z");
  req.up = Axis::kY;
  EXPECT_TRUE(scale_factor(r, req).ok());
  ScaleRequest size;
  size.size_mm = 10;
  EXPECT_FALSE(scale_factor(analyze_mesh(TriangleMesh{}), size).ok());
}

TEST(MeshScale, AxisNames) {
  EXPECT_EQ(parse_axis("x"), Axis::kX);
  EXPECT_EQ(parse_axis("y"), Axis::kY);
  EXPECT_EQ(parse_axis("Z"), Axis::kZ);
  EXPECT_FALSE(parse_axis("w").has_value());
  EXPECT_FALSE(parse_axis("").has_value());
  EXPECT_FALSE(parse_axis("xy").has_value());
  for (Axis a : {Axis::kX, Axis::kY, Axis::kZ}) EXPECT_EQ(parse_axis(axis_name(a)), a);
}

// ---- Reading files -----------------------------------------------------------------------

TEST_F(MeshFiles, ReadsCubeInEveryFormat) {
  const TriangleMesh cube = unit_cube();
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"cube.obj", obj_text(cube)},
           {"cube.OBJ", obj_text(cube)},
           {"cube.stl", ascii_stl(cube)},
           {"cube_bin.stl", binary_stl(cube)},
           {"cube.ply", ply_text(cube)},
           {"cube.off", off_text(cube)}}) {
    SCOPED_TRACE(name);
    Result<TriangleMesh> m = read_mesh(write(name, bytes));
    ASSERT_TRUE(m.ok()) << m.error().message;
    const MeshReport r = analyze_mesh(*m);
    EXPECT_EQ(r.triangles, 12u);
    EXPECT_EQ(r.vertices, 8u);  // STL corners merged
    EXPECT_EQ(m->vertices.size(), 8u);
    EXPECT_EQ(r.open_edges, 0u);
    EXPECT_TRUE(r.manifold());
    EXPECT_NEAR(r.signed_volume, 1.0, 1e-12);
    EXPECT_TRUE(check_usable(r).ok());
  }
}

TEST_F(MeshFiles, ObjQuadsAreFanTriangulatedAndVerticesNotMerged) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
      "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2/1/1 4/2/2 8/3/3 6/4/4\n"
      "v 0 0 0\n";  // a duplicate, unreferenced vertex: kept as is
  Result<TriangleMesh> m = read_mesh(write("quads.obj", obj));
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->triangles.size(), 12u);
  EXPECT_EQ(m->vertices.size(), 9u);
  const MeshReport r = analyze_mesh(*m);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.signed_volume, 1.0);
  EXPECT_TRUE(check_usable(r).ok());
}

TEST_F(MeshFiles, MissingFileAndDirectoryAreIoErrors) {
  Result<TriangleMesh> m = read_mesh(dir_ / "nope.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kIo);
  EXPECT_TRUE(contains(m.error().message, "nope.obj")) << m.error().message;

  fs::create_directories(dir_ / "folder.stl");
  m = read_mesh(dir_ / "folder.stl");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kIo);
  EXPECT_TRUE(contains(m.error().message, "directory")) << m.error().message;
}

TEST_F(MeshFiles, ObjStatementsTheReaderDoesNotKnowAreSkippedWithAWarning) {
  // A head scan had `c 98 1.5` lines between its faces; other readers skip such statements.
  const TriangleMesh cube = unit_cube();
  std::string text = obj_text(cube);
  const std::size_t faces = text.find("\nf ");
  ASSERT_NE(faces, std::string::npos);
  text.insert(faces + 1, "c 98 1.5\nweird statement\nl 1 2\n");  // l: a polyline, not part of a surface
  text += "c 1 2\n";
  std::vector<std::string> warnings;
  Result<TriangleMesh> m = read_mesh(write("scan.obj", text), &warnings);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->triangles.size(), cube.triangles.size());
  EXPECT_EQ(m->vertices.size(), cube.vertices.size());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(contains(warnings[0], "skipped 4 line(s)")) << warnings[0];
  EXPECT_TRUE(contains(warnings[0], "line 10, 'c 98 1.5'")) << warnings[0];
  // A clean file warns of nothing; a bad vertex is still refused, with its line.
  warnings.clear();
  ASSERT_TRUE(read_mesh(write("clean.obj", obj_text(cube)), &warnings).ok());
  EXPECT_TRUE(warnings.empty());
  std::string bad = obj_text(cube);
  bad.insert(bad.find("\nf ") + 1, "c 98 1.5\nv 1 2\n");
  m = read_mesh(write("bad.obj", bad), &warnings);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kFormat);
  EXPECT_TRUE(contains(m.error().message, "bad vertex")) << m.error().message;
}

TEST_F(MeshFiles, EmptyAndUnknownFilesAreFormatErrors) {
  for (const char* name : {"empty.obj", "empty.stl", "empty.ply", "empty.off"}) {
    Result<TriangleMesh> m = read_mesh(write(name, ""));
    ASSERT_FALSE(m.ok()) << name;
    EXPECT_EQ(m.error().code, ErrorCode::kFormat) << name;
  }
  Result<TriangleMesh> m = read_mesh(write("cube.xyz", obj_text(unit_cube())));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kFormat);
  EXPECT_TRUE(contains(m.error().message, "unknown mesh format")) << m.error().message;
  m = read_mesh(write("noextension", obj_text(unit_cube())));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kFormat);
  // Whitespace or comments only: no triangles.
  for (const char* name : {"blank.obj", "blank.stl", "blank.off", "blank.ply"}) {
    m = read_mesh(write(name, "   \n\n# nothing\n"));
    ASSERT_FALSE(m.ok()) << name;
    EXPECT_EQ(m.error().code, ErrorCode::kFormat) << name;
  }
}

TEST_F(MeshFiles, RandomBytesGiveErrorsNotCrashes) {
  std::mt19937 rng(12345);
  for (const char* ext : {".stl", ".obj", ".ply", ".off"}) {
    for (int trial = 0; trial < 20; ++trial) {
      const std::size_t size = 1 + rng() % 5000;
      std::string bytes(size, '\0');
      for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
      const std::string name = "garbage" + std::to_string(trial) + ext;
      Result<TriangleMesh> m = read_mesh(write(name, bytes));
      ASSERT_FALSE(m.ok()) << name;
      EXPECT_EQ(m.error().code, ErrorCode::kFormat) << name << ": " << m.error().message;
      EXPECT_FALSE(contains(m.error().message, "\n"));
    }
  }
}

TEST_F(MeshFiles, PlausibleHeadersWithGarbageGiveErrors) {
  std::mt19937 rng(777);
  auto noise = [&](std::size_t n) {
    std::string s(n, '\0');
    for (char& c : s) c = static_cast<char>(rng() & 0xff);
    return s;
  };
  const std::vector<std::pair<std::string, std::string>> files = {
      {"big.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                  "property float y\nproperty float z\nelement face 4000000000\n"
                  "property list uchar int vertex_indices\nend_header\n" + noise(300)},
      {"short.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 100\n"
                    "property list uchar int vertex_indices\nend_header\n" + noise(300)},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + noise(200)},
      {"big.off", "OFF\n2000000000 2000000000 0\n0 0 0\n"},
      {"short.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n"},
      {"bad.off", "OFF\nabc def 0\n"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
      {"line.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"},
      {"words.obj", "hello world\nv 0 0 0\n"},
      {"badv.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
      {"solid.stl", "solid broken\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0\n"},
      {"solidgarbage.stl", "solid " + noise(2000)},
      {"header.stl", std::string(80, 'x') + std::string("\xff\xff\xff\x0f", 4) + noise(500)},
  };
  for (const auto& [name, bytes] : files) {
    Result<TriangleMesh> m = read_mesh(write(name, bytes));
    ASSERT_FALSE(m.ok()) << name;
    EXPECT_EQ(m.error().code, ErrorCode::kFormat) << name << ": " << m.error().message;
  }
}

TEST_F(MeshFiles, TruncatedBinaryStlIsRefused) {
  std::string bytes = binary_stl(unit_cube());
  bytes.resize(bytes.size() - 30);
  Result<TriangleMesh> m = read_mesh(write("truncated.stl", bytes));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kFormat);
  EXPECT_TRUE(contains(m.error().message, "truncated or not a binary STL")) << m.error().message;

  m = read_mesh(write("lying.stl", binary_stl(unit_cube(), 13)));
  ASSERT_FALSE(m.ok());
  EXPECT_TRUE(contains(m.error().message, "truncated or not a binary STL")) << m.error().message;

  m = read_mesh(write("tiny.stl", "abc"));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kFormat);
}

TEST_F(MeshFiles, NanCoordinatesAreRefused) {
  TriangleMesh cube = unit_cube();
  cube.vertices[2].x() = std::numeric_limits<double>::quiet_NaN();
  Result<TriangleMesh> m = read_mesh(write("nan.stl", binary_stl(cube)));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidMesh);
  EXPECT_TRUE(contains(m.error().message, "NaN")) << m.error().message;

  m = read_mesh(write("nan_line.obj", "v 0 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\n"));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidMesh);
  EXPECT_TRUE(contains(m.error().message, "line 2: NaN or infinite")) << m.error().message;

  // Text formats: either refused on read or refused by check_usable.
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"nan.obj", obj_text(cube)}, {"nan_ascii.stl", ascii_stl(cube)}, {"nan.off", off_text(cube)},
           {"nan.ply", ply_text(cube)}}) {
    Result<TriangleMesh> t = read_mesh(write(name, bytes));
    if (t.ok()) {
      const Status s = check_usable(analyze_mesh(*t));
      ASSERT_FALSE(s.ok()) << name;
      EXPECT_EQ(s.error().code, ErrorCode::kInvalidMesh) << name;
    } else {
      EXPECT_TRUE(t.error().code == ErrorCode::kFormat || t.error().code == ErrorCode::kInvalidMesh) << name;
    }
  }

  // Binary PLY with a NaN float: read, then refused by check_usable.
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float coords[9] = {0, 0, 0, 1, 0, 0, std::numeric_limits<float>::quiet_NaN(), 1, 0};
  ply.append(reinterpret_cast<const char*>(coords), sizeof coords);
  ply.push_back(3);
  const std::int32_t idx[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(idx), sizeof idx);
  m = read_mesh(write("nan_bin.ply", ply));
  ASSERT_TRUE(m.ok()) << m.error().message;
  const MeshReport r = analyze_mesh(*m);
  EXPECT_TRUE(r.has_nan);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "NaN")) << s.error().message;
}

TEST_F(MeshFiles, PrepareModelOrientsAndScales) {
  const fs::path p = write("inward.obj", obj_text(inside_out(unit_cube())));
  ScaleRequest req;
  req.height_mm = 50;
  req.up = Axis::kZ;
  Result<PreparedModel> pm = prepare_model(p, req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_TRUE(pm->flipped);
  EXPECT_EQ(pm->up, Axis::kZ);
  EXPECT_DOUBLE_EQ(pm->scale, 50.0);
  EXPECT_EQ(pm->input_report.signed_volume, -1.0);
  const MeshReport r = analyze_mesh(pm->mesh);
  EXPECT_NEAR(r.signed_volume, 125000.0, 1e-6);
  EXPECT_NEAR(r.bbox.sizes().z(), 50.0, 1e-12);

  // Faults: the reason names the fault.
  TriangleMesh open = unit_cube();
  open.triangles.pop_back();
  RepairOptions refuse;
  refuse.mode = RepairMode::kNone;  // test_repair.cpp: the default repairs it
  pm = prepare_model(write("open.obj", obj_text(open)), req, refuse);
  ASSERT_FALSE(pm.ok());
  EXPECT_EQ(pm.error().code, ErrorCode::kInvalidMesh);
  EXPECT_TRUE(contains(pm.error().message, "open mesh")) << pm.error().message;

  ScaleRequest bad;
  pm = prepare_model(p, bad);
  ASSERT_FALSE(pm.ok());
  EXPECT_EQ(pm.error().code, ErrorCode::kInvalidArgument);
  pm = prepare_model(dir_ / "missing.stl", req);
  ASSERT_FALSE(pm.ok());
  EXPECT_EQ(pm.error().code, ErrorCode::kIo);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(MeshFiles, PrepareModelRepairsASelfIntersectingSpike) {
  const TriangleMesh spiked = test::make_spiked_sphere();
  const fs::path p = write("spike.obj", obj_text(spiked));
  const std::string before = slurp(p);
  ScaleRequest req;
  req.height_mm = 100;
  Result<PreparedModel> pm = prepare_model(p, req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_TRUE(pm->input_report.self_intersections_checked);
  EXPECT_GT(pm->input_report.self_intersecting_pairs, 0u);
  EXPECT_EQ(pm->repaired_self_intersections, pm->input_report.self_intersecting_pairs);
  // The examples are the file's triangles: each pair holds one of the spike's (vertex 0).
  ASSERT_FALSE(pm->input_report.self_intersection_examples.empty());
  for (const auto& t : pm->input_report.self_intersection_examples) {
    const auto has_vertex_0 = [&](int tri) {
      const auto& v = spiked.triangles[static_cast<std::size_t>(tri)];
      return v[0] == 0 || v[1] == 0 || v[2] == 0;
    };
    EXPECT_TRUE(has_vertex_0(t[0]) || has_vertex_0(t[1])) << t[0] << " " << t[1];
  }
  // The repaired mesh: a closed, manifold, outward solid without self-intersections, the sphere
  // without its spike (the unspiked icosphere's volume within 1 %).
  const MeshReport r = self_intersection_report(pm->mesh);
  EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented() && r.outward());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  EXPECT_TRUE(r.self_intersections_checked);
  EXPECT_EQ(r.self_intersecting_pairs, 0u);
  const double sphere = analyze_mesh(test::make_ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10), 3)).signed_volume;
  EXPECT_NEAR(r.signed_volume / std::pow(pm->scale, 3), sphere, 0.01 * sphere);
  EXPECT_TRUE(slurp(p) == before) << "the input was modified";

  // A clean mesh is left as it is.
  pm = prepare_model(write("sphere.obj", obj_text(test::make_ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10), 3))), req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_TRUE(pm->input_report.self_intersections_checked);
  EXPECT_EQ(pm->input_report.self_intersecting_pairs, 0u);
  EXPECT_EQ(pm->repaired_self_intersections, 0u);
  EXPECT_EQ(pm->mesh.triangles.size(), 1280u);
}

TEST_F(MeshFiles, PrepareModelRefusesWhatTheRepairLeavesWithRepairNone) {
  // CGAL 5.5's self-intersection repair works on small patches of a fine mesh: it leaves a cube's
  // corner through its bottom and two crossing boxes as they were. With --repair none that is
  // the end (the reason names the fault and a place); auto goes on (test_repair.cpp: the boxes'
  // union; below: the pierced cube's alpha wrap).
  ScaleRequest req;
  req.height_mm = 100;
  RepairOptions none;
  none.mode = RepairMode::kNone;
  for (const auto& [name, mesh] : std::vector<std::pair<std::string, TriangleMesh>>{
           {"pierced.obj", test::make_pierced_cube()}, {"boxes.obj", test::make_overlapping_boxes()}}) {
    SCOPED_TRACE(name);
    const fs::path p = write(name, obj_text(mesh));
    const std::string before = slurp(p);
    const MeshReport input = self_intersection_report(*read_mesh(p));
    ASSERT_GT(input.self_intersecting_pairs, 0u);
    Result<PreparedModel> pm = prepare_model(p, req, none);
    ASSERT_FALSE(pm.ok());
    EXPECT_EQ(pm.error().code, ErrorCode::kInvalidMesh);
    const std::string& msg = pm.error().message;
    EXPECT_TRUE(contains(msg, fmt::format("{}: self-intersections: {} triangle pairs (e.g. triangles {} and {} at (", name,
                                          input.self_intersecting_pairs, input.self_intersection_examples[0][0],
                                          input.self_intersection_examples[0][1])))
        << msg;
    EXPECT_TRUE(contains(msg, "CGAL's repair left")) << msg;
    EXPECT_TRUE(contains(msg, "repair it first")) << msg;
    EXPECT_FALSE(contains(msg, "\n")) << msg;
    EXPECT_TRUE(slurp(p) == before) << "the input was modified";
  }
  // auto: the pierced cube, which no patch repair fixes, is wrapped (it cannot cross itself then).
  Result<PreparedModel> pm = prepare_model(write("pierced.obj", obj_text(test::make_pierced_cube())), req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  EXPECT_TRUE(pm->repair.wrapped);
  const MeshReport wrapped = self_intersection_report(pm->mesh);
  EXPECT_TRUE(wrapped.self_intersections_checked);
  EXPECT_EQ(wrapped.self_intersecting_pairs, 0u);
  EXPECT_TRUE(check_usable(wrapped).ok());
}

// ---- The shared meshes (facts from meshes/INDEX.md) --------------------------------------

struct SharedMesh {
  const char* file;
  std::size_t triangles, open_edges, nonmanifold_edges, nonmanifold_vertices, components;
  double volume;
  Eigen::Vector3d size;
  const char* refusal;  // nullptr: usable; else a part of the reason
  int self_intersections;  // triangle pairs (measured); -1: not checked (open or non-manifold)
};

const SharedMesh kShared[] = {
    {"armadillo.obj", 29170, 0, 0, 0, 1, 0.06832, {0.8376, 0.9979, 0.7528}, nullptr, 0},
    {"bunny.obj", 6598, 0, 0, 0, 1, 0.7493, {1.552, 1.536, 1.196}, nullptr, 0},
    {"cow.obj", 5804, 0, 0, 1, 1, 53.57, {10.44, 6.397, 3.403}, "1 non-manifold vertex", -1},
    {"fandisk.obj", 12946, 0, 0, 0, 1, 20.24, {4.828, 5.245, 2.68}, nullptr, 0},
    {"homer.obj", 12000, 0, 0, 0, 1, 0.02124, {0.4733, 0.8404, 0.2731}, nullptr, 0},
    {"horse.ply", 96966, 0, 0, 0, 1, -0.0002634, {0.08401, 0.1833, 0.1528}, nullptr, 4},
    {"kitten.obj", 37128, 0, 0, 0, 1, 9.766e+04, {60.08, 92.11, 54.61}, nullptr, 0},
    {"max-planck.obj", 10540, 0, 0, 0, 1, 5.721e+06, {192.7, 340.1, 244.2}, nullptr, 0},
    {"nefertiti.obj", 70000, 0, 0, 0, 1, 1.155e+07, {238.7, 494.7, 362.6}, nullptr, 0},
    {"spot.obj", 5856, 0, 0, 0, 1, 0.7183, {0.9431, 1.69, 1.718}, nullptr, 0},
    {"stanford-bunny_original.obj", 69451, 223, 0, 0, 1, 0.0007701, {0.1557, 0.1543, 0.1207},
     "open mesh: 223 open edges", -1},
    {"teapot_closed.stl", 26928, 0, 0, 0, 1, 0.687, {1.822, 1.189, 0.9379}, nullptr, 0},
    // INDEX.md says 4 components: that counts patches joined through shared vertices. Through
    // shared edges (our definition, OBJ read as-is) there are 19; see TeapotNewellComponents.
    {"teapot_newell.obj", 6320, 1036, 0, 38, 19, 25.77, {6.434, 3.15, 4}, "open mesh: 1036 open edges", -1},
};

void PrintTo(const SharedMesh& m, std::ostream* os) { *os << m.file; }

class MeshShared : public ::testing::TestWithParam<SharedMesh> {};

TEST_P(MeshShared, MatchesIndex) {
  const SharedMesh& e = GetParam();
  const fs::path path = fs::path(ZOMEFAB_SHARED_DIR) / "meshes" / e.file;
  Result<TriangleMesh> m = read_mesh(path);
  ASSERT_TRUE(m.ok()) << m.error().message;
  MeshReport r = analyze_mesh(*m);
  check_self_intersections(*m, r);
  EXPECT_EQ(r.self_intersections_checked, e.self_intersections >= 0);
  EXPECT_EQ(static_cast<int>(r.self_intersecting_pairs), std::max(e.self_intersections, 0));
  EXPECT_EQ(r.triangles, e.triangles);
  EXPECT_EQ(r.open_edges, e.open_edges);
  EXPECT_EQ(r.nonmanifold_edges, e.nonmanifold_edges);
  EXPECT_EQ(r.nonmanifold_vertices, e.nonmanifold_vertices);
  EXPECT_EQ(r.components, e.components);
  EXPECT_FALSE(r.has_nan);
  EXPECT_NEAR(r.signed_volume, e.volume, 1e-3 * std::abs(e.volume));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.bbox.sizes()[k], e.size[k], 1e-3 * e.size[k]) << "axis " << k;
  const Status s = check_usable(r);
  if (e.refusal == nullptr) {
    EXPECT_TRUE(s.ok()) << s.error().message;
    EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented());
    EXPECT_TRUE(contains(format_report(r), "usable: yes\n"));
    // Prepared: outward, 100 mm tall.
    ScaleRequest req;
    req.height_mm = 100;
    Result<PreparedModel> pm = prepare_model(path, req);
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    EXPECT_EQ(pm->flipped, e.volume < 0);
    EXPECT_EQ(static_cast<int>(pm->repaired_self_intersections), e.self_intersections);
    const MeshReport pr = self_intersection_report(pm->mesh);
    EXPECT_TRUE(pr.closed() && pr.manifold() && pr.consistently_oriented());
    EXPECT_TRUE(pr.self_intersections_checked);
    EXPECT_EQ(pr.self_intersecting_pairs, 0u);
    EXPECT_GT(pr.signed_volume, 0);
    EXPECT_NEAR(pr.bbox.sizes().y(), 100.0, 1e-9);
    EXPECT_EQ(pr.unreferenced_vertices, 0u);
  } else {
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidMesh);
    EXPECT_TRUE(contains(s.error().message, e.refusal)) << s.error().message;
    EXPECT_FALSE(contains(s.error().message, "\n"));
  }
}

std::string shared_name(const ::testing::TestParamInfo<SharedMesh>& info) {
  std::string name = info.param.file;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(MeshIndex, MeshShared, ::testing::ValuesIn(kShared), shared_name);

TEST(MeshSharedExtra, StanfordBunnyHasUnreferencedVertices) {
  Result<TriangleMesh> m = read_mesh(fs::path(ZOMEFAB_SHARED_DIR) / "meshes" / "stanford-bunny_original.obj");
  ASSERT_TRUE(m.ok()) << m.error().message;
  const MeshReport r = analyze_mesh(*m);
  EXPECT_GT(r.unreferenced_vertices, 0u);
  EXPECT_EQ(r.vertices + r.unreferenced_vertices, m->vertices.size());
}

// Components through shared vertices (the definition INDEX.md used for teapot_newell.obj).
std::size_t vertex_connected_components(const TriangleMesh& m) {
  std::vector<int> parent(m.vertices.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : m.triangles)
    for (int k = 1; k < 3; ++k) parent[find(t[k])] = find(t[0]);
  std::vector<char> root(m.vertices.size(), 0);
  std::size_t n = 0;
  for (const auto& t : m.triangles)
    if (!root[find(t[0])]) {
      root[find(t[0])] = 1;
      ++n;
    }
  return n;
}

// The four pairs found when the horse was built at 400 mm (the pieces missed the input by 1.7 mm
// there): all with triangle 70686, where the surface folds through itself.
TEST(MeshSharedExtra, HorseSelfIntersectionsAreRepairedLocally) {
  const fs::path path = fs::path(ZOMEFAB_SHARED_DIR) / "meshes" / "horse.ply";
  ScaleRequest req;
  req.height_mm = 400;
  Result<PreparedModel> pm = prepare_model(path, req);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  const MeshReport& in = pm->input_report;
  EXPECT_EQ(in.self_intersecting_pairs, 4u);
  const std::vector<std::array<int, 2>> pairs = {{70670, 70686}, {70686, 71143}, {70686, 71145}, {70686, 71399}};
  EXPECT_EQ(in.self_intersection_examples, pairs);
  ASSERT_EQ(in.self_intersection_points.size(), 4u);
  for (const Eigen::Vector3d& p : in.self_intersection_points)  // file units; in mm near (37, -148, 64)
    EXPECT_LT((pm->scale * p - Eigen::Vector3d(37.3, -148.4, 63.9)).norm(), 1.0) << (pm->scale * p).transpose();
  EXPECT_EQ(pm->repaired_self_intersections, 4u);

  const MeshReport r = self_intersection_report(pm->mesh);
  EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented() && r.outward());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.self_intersecting_pairs, 0u);
  // Local: the repaired surface and the input (scaled) are within 1 mm of each other, vertices
  // both ways (measured 0.47 mm, at the fold).
  Result<TriangleMesh> file = read_mesh(path);
  ASSERT_TRUE(file.ok());
  const TriangleMesh input = scaled(*file, pm->scale);
  const SurfaceDistance to_input(input), to_repaired(pm->mesh);
  double worst = 0;
  for (const auto& v : pm->mesh.vertices) worst = std::max(worst, to_input.unsigned_distance(v));
  for (const auto& v : input.vertices) worst = std::max(worst, to_repaired.unsigned_distance(v));
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(worst, 0.0);  // it did change something
}

TEST(MeshSharedExtra, TeapotNewellComponents) {
  Result<TriangleMesh> m = read_mesh(fs::path(ZOMEFAB_SHARED_DIR) / "meshes" / "teapot_newell.obj");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->vertices.size(), 3644u);  // not merged
  EXPECT_EQ(vertex_connected_components(*m), 4u);
  EXPECT_EQ(analyze_mesh(*m).components, 19u);
}

TEST(MeshSharedExtra, CowReasonNamesThePinchedVertex) {
  Result<TriangleMesh> m = read_mesh(fs::path(ZOMEFAB_SHARED_DIR) / "meshes" / "cow.obj");
  ASSERT_TRUE(m.ok()) << m.error().message;
  const MeshReport r = analyze_mesh(*m);
  ASSERT_EQ(r.nonmanifold_vertex_examples.size(), 1u);
  const Status s = check_usable(r);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "e.g. vertex " + std::to_string(r.nonmanifold_vertex_examples[0])))
      << s.error().message;
}

// The same triangles in any order, with any vertex numbering and any starting corner, give one
// canonical mesh (what makes a repaired model's build repeatable).
TEST(MeshOrder, CanonicalOrderIgnoresHowTheMeshWasNumbered) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {3, 2, 1}, 2);
  TriangleMesh shuffled;
  std::vector<int> perm(m.vertices.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::reverse(perm.begin(), perm.end());
  std::rotate(perm.begin(), perm.begin() + 7, perm.end());
  shuffled.vertices.resize(m.vertices.size());
  for (std::size_t v = 0; v < perm.size(); ++v) shuffled.vertices[static_cast<std::size_t>(perm[v])] = m.vertices[v];
  shuffled.vertices.push_back({9, 9, 9});  // unreferenced: dropped
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[(f * 7) % m.triangles.size()];  // 7 is prime to 320 triangles
    std::array<int, 3> u{perm[static_cast<std::size_t>(t[0])], perm[static_cast<std::size_t>(t[1])], perm[static_cast<std::size_t>(t[2])]};
    std::rotate(u.begin(), u.begin() + static_cast<long>(f % 3), u.end());
    shuffled.triangles.push_back(u);
  }
  ASSERT_EQ(m.triangles.size(), 320u);
  const TriangleMesh a = in_canonical_order(m), b = in_canonical_order(shuffled);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.vertices.size(), m.vertices.size());
  EXPECT_NEAR(analyze_mesh(b).signed_volume, analyze_mesh(m).signed_volume, 1e-12);  // orientation kept
  EXPECT_NE(m.triangles, a.triangles);  // the generator's order is not already canonical
}

TEST(MeshOrder, NumberedByTrianglesFollowsFirstUse) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}, {0, 0, 1}};
  m.triangles = {{4, 2, 1}, {0, 1, 2}};
  const TriangleMesh n = numbered_by_triangles(m);
  ASSERT_EQ(n.vertices.size(), 4u);
  EXPECT_EQ(n.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {3, 2, 1}}));
  EXPECT_EQ(n.vertices[0], m.vertices[4]);
  EXPECT_EQ(n.vertices[3], m.vertices[0]);
}

}  // namespace
}  // namespace zomefab
