// SDF segmentation: a generated dumbbell (thick-thin-thick surface of revolution) splits at
// its neck; invariants (every face labelled, segments edge-connected, areas add up, order by
// area, deterministic) on generated shapes, on the decimated path and on the shared models.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/segmentation.hpp"

namespace zomefab {
namespace {

// ---- Generated shapes --------------------------------------------------------------------

// A closed surface of revolution about z: rings at the given (radius, z) profile points plus
// a pole below the first ring and one above the last, wound outward.
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& rings, double z_bottom, double z_top, int sectors) {
  TriangleMesh m;
  for (const auto& rz : rings) {
    for (int j = 0; j < sectors; ++j) {
      const double phi = 2 * M_PI * j / sectors;
      m.vertices.emplace_back(rz.x() * std::cos(phi), rz.x() * std::sin(phi), rz.y());
    }
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, z_bottom);
  const int top = bottom + 1;
  m.vertices.emplace_back(0, 0, z_top);
  const int nr = static_cast<int>(rings.size());
  auto at = [&](int i, int j) { return i * sectors + (j % sectors); };
  for (int i = 0; i + 1 < nr; ++i) {
    for (int j = 0; j < sectors; ++j) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  for (int j = 0; j < sectors; ++j) {
    m.triangles.push_back({bottom, at(0, j + 1), at(0, j)});
    m.triangles.push_back({top, at(nr - 1, j), at(nr - 1, j + 1)});
  }
  return m;
}

// Two balls of radius 1 centred at z = -2 and z = +2, joined by a neck of radius 0.25
// (from z = -1.03 to 1.03). Poles at z = -3 and z = 3. About 15k triangles.
constexpr double kNeck = 0.25;
TriangleMesh dumbbell() {
  const double R = 1.0, step = 0.05;
  const double tj = std::asin(kNeck / R);
  std::vector<Eigen::Vector2d> rings;
  auto arc = [&](double centre, double from, double to, bool include_end) {
    const int k = static_cast<int>(std::ceil(R * (to - from) / step));
    for (int i = 1; i <= (include_end ? k : k - 1); ++i) {
      const double t = from + (to - from) * i / k;
      rings.emplace_back(R * std::sin(t), centre - R * std::cos(t));
    }
  };
  arc(-2, 0, M_PI - tj, true);  // left ball: from its bottom pole to the neck
  const double z0 = -2 + R * std::cos(tj), z1 = 2 - R * std::cos(tj);
  const int kn = static_cast<int>(std::ceil((z1 - z0) / step));
  for (int i = 1; i < kn; ++i) rings.emplace_back(kNeck, z0 + (z1 - z0) * i / kn);
  rings.emplace_back(kNeck, z1);
  arc(2, tj, M_PI, false);  // right ball: from the neck to its top pole (excluded)
  return revolve(rings, -3, 3, 48);
}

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

Eigen::Vector3d centroid(const TriangleMesh& m, std::size_t f) {
  const auto& t = m.triangles[f];
  return (m.vertices[static_cast<std::size_t>(t[0])] + m.vertices[static_cast<std::size_t>(t[1])] +
          m.vertices[static_cast<std::size_t>(t[2])]) /
         3.0;
}

double area(const TriangleMesh& m, std::size_t f) {
  const auto& t = m.triangles[f];
  const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
  return 0.5 * (m.vertices[static_cast<std::size_t>(t[1])] - a).cross(m.vertices[static_cast<std::size_t>(t[2])] - a).norm();
}

std::size_t nearest_face(const TriangleMesh& m, const Eigen::Vector3d& p) {
  std::size_t best = 0;
  for (std::size_t f = 1; f < m.triangles.size(); ++f)
    if ((centroid(m, f) - p).squaredNorm() < (centroid(m, best) - p).squaredNorm()) best = f;
  return best;
}

// Every face labelled in range, every segment non-empty and edge-connected, areas per
// segment equal to the sum of their triangles and decreasing, sdf per triangle.
void expect_valid(const TriangleMesh& m, const Segmentation& s) {
  const std::size_t n = m.triangles.size();
  ASSERT_EQ(s.face_segment.size(), n);
  ASSERT_EQ(s.sdf.size(), n);
  ASSERT_GE(s.count, 1);
  ASSERT_EQ(s.area.size(), static_cast<std::size_t>(s.count));
  std::vector<double> sum(static_cast<std::size_t>(s.count), 0.0);
  std::vector<std::size_t> faces_of(static_cast<std::size_t>(s.count), 0);
  double total = 0;
  for (std::size_t f = 0; f < n; ++f) {
    const int id = s.face_segment[f];
    ASSERT_GE(id, 0);
    ASSERT_LT(id, s.count);
    sum[static_cast<std::size_t>(id)] += area(m, f);
    ++faces_of[static_cast<std::size_t>(id)];
    total += area(m, f);
  }
  double area_total = 0;
  for (int i = 0; i < s.count; ++i) {
    const auto u = static_cast<std::size_t>(i);
    EXPECT_GT(faces_of[u], 0u) << "segment " << i << " is empty";
    EXPECT_NEAR(s.area[u], sum[u], 1e-9 * total) << "segment " << i;
    if (i > 0) EXPECT_GE(s.area[u - 1], s.area[u]) << "segments not ordered by area";
    area_total += s.area[u];
  }
  EXPECT_NEAR(area_total, total, 1e-9 * total);

  // Edge adjacency, built here independently, then one flood fill per segment.
  std::map<std::pair<int, int>, std::vector<std::size_t>> edge_faces;
  for (std::size_t f = 0; f < n; ++f) {
    const auto& t = m.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  }
  std::vector<std::vector<std::size_t>> neighbours(n);
  for (const auto& [e, fs] : edge_faces)
    for (std::size_t f : fs)
      for (std::size_t g : fs)
        if (f != g) neighbours[f].push_back(g);
  std::vector<char> seen(n, 0);
  std::vector<int> patches(static_cast<std::size_t>(s.count), 0);
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (seen[seed]) continue;
    ++patches[static_cast<std::size_t>(s.face_segment[seed])];
    std::vector<std::size_t> stack{seed};
    seen[seed] = 1;
    while (!stack.empty()) {
      const std::size_t f = stack.back();
      stack.pop_back();
      for (std::size_t g : neighbours[f]) {
        if (seen[g] || s.face_segment[g] != s.face_segment[f]) continue;
        seen[g] = 1;
        stack.push_back(g);
      }
    }
  }
  for (int i = 0; i < s.count; ++i)
    EXPECT_EQ(patches[static_cast<std::size_t>(i)], 1) << "segment " << i << " is not one edge-connected patch";
}

// ---- Dumbbell ----------------------------------------------------------------------------

void expect_neck_separate(const TriangleMesh& m, const Segmentation& s) {
  const int neck = s.face_segment[nearest_face(m, {kNeck, 0, 0})];
  const int low = s.face_segment[nearest_face(m, {0, 0, -3})];
  const int high = s.face_segment[nearest_face(m, {0, 0, 3})];
  EXPECT_GE(s.count, 2);
  EXPECT_NE(neck, low);
  EXPECT_NE(neck, high);
  EXPECT_NE(low, high);
  // The neck's segment stays out of the balls, and the balls' segments stay off the neck.
  double neck_reach = 0, ball_reach = 10;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const double z = std::abs(centroid(m, f).z());
    if (s.face_segment[f] == neck) neck_reach = std::max(neck_reach, z);
    if (s.face_segment[f] == low || s.face_segment[f] == high) ball_reach = std::min(ball_reach, z);
  }
  EXPECT_LT(neck_reach, 1.6) << "the neck's segment reaches into a ball";
  EXPECT_GT(ball_reach, 0.5) << "a ball's segment reaches the neck's middle";
}

