#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <numeric>

#include "shapes.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/printer.hpp"
#include "zomefab/seams.hpp"

using namespace zomefab;

namespace {

// A flat n x n grid of h mm squares in z = 0, each split along its anti-diagonal (from (i+1, j)
// to (i, j+1)), so no edge runs along the main diagonal. Triangles 2 (j n + i) and 2 (j n + i) + 1
// make square (i, j).
TriangleMesh flat_grid(int n, double h) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(i * h, j * h, 0);
  const auto v = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
      m.triangles.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

// Labels per square of the grid.
template <class F>
std::vector<int> square_labels(int n, F label_of) {
  std::vector<int> out;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) out.insert(out.end(), 2, label_of(i, j));
  return out;
}

double area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles)
    a += 0.5 * (m.vertices[static_cast<std::size_t>(t[1])] - m.vertices[static_cast<std::size_t>(t[0])])
                   .cross(m.vertices[static_cast<std::size_t>(t[2])] - m.vertices[static_cast<std::size_t>(t[0])])
                   .norm();
  return a;
}

double longest_edge(const TriangleMesh& m) {
  double l = 0;
  for (const auto& t : m.triangles)
    for (std::size_t e = 0; e < 3; ++e)
      l = std::max(l, (m.vertices[static_cast<std::size_t>(t[e])] - m.vertices[static_cast<std::size_t>(t[(e + 1) % 3])]).norm());
  return l;
}

}  // namespace

TEST(SeamTortuosity, StraightSeamOnAFlatGridIsOne) {
  const int n = 40;
  const TriangleMesh m = flat_grid(n, 2.5);
  auto t = measure_seam_tortuosity(m, square_labels(n, [](int i, int) { return i < 17 ? 0 : 1; }));
  ASSERT_TRUE(t) << t.error().message;
  ASSERT_EQ(t->seams.size(), 1u);
  EXPECT_FALSE(t->seams[0].closed);
  EXPECT_NEAR(t->seams[0].length_mm, n * 2.5, 1e-9);
  EXPECT_NEAR(t->seams[0].tortuosity, 1.0, 1e-12);
  EXPECT_NEAR(t->median, 1.0, 1e-12);
  EXPECT_NEAR(t->max, 1.0, 1e-12);
  EXPECT_EQ(t->seams[0].label_a, 0);
  EXPECT_EQ(t->seams[0].label_b, 1);
}

TEST(SeamTortuosity, StaircaseIsSqrtTwo) {
  // Squares below the diagonal against those on and above it: a staircase of 2 mm steps from
  // (h, 0) to (n h, (n - 1) h), 2 (n - 1) h long, whose smoothing (sigma 5 mm) is the diagonal,
  // (n - 1) h sqrt 2.
  const int n = 100;
  const double h = 2;
  const TriangleMesh m = flat_grid(n, h);
  auto t = measure_seam_tortuosity(m, square_labels(n, [](int i, int j) { return i > j ? 1 : 0; }));
  ASSERT_TRUE(t) << t.error().message;
  ASSERT_EQ(t->seams.size(), 1u);
  EXPECT_NEAR(t->seams[0].length_mm, 2 * (n - 1) * h, 1e-9);
  EXPECT_NEAR(t->seams[0].tortuosity, std::numbers::sqrt2, 2e-3);
  // Steps of 20 mm, longer than the smoothing: some of the teeth stay in the smoothed copy,
  // so less than sqrt 2, more than 1.
  auto coarse = measure_seam_tortuosity(m, square_labels(n, [](int i, int j) { return i / 10 > j / 10 ? 1 : 0; }));
  ASSERT_TRUE(coarse);
  EXPECT_GT(coarse->max, 1.1);
  EXPECT_LT(coarse->max, std::numbers::sqrt2);
}

TEST(SeamTortuosity, CircleShrinksByTheGaussianFactor) {
  // A closed circle of radius R smoothed by a Gaussian of sigma along it shrinks to
  // R exp(-sigma^2 / 2 R^2).
  for (const double r : {20.0, 50.0}) {
    std::vector<Eigen::Vector3d> circle;
    for (int k = 0; k < 720; ++k) {
      const double a = 2 * std::numbers::pi * k / 720;
      circle.emplace_back(r * std::cos(a), r * std::sin(a), 0);
    }
    EXPECT_NEAR(polyline_tortuosity(circle, true), std::exp(25 / (2 * r * r)), 2e-4) << r;
  }
  EXPECT_EQ(polyline_tortuosity({{0, 0, 0}, {1, 0, 0}}, false), 1.0);
}

