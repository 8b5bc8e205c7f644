// The sampled distance field (OpenVDB) and FreeRegion's fast path: the bounds contain the exact
// CGAL signed distance everywhere (generated box, icosphere, torus; random points inside, outside
// and near the surface), they are narrow, and FreeRegion answers the same with and without the
// field. The margin itself was chosen on the shared models (docs/design.md "Fast distance bounds").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "shapes.hpp"
#include "zomefab/distance_field.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab {
namespace {

// ---- Generated closed, outward meshes ------------------------------------------------------

// An icosphere of `radius` about `centre` (the shared generator, outward).
TriangleMesh make_icosphere(double radius, int levels, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  return test::make_ellipsoid(centre, Eigen::Vector3d::Constant(radius), levels);
}

// A torus about the z axis (not convex: its distance is not concave along a segment).
TriangleMesh make_torus(double big_r, double small_r, int nu, int nv) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, w = 2 * std::numbers::pi * j / nv;
      m.vertices.push_back({(big_r + small_r * std::cos(w)) * std::cos(u), (big_r + small_r * std::cos(w)) * std::sin(u), small_r * std::sin(w)});
    }
  auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  MeshReport r = analyze_mesh(m);
  return oriented_outward(std::move(m), r);
}

Eigen::AlignedBox3d box_of(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

// Random points: uniform in the box grown by `grow`, and near the surface (a random point of a
// random triangle moved up to `near` mm along a random direction).
std::vector<Eigen::Vector3d> sample_points(const TriangleMesh& m, int uniform, int near_surface, double grow, double near,
                                           unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  Eigen::AlignedBox3d b = box_of(m);
  b.extend(b.min() - Eigen::Vector3d::Constant(grow));
  b.extend(b.max() + Eigen::Vector3d::Constant(grow));
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < uniform; ++i)
    pts.push_back(b.min() + (b.sizes().array() * Eigen::Array3d(u01(rng), u01(rng), u01(rng))).matrix());
  std::uniform_int_distribution<std::size_t> tri(0, m.triangles.size() - 1);
  for (int i = 0; i < near_surface; ++i) {
    const auto& t = m.triangles[tri(rng)];
    double x = u01(rng), y = u01(rng);
    if (x + y > 1) x = 1 - x, y = 1 - y;
    const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d on = a + x * (m.vertices[static_cast<std::size_t>(t[1])] - a) + y * (m.vertices[static_cast<std::size_t>(t[2])] - a);
    const Eigen::Vector3d dir = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    pts.push_back(on + (2 * u01(rng) - 1) * near * dir);
  }
  return pts;
}

// Every bound contains the exact value; where the 8 voxels are stored the width is < 3 voxels;
// points far outside are never judged possibly inside.
void expect_bounds_contain_exact(const TriangleMesh& mesh, double voxel, unsigned seed) {
  auto field = DistanceField::build(mesh, voxel);
  ASSERT_TRUE(field.ok()) << field.error().message;
  EXPECT_EQ(field->voxel_mm(), voxel);
  const SurfaceDistance exact(mesh);
  const auto pts = sample_points(mesh, 3000, 3000, 4 * voxel + 5, 3 * voxel, seed);
  int inside = 0, outside = 0, narrow_checked = 0;
  double widest = 0;
  for (const auto& p : pts) {
    const double d = exact.signed_distance(p);
    const DistanceField::Bounds b = field->bounds(p);
    ASSERT_LE(b.lower, d + 1e-9) << "at " << p.transpose() << " exact " << d << " bounds [" << b.lower << ", " << b.upper << "]";
    ASSERT_GE(b.upper, d - 1e-9) << "at " << p.transpose() << " exact " << d << " bounds [" << b.lower << ", " << b.upper << "]";
    ASSERT_LE(b.lower, b.upper);
    (d > 0 ? inside : outside)++;
    // All 8 voxels around p are stored when p is inside or less than (band - sqrt 3) voxels out.
    if (d > -1.2 * voxel) {
      ++narrow_checked;
      widest = std::max(widest, b.upper - b.lower);
      EXPECT_LT(b.upper - b.lower, 3 * voxel) << "at " << p.transpose() << " exact " << d;
      EXPECT_NEAR(field->estimate(p), d, 0.87 * voxel + field->value_margin_mm());
    }
    if (d < -voxel) EXPECT_LT(b.upper, 0) << "at " << p.transpose();
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
  EXPECT_GT(narrow_checked, 2000);
  // Far away in every direction (and beyond the volume): outside, with finite bounds.
  for (const Eigen::Vector3d dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(1, 1, 1)}) {
    const Eigen::Vector3d p = box_of(mesh).center() + 1e4 * dir;
    const DistanceField::Bounds b = field->bounds(p);
    const double d = exact.signed_distance(p);
    EXPECT_LE(b.lower, d);
    EXPECT_GE(b.upper, d);
    EXPECT_LT(b.upper, 0);
    EXPECT_TRUE(std::isfinite(b.lower));
  }
  std::cout << "    voxel " << voxel << " mm: widest bound where stored " << widest << " mm, " << field->stored_voxels()
            << " voxels stored\n";
}