TEST(SegmentationDumbbell, GeneratedMeshIsClosedAndOutward) {
  const TriangleMesh m = dumbbell();
  const MeshReport r = analyze_mesh(m);
  EXPECT_TRUE(check_usable(r).ok());
  EXPECT_TRUE(r.outward());
  EXPECT_EQ(r.components, 1u);
  EXPECT_GT(m.triangles.size(), 10000u);
  EXPECT_LT(m.triangles.size(), 20000u);  // below the default max_faces: segmented as it is
}

TEST(SegmentationDumbbell, NeckIsItsOwnSegment) {
  const TriangleMesh m = dumbbell();
  auto s = segment_by_sdf(m);
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_valid(m, *s);
  expect_neck_separate(m, *s);
  // Raw SDF: about the neck's diameter on the neck, about a ball's diameter at the poles.
  EXPECT_NEAR(s->sdf[nearest_face(m, {kNeck, 0, 0})], 2 * kNeck, 0.15);
  const double pole = s->sdf[nearest_face(m, {0, 0, -3})];  // a 120° cone sees chords shorter than 2
  EXPECT_GT(pole, 1.2);
  EXPECT_LT(pole, 2.05);
}

TEST(SegmentationDumbbell, SameResultTwice) {
  const TriangleMesh m = dumbbell();
  auto a = segment_by_sdf(m);
  auto b = segment_by_sdf(m);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->count, b->count);
  EXPECT_EQ(a->face_segment, b->face_segment);
  EXPECT_EQ(a->area, b->area);
  EXPECT_EQ(a->sdf, b->sdf);
}

TEST(SegmentationDumbbell, DecimatedPathGivesTheSameSplit) {
  const TriangleMesh m = dumbbell();
  SegmentationOptions o;
  // Forces decimation + label transfer. CGAL's GMM + graph cut weigh faces, not area, and
  // its outcome on this dumbbell depends on the resolution (measured on the decimated copy:
  // 3000 and 12000 faces give balls + neck, 8000 splits the balls further but keeps the neck
  // apart, 5000 joins the neck to the balls' inner halves, 2000 gives one segment).
  o.max_faces = 3000;
  auto a = segment_by_sdf(m, o);
  ASSERT_TRUE(a.ok()) << a.error().message;
  expect_valid(m, *a);
  expect_neck_separate(m, *a);
  auto b = segment_by_sdf(m, o);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->face_segment, b->face_segment);
  EXPECT_EQ(a->sdf, b->sdf);
}