TEST(SeamTortuosity, ThreeLabelsMakeThreeSeamsEndingAtTheJunction) {
  const int n = 20;
  const TriangleMesh m = flat_grid(n, 3);
  auto t = measure_seam_tortuosity(m, square_labels(n, [](int i, int j) { return j >= 10 ? 2 : (i < 10 ? 0 : 1); }));
  ASSERT_TRUE(t);
  ASSERT_EQ(t->seams.size(), 3u);
  for (const SeamCurve& c : t->seams) {
    EXPECT_NEAR(c.tortuosity, 1.0, 1e-12);
    EXPECT_NEAR(c.length_mm, 30.0, 1e-9);
  }
  EXPECT_NEAR(t->total_length_mm, 90.0, 1e-9);
  // A closed loop: one square in the middle of another label.
  auto loop = measure_seam_tortuosity(m, square_labels(n, [](int i, int j) { return i >= 5 && i < 15 && j >= 5 && j < 15; }));
  ASSERT_TRUE(loop);
  ASSERT_EQ(loop->seams.size(), 1u);
  EXPECT_TRUE(loop->seams[0].closed);
  EXPECT_NEAR(loop->seams[0].length_mm, 120.0, 1e-9);
  EXPECT_GT(loop->seams[0].tortuosity, 1.0);  // corners are rounded off
}

TEST(SeamTortuosity, BadInputIsAnError) {
  const TriangleMesh m = flat_grid(4, 1);
  EXPECT_FALSE(measure_seam_tortuosity(m, {0, 1}));
  SeamTortuosityOptions o;
  o.sigma_mm = 0;
  EXPECT_FALSE(measure_seam_tortuosity(m, std::vector<int>(m.triangles.size(), 0), o));
}

TEST(RefineLongEdges, KeepsTheSurfaceExactly) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {120, 90, 60}, 2);  // edges of ~20-40 mm
  ASSERT_GT(longest_edge(m), 20);
  auto r = refine_long_edges(m, 5);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_LE(longest_edge(r->mesh), 5.0);
  EXPECT_GT(r->mesh.triangles.size(), 10 * m.triangles.size());
  // The old vertices are kept in place; every new one lies on the old surface.
  const SurfaceDistance old_surface(m);
  for (std::size_t v = 0; v < r->mesh.vertices.size(); ++v) {
    if (v < m.vertices.size()) {
      ASSERT_EQ(r->mesh.vertices[v], m.vertices[v]);
    }
    ASSERT_LT(old_surface.unsigned_distance(r->mesh.vertices[v]), 1e-9) << v;
  }
  // Every new triangle lies in its parent: same area in total, per parent, and closed.
  EXPECT_NEAR(area(r->mesh), area(m), 1e-9 * area(m));
  std::vector<double> by_parent(m.triangles.size(), 0);
  for (std::size_t t = 0; t < r->mesh.triangles.size(); ++t) {
    TriangleMesh one;
    for (int v : r->mesh.triangles[t]) one.vertices.push_back(r->mesh.vertices[static_cast<std::size_t>(v)]);
    one.triangles = {{0, 1, 2}};
    by_parent[static_cast<std::size_t>(r->parent[t])] += area(one);
    const Eigen::Vector3d c = (one.vertices[0] + one.vertices[1] + one.vertices[2]) / 3;
    TriangleMesh parent;
    for (int v : m.triangles[static_cast<std::size_t>(r->parent[t])]) parent.vertices.push_back(m.vertices[static_cast<std::size_t>(v)]);
    parent.triangles = {{0, 1, 2}};
    // The centroid lies in the parent's plane and inside it (the sub-areas add up).
    const Eigen::Vector3d &a = parent.vertices[0], &b = parent.vertices[1], &cc = parent.vertices[2];
    const double whole = (b - a).cross(cc - a).norm();
    const double parts = (b - c).cross(cc - c).norm() + (cc - c).cross(a - c).norm() + (a - c).cross(b - c).norm();
    ASSERT_NEAR(parts, whole, 1e-9 * whole) << t;
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    TriangleMesh one = m;
    one.triangles = {m.triangles[t]};
    EXPECT_NEAR(by_parent[t], area(one), 1e-9 * area(one));
  }
  const MeshReport rep = analyze_mesh(r->mesh);
  EXPECT_TRUE(rep.closed() && rep.manifold() && rep.consistently_oriented());
  EXPECT_NEAR(rep.signed_volume, analyze_mesh(m).signed_volume, 1e-9 * rep.signed_volume);
  EXPECT_EQ(rep.degenerate_triangles, 0u);
}