TEST(DistanceFieldBuild, RejectsABadVoxelSize) {
  const TriangleMesh box = test::make_cube(50);
  for (double v : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    auto f = DistanceField::build(box, v);
    ASSERT_FALSE(f.ok()) << v;
    EXPECT_EQ(f.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(f.error().message.find("voxel size"), std::string::npos) << f.error().message;
  }
}

TEST(DistanceFieldBuild, RefusesTooManyVoxelsAndSaysWhatFits) {
  const TriangleMesh box = test::make_cube(1000);
  auto f = DistanceField::build(box, 0.1);  // 1e10 voxels
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(f.error().message.find("use voxels of at least"), std::string::npos) << f.error().message;
  DistanceFieldOptions small;
  small.voxel_mm = 5;
  small.max_voxels = 1e6;
  EXPECT_FALSE(DistanceField::build(box, small).ok());  // 211^3 > 1e6
  small.voxel_mm = 12;
  EXPECT_TRUE(DistanceField::build(box, small).ok());   // 95^3 < 1e6
}

TEST(DistanceFieldBuild, RejectsAnEmptyMeshAndBadBand) {
  EXPECT_FALSE(DistanceField::build(TriangleMesh{}, 1.0).ok());
  DistanceFieldOptions o;
  o.exterior_band_voxels = 0.5;
  EXPECT_FALSE(DistanceField::build(test::make_cube(10), o).ok());
}

TEST(DistanceFieldBuild, MovesAndFillsTheWholeInside) {
  const TriangleMesh box = test::make_box({0, 0, 0}, {120, 80, 60});
  auto built = DistanceField::build(box, 1.0);
  ASSERT_TRUE(built.ok()) << built.error().message;
  DistanceField f = std::move(*built);
  DistanceField g = std::move(f);
  // The deepest point is 30 mm inside: stored, to float precision.
  const DistanceField::Voxel v = g.nearest_voxel({60, 40, 30});
  EXPECT_TRUE(v.stored);
  EXPECT_NEAR(v.value, 30 - (v.centre - Eigen::Vector3d(60, 40, 30)).cwiseAbs().z(), 1e-4);
  // A voxel centre: the bounds are the exact value widened by the margin only.
  EXPECT_NEAR(g.bounds(v.centre).lower, v.value - g.value_margin_mm(), 1e-6);
  EXPECT_NEAR(g.bounds(v.centre).upper, v.value + g.value_margin_mm(), 1e-6);
  // The interior is filled: about 120*80*60 voxels plus the band.
  EXPECT_GT(g.stored_voxels(), 120u * 80u * 60u);
  EXPECT_GT(g.memory_bytes(), 4u * 120u * 80u * 60u);
}

TEST(DistanceFieldBounds, BoxContainsTheExactDistance) {
  expect_bounds_contain_exact(test::make_box({-13.3, 2.7, 5.1}, {86.2, 61.9, 71.4}), 1.0, 1);
  expect_bounds_contain_exact(test::make_box({-13.3, 2.7, 5.1}, {86.2, 61.9, 71.4}), 0.73, 2);
}

TEST(DistanceFieldBounds, IcosphereContainsTheExactDistance) {
  expect_bounds_contain_exact(make_icosphere(40, 3, {3.3, -7.1, 0.4}), 1.0, 3);
  expect_bounds_contain_exact(make_icosphere(40, 3, {3.3, -7.1, 0.4}), 2.5, 4);
}

TEST(DistanceFieldBounds, TorusContainsTheExactDistance) {
  expect_bounds_contain_exact(make_torus(35, 12, 64, 32), 1.0, 5);
}

// ---- FreeRegion with and without the field ---------------------------------------------------

// Spheres: identical answers wherever the exact distance is not within 0.05 mm of the need.
void expect_same_spheres(const TriangleMesh& mesh, const SurfaceDistance& surface, const DistanceField& field, unsigned seed,
                         int n, double max_radius) {
  const FreeRegion exact(surface, FreeRegionSpec{});
  const FreeRegion fast(surface, FreeRegionSpec{}, &field);
  const double depth = FreeRegionSpec{}.depth_mm();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(0, max_radius);
  const auto centres = sample_points(mesh, n / 2, n / 2, 5, 20, seed);
  int yes = 0, no = 0, compared = 0;
  for (const auto& c : centres) {
    const double r = radius(rng);
    const double d = surface.signed_distance(c);
    if (std::abs(d - (r + depth)) < 0.05) continue;
    ++compared;
    const bool e = exact.holds_sphere(c, r);
    ASSERT_EQ(fast.holds_sphere(c, r), e) << "centre " << c.transpose() << " radius " << r << " distance " << d;
    (e ? yes : no)++;
  }
  EXPECT_GT(compared, n * 9 / 10);
  EXPECT_GT(yes, n / 20);
  EXPECT_GT(no, n / 10);
}

// The smallest exact signed distance along [a,b], sampled every 0.02 mm (within 0.01 mm).
double min_along(const SurfaceDistance& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.02)));
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) m = std::min(m, s.signed_distance(a + (b - a) * (static_cast<double>(i) / n)));
  return m;
}