TEST(SegmentationDumbbell, NoMergingKeepsEveryPatchConnected) {
  const TriangleMesh m = dumbbell();
  SegmentationOptions o;
  o.max_faces = 3000;
  o.min_area_fraction = 0;
  auto s = segment_by_sdf(m, o);
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_valid(m, *s);
}

// ---- Small and bad inputs ----------------------------------------------------------------

TEST(SegmentationSmall, BoxAndTetrahedron) {
  TriangleMesh box;
  add_box(box, {0, 0, 0}, {1, 2, 3});
  auto s = segment_by_sdf(box);
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_valid(box, *s);

  TriangleMesh tet;  // 4 faces, fewer than the 5 clusters asked for
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  auto t = segment_by_sdf(tet);
  ASSERT_TRUE(t.ok()) << t.error().message;
  expect_valid(tet, *t);
}

TEST(SegmentationSmall, TwoSeparateBodies) {
  TriangleMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_box(m, {3, 0, 0}, {1, 1, 1});
  auto s = segment_by_sdf(m);
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_valid(m, *s);
  EXPECT_GE(s->count, 2);
  EXPECT_NE(s->face_segment.front(), s->face_segment.back());
}

TEST(SegmentationSmall, BadOptionsAndMeshes) {
  TriangleMesh box;
  add_box(box, {0, 0, 0}, {1, 1, 1});
  SegmentationOptions o;
  o.clusters = 0;
  EXPECT_EQ(segment_by_sdf(box, o).error().code, ErrorCode::kInvalidArgument);
  o = {};
  o.rays = 0;
  EXPECT_EQ(segment_by_sdf(box, o).error().code, ErrorCode::kInvalidArgument);
  o = {};
  o.cone_angle = 0;
  EXPECT_EQ(segment_by_sdf(box, o).error().code, ErrorCode::kInvalidArgument);
  o = {};
  o.smoothing = std::nan("");
  EXPECT_EQ(segment_by_sdf(box, o).error().code, ErrorCode::kInvalidArgument);

  EXPECT_EQ(segment_by_sdf(TriangleMesh{}).error().code, ErrorCode::kInvalidMesh);
  TriangleMesh bad = box;
  bad.triangles.push_back({0, 1, 99});
  EXPECT_EQ(segment_by_sdf(bad).error().code, ErrorCode::kInvalidMesh);
  TriangleMesh fin = box;  // a third triangle on edge 0-2
  fin.vertices.emplace_back(-1, -1, -1);
  fin.triangles.push_back({0, 2, 8});
  EXPECT_EQ(segment_by_sdf(fin).error().code, ErrorCode::kInvalidMesh);
}

// ---- Shared models -----------------------------------------------------------------------

struct SharedModel {
  const char* file;
  int min_segments;
};

class SegmentationShared : public ::testing::TestWithParam<SharedModel> {};

TEST_P(SegmentationShared, ValidAndDeterministic) {
  const SharedModel& model = GetParam();
  const std::filesystem::path path = std::filesystem::path(ZOMEFAB_SHARED_DIR) / "meshes" / model.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " not found: the shared meshes are missing";
  auto read = read_mesh(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const MeshReport report = analyze_mesh(*read);
  ASSERT_TRUE(check_usable(report).ok());
  const TriangleMesh m = oriented_outward(std::move(*read), report);

  const auto start = std::chrono::steady_clock::now();
  auto s = segment_by_sdf(m);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(s.ok()) << s.error().message;
  expect_valid(m, *s);
  EXPECT_GE(s->count, model.min_segments);
  double total = 0;
  for (double a : s->area) total += a;
  std::string areas;
  for (int i = 0; i < std::min(s->count, 8); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, " %.1f%%", 100 * s->area[static_cast<std::size_t>(i)] / total);
    areas += buf;
  }
  std::printf("[ segments ] %s: %zu triangles, %d segments in %.2f s; largest:%s\n", model.file, m.triangles.size(),
              s->count, seconds, areas.c_str());
  RecordProperty("segments", s->count);
  RecordProperty("milliseconds", static_cast<int>(seconds * 1000));
  // No time limit (a 60 s one failed under AddressSanitizer: horse 72 s, nefertiti 67 s):
  // timing is for the benchmarks; the figure is in the log.

  auto again = segment_by_sdf(m);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->face_segment, s->face_segment) << "not deterministic";
}

// Armadillo: arms, legs, ears, tail and the body are expected apart.
INSTANTIATE_TEST_SUITE_P(Segmentation, SegmentationShared,
                         ::testing::Values(SharedModel{"armadillo.obj", 5}, SharedModel{"bunny.obj", 1},
                                           SharedModel{"fandisk.obj", 1}, SharedModel{"homer.obj", 3},
                                           SharedModel{"horse.ply", 3}, SharedModel{"kitten.obj", 1},
                                           SharedModel{"max-planck.obj", 1}, SharedModel{"nefertiti.obj", 1},
                                           SharedModel{"spot.obj", 1}, SharedModel{"teapot_closed.stl", 1}),
                         [](const ::testing::TestParamInfo<SharedModel>& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace zomefab