TEST(RefineLongEdges, FineMeshComesBackUnchanged) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {60, 50, 40}, 4);
  const double longest = longest_edge(m);
  auto r = refine_long_edges(m, longest * 1.0001);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->split_edges, 0u);
  EXPECT_EQ(r->mesh.vertices, m.vertices);
  EXPECT_EQ(r->mesh.triangles, m.triangles);
  // Just below the longest: only the few longest edges are split.
  auto few = refine_long_edges(m, longest * 0.98);
  ASSERT_TRUE(few);
  EXPECT_GT(few->split_edges, 0u);
  EXPECT_LT(few->mesh.triangles.size(), m.triangles.size() * 12 / 10);
  EXPECT_FALSE(refine_long_edges(m, 0));
}

TEST(RefineLongEdges, SameInputSameOutput) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {120, 90, 60}, 2);
  auto a = refine_long_edges(m, 7), b = refine_long_edges(m, 7);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->mesh.vertices, b->mesh.vertices);
  EXPECT_EQ(a->mesh.triangles, b->mesh.triangles);
  EXPECT_EQ(a->parent, b->parent);
}

TEST(SmoothSeams, StraightensAStaircaseOnAFlatGrid) {
  // Steps of one 3 mm square: the seam vertices slide in the plane toward the diagonal.
  const int n = 40;
  TriangleMesh m = flat_grid(n, 3);
  const auto labels = square_labels(n, [](int i, int j) { return i > j ? 1 : 0; });
  const double before = measure_seam_tortuosity(m, labels)->max;
  ASSERT_GT(before, 1.4);
  auto s = smooth_seams(m, labels, {});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_GT(s->moved_vertices, 60u);
  const double after = measure_seam_tortuosity(m, labels)->max;
  EXPECT_LT(after, 1.1);
  for (const auto& v : m.vertices) EXPECT_EQ(v.z(), 0.0);  // on the plane
  EXPECT_LE(s->largest_deviation_mm, 1e-9);
  for (const auto& t : m.triangles) {  // no triangle flipped
    const Eigen::Vector3d n3 = (m.vertices[static_cast<std::size_t>(t[1])] - m.vertices[static_cast<std::size_t>(t[0])])
                                   .cross(m.vertices[static_cast<std::size_t>(t[2])] - m.vertices[static_cast<std::size_t>(t[0])]);
    EXPECT_GT(n3.z(), 0);
  }
  // Vertices of fixed triangles and junctions stay.
  TriangleMesh held = flat_grid(n, 3);
  std::vector<int> all(held.triangles.size());
  std::iota(all.begin(), all.end(), 0);
  auto none = smooth_seams(held, labels, all);
  ASSERT_TRUE(none);
  EXPECT_EQ(none->moved_vertices, 0u);
  EXPECT_EQ(held.vertices, flat_grid(n, 3).vertices);
}

TEST(SmoothSeams, OnACurvedSurfaceStaysWithinTheDeviation) {
  const TriangleMesh sphere = test::make_ellipsoid({0, 0, 0}, {100, 100, 100}, 4);  // edges ~8 mm
  TriangleMesh m = sphere;
  // A wavy band: label by the sign of z - 10 sin(3 atan2(y, x)) at the centroids.
  std::vector<int> labels;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d c = (m.vertices[static_cast<std::size_t>(t[0])] + m.vertices[static_cast<std::size_t>(t[1])] +
                               m.vertices[static_cast<std::size_t>(t[2])]) / 3;
    labels.push_back(c.z() > 10 * std::sin(3 * std::atan2(c.y(), c.x())) ? 1 : 0);
  }
  const double before = measure_seam_tortuosity(m, labels)->length_weighted_mean;
  SeamSmoothingOptions o;
  auto s = smooth_seams(m, labels, {}, o);
  ASSERT_TRUE(s);
  EXPECT_GT(s->moved_vertices, 20u);
  EXPECT_LE(s->largest_deviation_mm, o.max_deviation_mm);
  const SurfaceDistance old_surface(sphere);
  for (const auto& v : m.vertices) EXPECT_LT(old_surface.unsigned_distance(v), 1e-6);
  EXPECT_LT(measure_seam_tortuosity(m, labels)->length_weighted_mean, before);
  EXPECT_FALSE(smooth_seams(m, {0}, {}));
}