// Capsules: identical answers; a difference is allowed only within the 0.05 mm slack of the
// exact bisection (checked by dense sampling when it happens, and near-threshold capsules are
// not generated on purpose: they are skipped when the two answers agree anyway).
void expect_same_capsules(const TriangleMesh& mesh, const SurfaceDistance& surface, const DistanceField& field, unsigned seed,
                          int n, double max_length, double max_radius) {
  const FreeRegion exact(surface, FreeRegionSpec{});
  const FreeRegion fast(surface, FreeRegionSpec{}, &field);
  const double depth = FreeRegionSpec{}.depth_mm();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(0, max_radius), length(0, max_length);
  std::normal_distribution<double> gauss(0, 1);
  const auto starts = sample_points(mesh, n / 2, n / 2, 0, 25, seed + 100);
  int yes = 0, no = 0, differ = 0;
  for (const auto& a : starts) {
    const double r = radius(rng);
    const Eigen::Vector3d b = a + length(rng) * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const bool e = exact.holds_capsule(a, b, r);
    const bool f = fast.holds_capsule(a, b, r);
    (e ? yes : no)++;
    if (e != f) {
      ++differ;
      EXPECT_NEAR(min_along(surface, a, b), r + depth, 0.05 + 0.01) << a.transpose() << " -> " << b.transpose() << " r " << r;
    }
  }
  EXPECT_GT(yes, n / 20);
  EXPECT_GT(no, n / 10);
  EXPECT_LE(differ, n / 500);
  std::cout << "    " << n << " capsules: " << yes << " inside, " << no << " not, " << differ << " within the slack\n";
}

// A mesh with its exact distance and its field.
struct Fixture {
  TriangleMesh mesh;
  SurfaceDistance surface;
  DistanceField field;
  Fixture(TriangleMesh m, double voxel)
      : mesh(std::move(m)), surface(mesh), field(std::move(DistanceField::build(mesh, voxel).value())) {}
};

TEST(DistanceFieldFreeRegion, SpheresMatchTheExactAnswers) {
  const Fixture box(test::make_box({0, 0, 0}, {90, 70, 50}), 1.0);
  expect_same_spheres(box.mesh, box.surface, box.field, 11, 4000, 12);
  const Fixture ball(make_icosphere(40, 3), 1.0);
  expect_same_spheres(ball.mesh, ball.surface, ball.field, 12, 4000, 12);
  const Fixture torus(make_torus(35, 14, 64, 32), 1.0);
  expect_same_spheres(torus.mesh, torus.surface, torus.field, 13, 4000, 6);
}

TEST(DistanceFieldFreeRegion, CapsulesMatchTheExactAnswers) {
  const Fixture box(test::make_box({0, 0, 0}, {90, 70, 50}), 1.0);
  expect_same_capsules(box.mesh, box.surface, box.field, 21, 3000, 60, 6);
  const Fixture ball(make_icosphere(40, 3), 1.0);
  expect_same_capsules(ball.mesh, ball.surface, ball.field, 22, 3000, 60, 6);
  const Fixture torus(make_torus(38, 20, 64, 32), 1.0);
  expect_same_capsules(torus.mesh, torus.surface, torus.field, 23, 3000, 30, 3);
  const Fixture coarse(make_torus(38, 20, 64, 32), 2.0);
  expect_same_capsules(coarse.mesh, coarse.surface, coarse.field, 24, 2000, 30, 3);
}

TEST(DistanceFieldFreeRegion, SpotCapsulesAndSpheresMatchTheExactAnswers) {
  const std::filesystem::path path = ZOMEFAB_SHARED_DIR "/meshes/spot.obj";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " not found: the shared meshes are missing";
  auto m = prepare_model(path, ScaleRequest{400.0, std::nullopt, Axis::kY});
  ASSERT_TRUE(m.ok()) << m.error().message;
  const Fixture spot(std::move(m->mesh), 2.0);  // 2 mm voxels: a quicker build, wider bounds
  expect_same_capsules(spot.mesh, spot.surface, spot.field, 31, 2000, 50, 3.21);
  expect_same_spheres(spot.mesh, spot.surface, spot.field, 32, 2000, 12);
}

TEST(DistanceFieldFreeRegion, WithoutAFieldIsTheExactVersion) {
  const TriangleMesh box = test::make_cube(100);
  const SurfaceDistance surface(box);
  FreeRegion region(surface, FreeRegionSpec{});
  EXPECT_EQ(region.field(), nullptr);
  EXPECT_TRUE(region.holds_sphere({50, 50, 50}, 45.4));
  EXPECT_FALSE(region.holds_sphere({50, 50, 50}, 45.6));
  auto field = DistanceField::build(box, 1.0);
  ASSERT_TRUE(field.ok());
  region.set_field(&*field);
  EXPECT_EQ(region.field(), &*field);
  EXPECT_TRUE(region.holds_sphere({50, 50, 50}, 45.4));
  EXPECT_FALSE(region.holds_sphere({50, 50, 50}, 45.6));
  EXPECT_TRUE(region.holds_capsule({10, 50, 50}, {90, 50, 50}, 5.4));
  EXPECT_FALSE(region.holds_capsule({10, 50, 50}, {90, 50, 50}, 5.6));
  region.set_field(nullptr);
  EXPECT_TRUE(region.holds_capsule({10, 50, 50}, {90, 50, 50}, 5.4));
}

}  // namespace
}  // namespace zomefab