TEST(PartitionWithSmoothSeams, PiecesMeetTheConstraintsAndSeamsGetStraighter) {
  const Eigen::Vector3d r(150, 100, 75);
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);  // edges of ~8 mm, like spot's
  std::vector<PegLanding> landings;
  for (const auto& v : test::make_ellipsoid({0, 0, 0}, r, 1).vertices) landings.push_back({static_cast<int>(landings.size()), 0, v, v.normalized(), 50});
  PartitionOptions po;
  po.printer = *parse_printer("ultimaker3");
  SeamOptions coarse;
  coarse.max_edge_mm = 0;
  coarse.smoothing.rounds = 0;
  auto a = partition_with_smooth_seams(m, landings, po, coarse);
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->mesh.triangles, m.triangles);
  auto b = partition_with_smooth_seams(m, landings, po, SeamOptions{});
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_TRUE(b->partition.problems.empty());
  EXPECT_GT(b->mesh.triangles.size(), 3 * m.triangles.size());
  EXPECT_GT(a->tortuosity.length_weighted_mean, 1.03) << b->tortuosity.length_weighted_mean;  // teeth of the 8 mm triangles
  EXPECT_LT(b->tortuosity.length_weighted_mean, 1.03) << a->tortuosity.length_weighted_mean << " " << a->tortuosity.max << " " << b->tortuosity.max;
  EXPECT_LT(b->tortuosity.max, a->tortuosity.max);
  EXPECT_NEAR(b->partition.seam_length_mm, b->tortuosity.total_length_mm, 1e-9);
  // Every piece still fits the shrunk printer and holds its landing triangle.
  Printer shrunk = *po.printer;
  shrunk.build_mm -= Eigen::Vector3d::Constant(2 * po.solid_growth_mm);
  for (std::size_t i = 0; i < b->partition.labels.size(); ++i) {
    TriangleMesh patch;
    std::map<int, int> index;
    for (std::size_t t = 0; t < b->mesh.triangles.size(); ++t) {
      if (b->partition.triangle_label[t] != static_cast<int>(i)) continue;
      std::array<int, 3> tri{};
      for (std::size_t k = 0; k < 3; ++k) {
        const int v = b->mesh.triangles[t][k];
        const auto [it, fresh] = index.emplace(v, static_cast<int>(patch.vertices.size()));
        if (fresh) patch.vertices.push_back(b->mesh.vertices[static_cast<std::size_t>(v)]);
        tri[k] = it->second;
      }
      patch.triangles.push_back(tri);
    }
    EXPECT_TRUE(best_print_orientation(patch, shrunk, po.orientation).fits) << i;
    EXPECT_EQ(b->partition.triangle_label[static_cast<std::size_t>(b->partition.labels[i].triangle)], static_cast<int>(i));
  }
  SeamOptions negative;
  negative.max_edge_mm = -1;
  auto bad = partition_with_smooth_seams(m, landings, po, negative);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
  // Same input, same output.
  auto c = partition_with_smooth_seams(m, landings, po, SeamOptions{});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->mesh.vertices, b->mesh.vertices);
  EXPECT_EQ(c->partition.triangle_label, b->partition.triangle_label);
}

TEST(RefineLongEdges, SharedModelsAt400mm) {
  // The default 5 mm: spot's 11 mm edges are cut in four, the fine models barely change
  // (counts as measured in docs/design.md).
  struct Case {
    const char* file;
    std::size_t triangles_at_5mm;
  };
  for (const Case& c : {Case{"spot.obj", 78116}, Case{"armadillo.obj", 33948}, Case{"nefertiti.obj", 80450}}) {
    SCOPED_TRACE(c.file);
    ScaleRequest req;
    req.height_mm = 400;
    auto pm = prepare_model(std::filesystem::path(ZOMEFAB_SHARED_DIR) / "meshes" / c.file, req);
    ASSERT_TRUE(pm) << pm.error().message;
    auto r = refine_long_edges(pm->mesh, 5);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->mesh.triangles.size(), c.triangles_at_5mm);
    EXPECT_LE(longest_edge(r->mesh), 5.0);
    const MeshReport rep = analyze_mesh(r->mesh);
    EXPECT_TRUE(rep.closed() && rep.manifold() && rep.consistently_oriented());
    EXPECT_NEAR(rep.signed_volume, analyze_mesh(pm->mesh).signed_volume, 1e-9 * rep.signed_volume);
  }
  // Armadillo's longest edge is 6.3 mm: at 6.5 mm it comes back as it was.
  ScaleRequest req;
  req.height_mm = 400;
  auto armadillo = prepare_model(std::filesystem::path(ZOMEFAB_SHARED_DIR) / "meshes" / "armadillo.obj", req);
  ASSERT_TRUE(armadillo);
  auto same = refine_long_edges(armadillo->mesh, 6.5);
  ASSERT_TRUE(same);
  EXPECT_EQ(same->mesh.triangles, armadillo->mesh.triangles);
  EXPECT_EQ(same->mesh.vertices, armadillo->mesh.vertices);
}

TEST(RemoveSeamTeeth, RelabelsOneTriangleTeethAndKeepsFixedOnes) {
  // A straight seam at x = 30 on a grid of 3 mm squares, with one tooth: the lower triangle of
  // square (10, 5) (right of the seam) labelled 0. It has two neighbours of label 1 and one of
  // label 0 (its left edge, on the seam): it goes back to 1 and the seam is straight again.
  const int n = 20;
  const TriangleMesh m = flat_grid(n, 3);
  const auto straight = square_labels(n, [](int i, int) { return i < 10 ? 0 : 1; });
  std::vector<int> labels = straight;
  const int tooth = 2 * (5 * n + 10);
  labels[static_cast<std::size_t>(tooth)] = 0;
  const double toothed = measure_seam_tortuosity(m, labels)->total_length_mm;
  EXPECT_NEAR(toothed, 60 - 3 + 3 + 3 * std::numbers::sqrt2, 1e-9);  // its left edge leaves the seam, the other two join
  auto moved = remove_seam_teeth(m, labels, {});
  ASSERT_TRUE(moved);
  EXPECT_EQ(*moved, 1u);
  EXPECT_EQ(labels, straight);
  // The same tooth as a landing triangle stays.
  labels[static_cast<std::size_t>(tooth)] = 0;
  auto kept = remove_seam_teeth(m, labels, {tooth});
  ASSERT_TRUE(kept);
  EXPECT_EQ(*kept, 0u);
  EXPECT_EQ(labels[static_cast<std::size_t>(tooth)], 0);
  std::vector<int> too_few{0, 1};
  EXPECT_FALSE(remove_seam_teeth(m, too_few, {}));
}

TEST(SmoothSeams, KeepsAPieceAboveTheMinimumArea) {
  // A 30 mm square piece inside another: the flow rounds its corners off and so shrinks it,
  // unless that would take it below the minimum area.
  const int n = 20;
  const auto labels = square_labels(n, [](int i, int j) { return i >= 5 && i < 15 && j >= 5 && j < 15 ? 1 : 0; });
  const auto area_of = [&](const TriangleMesh& m, int l) {
    double a = 0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      if (labels[t] != l) continue;
      TriangleMesh one = m;
      one.triangles = {m.triangles[t]};
      a += area(one);
    }
    return a;
  };
  TriangleMesh free = flat_grid(n, 3);
  ASSERT_TRUE(smooth_seams(free, labels, {}));
  EXPECT_LT(area_of(free, 1), 900 - 1);
  TriangleMesh held = flat_grid(n, 3);
  SeamSmoothingOptions o;
  o.min_label_area_mm2 = 895;
  auto s = smooth_seams(held, labels, {}, o);
  ASSERT_TRUE(s);
  EXPECT_GT(s->moved_vertices, 0u);
  EXPECT_GE(area_of(held, 1), 895 - 1e-9);
  // The teeth removal likewise: a tooth of the square's is not taken below the minimum.
  std::vector<int> toothed = labels;
  toothed[static_cast<std::size_t>(2 * (5 * n + 15))] = 1;  // lower triangle right of the square, on its bottom row
  std::vector<int> copy = toothed;
  // Free: the tooth and the two corners of the square cut by the triangulation's anti-diagonal
  // (the lower triangle of square (5, 5), the upper of (14, 14)) go.
  ASSERT_EQ(*remove_seam_teeth(flat_grid(n, 3), copy, {}), 3u);
  copy = toothed;
  ASSERT_EQ(*remove_seam_teeth(flat_grid(n, 3), copy, {}, 900 + 4.5), 0u);
  EXPECT_EQ(copy, toothed);
}
