#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <set>

#include "shapes.hpp"
#include "zomefab/partition.hpp"
#include "zomefab/printer.hpp"

using namespace zomefab;

namespace {
// Landing points at the six extremes of an ellipsoid (as if six balls had a peg there).
std::vector<PegLanding> six_landings(const Eigen::Vector3d& r) {
  std::vector<PegLanding> out;
  for (int a = 0; a < 3; ++a)
    for (double s : {1.0, -1.0}) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      p[a] = s * r[a];
      out.push_back({static_cast<int>(out.size()), 0, p, p.normalized(), 50});
    }
  return out;
}

Eigen::Vector3d centroid(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[static_cast<std::size_t>(tri[0])] + m.vertices[static_cast<std::size_t>(tri[1])] +
          m.vertices[static_cast<std::size_t>(tri[2])]) / 3;
}

std::size_t nearest_triangle(const TriangleMesh& m, const Eigen::Vector3d& p) {
  std::size_t best = 0;
  for (std::size_t t = 1; t < m.triangles.size(); ++t)
    if ((centroid(m, t) - p).squaredNorm() < (centroid(m, best) - p).squaredNorm()) best = t;
  return best;
}

// A landing at each vertex of a `levels` icosphere on the ellipsoid: those vertices are also
// vertices of any finer one, so the points lie on the surface (about 60 mm apart at level 2 on
// a 600 mm ellipsoid).
std::vector<PegLanding> spread_landings(const Eigen::Vector3d& r, int levels) {
  std::vector<PegLanding> out;
  const TriangleMesh coarse = test::make_ellipsoid({0, 0, 0}, r, levels);
  for (const auto& v : coarse.vertices) out.push_back({static_cast<int>(out.size()), 0, v, v.normalized(), 50});
  return out;
}

// The patch of triangles labelled `label`.
TriangleMesh patch_of(const TriangleMesh& m, const std::vector<int>& labels, int label) {
  TriangleMesh out;
  std::map<int, int> index;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (labels[t] != label) continue;
    std::array<int, 3> tri{};
    for (std::size_t c = 0; c < 3; ++c) {
      const int v = m.triangles[t][c];
      const auto [it, fresh] = index.emplace(v, static_cast<int>(out.vertices.size()));
      if (fresh) out.vertices.push_back(m.vertices[static_cast<std::size_t>(v)]);
      tri[c] = it->second;
    }
    out.triangles.push_back(tri);
  }
  return out;
}

// Edge-connected components of the triangles labelled `label`.
int component_count(const TriangleMesh& m, const std::vector<int>& labels, int label) {
  std::map<std::pair<int, int>, std::vector<int>> by_edge;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (labels[t] == label)
      for (std::size_t e = 0; e < 3; ++e)
        by_edge[std::minmax(m.triangles[t][e], m.triangles[t][(e + 1) % 3])].push_back(static_cast<int>(t));
  std::map<int, int> parent;
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (labels[t] == label) parent[static_cast<int>(t)] = static_cast<int>(t);
  for (const auto& [e, ts] : by_edge)
    for (std::size_t i = 1; i < ts.size(); ++i) parent[find(ts[i])] = find(ts[0]);
  std::set<int> roots;
  for (const auto& [t, p] : parent) roots.insert(find(t));
  return static_cast<int>(roots.size());
}

// Every hard constraint, re-checked independently of the partition's own bookkeeping.
void expect_all_constraints(const TriangleMesh& m, const SurfacePartition& p, const PartitionOptions& o) {
  ASSERT_EQ(p.triangle_label.size(), m.triangles.size());
  ASSERT_EQ(p.piece_info.size(), p.labels.size());
  std::optional<Printer> shrunk = o.printer;
  if (shrunk) shrunk->build_mm -= Eigen::Vector3d::Constant(2 * o.solid_growth_mm);
  for (int l = 0; l < p.pieces; ++l) {
    SCOPED_TRACE("piece " + std::to_string(l));
    EXPECT_EQ(component_count(m, p.triangle_label, l), 1);
    const std::size_t landing = nearest_triangle(m, p.labels[static_cast<std::size_t>(l)].point);
    EXPECT_EQ(p.piece_info[static_cast<std::size_t>(l)].landing_triangle, static_cast<int>(landing));
    EXPECT_EQ(p.triangle_label[landing], l);
    const TriangleMesh patch = patch_of(m, p.triangle_label, l);
    double area = 0;
    for (const auto& t : patch.triangles)
      area += 0.5 * (patch.vertices[static_cast<std::size_t>(t[1])] - patch.vertices[static_cast<std::size_t>(t[0])])
                        .cross(patch.vertices[static_cast<std::size_t>(t[2])] - patch.vertices[static_cast<std::size_t>(t[0])])
                        .norm();
    EXPECT_NEAR(p.piece_info[static_cast<std::size_t>(l)].area_mm2, area, 1e-6 * area);
    EXPECT_GE(area, o.min_piece_area_mm2);
    if (shrunk) {
      const PrintOrientation po = best_print_orientation(patch, *shrunk, o.orientation);
      EXPECT_TRUE(po.fits) << po.extent_mm.transpose();
      EXPECT_TRUE(p.piece_info[static_cast<std::size_t>(l)].fits);
      const Eigen::Vector3d room = shrunk->build_mm - Eigen::Vector3d(2, 2, 1) * o.orientation.margin_mm;
      EXPECT_TRUE((po.extent_mm.array() <= room.array()).all());
    }
  }
  EXPECT_TRUE(p.problems.empty()) << p.problems.size() << " problems, first: " << (p.problems.empty() ? "" : p.problems.front());
}
}  // namespace

TEST(Partition, EveryTriangleGetsAPieceAroundItsPeg) {
  const Eigen::Vector3d r(120, 100, 80);
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  PartitionOptions o;
  o.label_cost = 0;
  auto p = partition_surface(m, six_landings(r), o);
  ASSERT_TRUE(p) << p.error().message;
  ASSERT_EQ(p->triangle_label.size(), m.triangles.size());
  EXPECT_EQ(p->pieces, 6);
  // The triangle nearest each landing point belongs to that landing's piece.
  for (int l = 0; l < p->pieces; ++l) {
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      const Eigen::Vector3d c = (m.vertices[static_cast<std::size_t>(tri[0])] + m.vertices[static_cast<std::size_t>(tri[1])] +
                                 m.vertices[static_cast<std::size_t>(tri[2])]) / 3;
      const double d = (c - p->labels[static_cast<std::size_t>(l)].point).norm();
      if (d < bd) bd = d, best = t;
    }
    EXPECT_EQ(p->triangle_label[best], l);
  }
  EXPECT_GT(p->seam_length_mm, 0);
}

TEST(Partition, LabelCostMeansFewerPieces) {
  const Eigen::Vector3d r(120, 100, 80);
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  PartitionOptions cheap, dear;
  cheap.label_cost = 0;
  dear.label_cost = 1e6;
  auto a = partition_surface(m, six_landings(r), cheap);
  auto b = partition_surface(m, six_landings(r), dear);
  ASSERT_TRUE(a && b);
  EXPECT_LT(b->pieces, a->pieces);
  EXPECT_GE(b->pieces, 1);
}

// A second part of the model that holds no landing (teapot_newell's lid beside its body) is a
// problem that names it, not pieces without pegs.
TEST(Partition, ASeparatePartWithoutLandingsIsNamed) {
  const Eigen::Vector3d r(120, 100, 80);
  TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  test::append_mesh(m, test::make_box({200, -20, -10}, {260, 20, 30}));
  PartitionOptions o;
  o.label_cost = 0;
  auto p = partition_surface(m, six_landings(r), o);
  ASSERT_TRUE(p) << p.error().message;
  ASSERT_EQ(p->problems.size(), 1u) << p->problems[0];
  EXPECT_EQ(p->problems[0],
            "12 triangles lie on 1 separate part(s) of the model that no peg landing reaches (the largest 60 x 40 x 40 mm): the "
            "frame fills one part; build a separate part (a lid, a loose piece) from a file of its own, or join it to the rest");
  EXPECT_EQ(p->pieces, 6);
}

// The same loose box gets landings of its own (no ball), every triangle within the spacing of
// one; with them the partition has no problem and the box's pieces hang on those landings.
TEST(Partition, ALoosePartGetsLandingsOfItsOwn) {
  const Eigen::Vector3d r(120, 100, 80);
  TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  const auto body_triangles = static_cast<int>(m.triangles.size());
  test::append_mesh(m, test::make_fine_box({200, -20, -10}, {260, 20, 30}, 8));
  std::vector<PegLanding> frame_landings = six_landings(r);
  for (PegLanding& l : frame_landings) {  // named by triangle, as peg_landings names them
    double best = 1e300;
    for (int t = 0; t < body_triangles; ++t) {
      const double d = (centroid(m, static_cast<std::size_t>(t)) - l.point).norm();
      if (d < best) best = d, l.triangle = t;
    }
  }
  EXPECT_EQ(loose_part_landings(m, frame_landings, 1000).size(), 1u);
  const std::vector<PegLanding> loose = loose_part_landings(m, frame_landings, 30);
  ASSERT_GE(loose.size(), 2u);
  for (const PegLanding& l : loose) {
    EXPECT_EQ(l.ball, -1);
    EXPECT_GE(l.triangle, body_triangles);
  }
  for (std::size_t t = static_cast<std::size_t>(body_triangles); t < m.triangles.size(); ++t) {
    double nearest = 1e300;
    for (const PegLanding& l : loose) nearest = std::min(nearest, (centroid(m, t) - l.point).norm());
    EXPECT_LE(nearest, 30 + 1e-9);
  }
  EXPECT_EQ(loose_part_landings(m, frame_landings, 30).size(), loose.size());  // deterministic
  std::vector<PegLanding> all = frame_landings;
  all.insert(all.end(), loose.begin(), loose.end());
  PartitionOptions o;
  o.label_cost = 0;
  auto p = partition_surface(m, all, o);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_TRUE(p->problems.empty()) << p->problems.front();
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    EXPECT_EQ(p->labels[static_cast<std::size_t>(p->triangle_label[t])].ball < 0, static_cast<int>(t) >= body_triangles) << t;
}

TEST(Partition, NoLandingsIsAnError) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {50, 50, 50}, 2);
  auto p = partition_surface(m, {});
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, ErrorCode::kInvalidArgument);
}

TEST(Partition, RaycastHitNamesTheTriangleHit) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {100, 80, 60}, 3);
  const SurfaceRaycaster rays(m);
  for (const Eigen::Vector3d dir : {Eigen::Vector3d(1, 0.3, 0.2), Eigen::Vector3d(-0.2, -1, 0.5), Eigen::Vector3d(0.1, 0.2, -1)}) {
    const auto hit = rays.first_hit({0, 0, 0}, dir.normalized());
    ASSERT_TRUE(hit);
    ASSERT_GE(hit->triangle, 0);
    ASSERT_LT(hit->triangle, static_cast<int>(m.triangles.size()));
    // The hit point lies in that triangle: its three sub-triangles' areas add up to its own.
    const auto& t = m.triangles[static_cast<std::size_t>(hit->triangle)];
    const Eigen::Vector3d a = m.vertices[static_cast<std::size_t>(t[0])], b = m.vertices[static_cast<std::size_t>(t[1])],
                          c = m.vertices[static_cast<std::size_t>(t[2])], q = hit->point;
    const double whole = (b - a).cross(c - a).norm();
    const double parts = (b - q).cross(c - q).norm() + (c - q).cross(a - q).norm() + (a - q).cross(b - q).norm();
    EXPECT_NEAR(parts, whole, 1e-6 * whole);
  }
}

// Two boxes in one mesh, one behind the other along x: a ray from inside the first meets its
// far wall at x = 10; asked for the second box's triangles only, the same ray meets the second
// box's near wall at x = 20; asked for a range holding neither, nothing.
TEST(Partition, RaycastAmongSomeTrianglesSeesOnlyThose) {
  TriangleMesh m = test::make_box({0, 0, 0}, {10, 10, 10});
  const int first_end = static_cast<int>(m.triangles.size());
  const TriangleMesh b = test::make_box({20, 0, 0}, {30, 10, 10});
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const int all = static_cast<int>(m.triangles.size());
  const SurfaceRaycaster rays(m);
  const Eigen::Vector3d o(5, 4.3, 5.7), x(1, 0, 0);
  const auto near = rays.first_hit(o, x);
  ASSERT_TRUE(near);
  EXPECT_NEAR(near->point.x(), 10, 1e-12);
  EXPECT_LT(near->triangle, first_end);
  const auto own = rays.first_hit_among(o, x, 0, first_end);
  ASSERT_TRUE(own);
  EXPECT_EQ(own->triangle, near->triangle);
  const auto second = rays.first_hit_among(o, x, first_end, all);
  ASSERT_TRUE(second);
  EXPECT_NEAR(second->point.x(), 20, 1e-12);
  EXPECT_NEAR(second->t, 15, 1e-12);
  EXPECT_GE(second->triangle, first_end);
  EXPECT_NEAR(second->normal.x(), -1, 1e-12);  // the second box's outward normal there
  EXPECT_FALSE(rays.first_hit_among(o, x, 0, 0));
  EXPECT_FALSE(rays.first_hit_among(o, -x, first_end, all));  // behind the ray
}

TEST(Partition, ModelLargerThanThePrinterYieldsPiecesThatFit) {
  const Eigen::Vector3d r(300, 200, 150);  // 600 × 400 × 300 mm
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  const auto landings = spread_landings(r, 2);
  ASSERT_GT(landings.size(), 100u);
  for (const std::string spec : {"ultimaker3", "custom:120x120x120"}) {
    SCOPED_TRACE(spec);
    auto printer = parse_printer(spec);
    ASSERT_TRUE(printer);
    PartitionOptions o;
    o.printer = *printer;
    auto p = partition_surface(m, landings, o);
    ASSERT_TRUE(p) << p.error().message;
    EXPECT_GT(p->pieces, spec == "ultimaker3" ? 4 : 12);
    expect_all_constraints(m, *p, o);
  }
}

// Joining neighbours (join_pieces) leaves fewer, larger pieces that still meet every constraint.
TEST(Partition, JoiningNeighboursGivesFewerPiecesThatStillFit) {
  const Eigen::Vector3d r(300, 200, 150);
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  const auto landings = spread_landings(r, 2);
  PartitionOptions joined, apart;
  joined.printer = apart.printer = *parse_printer("ultimaker3");
  joined.join_pieces = true;
  auto a = partition_surface(m, landings, apart);
  auto b = partition_surface(m, landings, joined);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->joins, 0);
  EXPECT_GT(b->joins, 0);
  EXPECT_EQ(b->pieces, a->pieces - b->joins);
  EXPECT_LT(b->pieces, a->pieces);
  expect_all_constraints(m, *b, joined);
  double largest_a = 0, largest_b = 0;
  for (const auto& p : a->piece_info) largest_a = std::max(largest_a, p.area_mm2);
  for (const auto& p : b->piece_info) largest_b = std::max(largest_b, p.area_mm2);
  EXPECT_GE(largest_b, largest_a);
}

TEST(Partition, APieceThatNoPushTakesPastTheFrameIsSplit) {
  // A stand-in for the frame: it lets a piece off along w only when every point of its inner
  // face lies within 40° of w as seen from the centre (a piece wrapping farther round the
  // inside is held by it). Every piece must end so, where without it some wrap farther.
  const Eigen::Vector3d r(300, 200, 150);
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  const auto landings = spread_landings(r, 1);
  PartitionOptions o;
  o.printer = *parse_printer("custom:500x500x500");
  o.label_cost = 1e5;
  const double cos40 = std::cos(40 * 3.14159265358979 / 180);
  auto free = partition_surface(m, landings, o);
  ASSERT_TRUE(free) << free.error().message;
  std::atomic<int> calls{0};
  o.passes_frame = [&](const std::vector<Eigen::Vector3d>& inner, const Eigen::Vector3d& w) {
    ++calls;
    return std::all_of(inner.begin(), inner.end(), [&](const Eigen::Vector3d& q) { return q.normalized().dot(w) >= cos40; });
  };
  auto framed = partition_surface(m, landings, o);
  ASSERT_TRUE(framed) << framed.error().message;
  EXPECT_GT(calls.load(), 0);
  EXPECT_GT(framed->pieces, free->pieces);  // 20 -> 32 measured
  expect_all_constraints(m, *framed, o);
  // Pieces held by the stand-in along each of the directions tested (its mean normal and the 26
  // spread ones): many before, few after (the constraint loop splits between landings, and
  // cannot always split a piece so that both halves pass).
  const auto held = [&](const SurfacePartition& p) {
    int count = 0;
    for (int l = 0; l < p.pieces; ++l) {
      const TriangleMesh patch = patch_of(m, p.triangle_label, l);
      std::vector<Eigen::Vector3d> inner, dirs;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& t : patch.triangles) {
        const Eigen::Vector3d a = patch.vertices[static_cast<std::size_t>(t[0])], b = patch.vertices[static_cast<std::size_t>(t[1])],
                              c = patch.vertices[static_cast<std::size_t>(t[2])];
        const Eigen::Vector3d n = (b - a).cross(c - a);
        mean += 0.5 * n;
        inner.push_back((a + b + c) / 3 - o.solid_growth_mm * n.normalized());
      }
      dirs.push_back(mean.normalized());
      for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
          for (int z = -1; z <= 1; ++z)
            if (x || y || z) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
      count += std::none_of(dirs.begin(), dirs.end(), [&](const Eigen::Vector3d& w) {
        return std::all_of(inner.begin(), inner.end(), [&](const Eigen::Vector3d& q) { return q.normalized().dot(w) >= cos40 - 1e-9; });
      });
    }
    return count;
  };
  EXPECT_GE(held(*free), 10);  // 15 measured
  EXPECT_LE(held(*framed), 3);  // 3 measured
}

TEST(Partition, SameInputSameResult) {
  const Eigen::Vector3d r(300, 200, 150);
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 3);
  PartitionOptions o;
  o.printer = *parse_printer("custom:150x150x150");
  auto a = partition_surface(m, spread_landings(r, 2), o);
  auto b = partition_surface(m, spread_landings(r, 2), o);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->triangle_label, b->triangle_label);
  EXPECT_EQ(a->support_area_mm2, b->support_area_mm2);
}

TEST(Partition, LabelSplitInTwoByItsNeighboursEndsAsConnectedPieces) {
  // A pancake: a landing at the top centre is also the nearest to the bottom centre (20 mm
  // through the thickness), while the rim belongs to four rim landings. With each triangle
  // allowed only its nearest landing, the first cut gives the top landing two patches (and a
  // few corner triangles touching the rest at a vertex only).
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {100, 100, 10}, 4);
  std::vector<PegLanding> landings = {{0, 0, {0, 0, 10}, {0, 0, 1}, 50}};
  for (const Eigen::Vector3d p : {Eigen::Vector3d(100, 0, 0), Eigen::Vector3d(-100, 0, 0), Eigen::Vector3d(0, 100, 0),
                                  Eigen::Vector3d(0, -100, 0)})
    landings.push_back({static_cast<int>(landings.size()), 0, p, p.normalized(), 50});
  std::vector<int> nearest(m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    int best = 0;
    for (std::size_t l = 1; l < landings.size(); ++l)
      if ((landings[l].point - centroid(m, t)).norm() < (landings[static_cast<std::size_t>(best)].point - centroid(m, t)).norm())
        best = static_cast<int>(l);
    nearest[t] = best;
  }
  ASSERT_GE(component_count(m, nearest, 0), 2);  // the start really is split (top, bottom, corners)

  PartitionOptions o;
  o.candidates_per_triangle = 1;
  o.start_spacing_mm = 0;
  o.label_cost = 0;
  auto p = partition_surface(m, landings, o);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->pieces, 5);
  expect_all_constraints(m, *p, o);
  for (const auto& piece : p->piece_info) EXPECT_TRUE(piece.connected);
}

TEST(Partition, NoPieceBelowTheMinimumWhenItCanMerge) {
  // Six landings at the extremes and a cluster of four within 8 mm of the +x pole: cut by
  // nearest landing the cluster's pieces are far below the minimum.
  const Eigen::Vector3d r(100, 100, 100);
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, r, 4);
  auto landings = six_landings(r);
  for (const Eigen::Vector3d d : {Eigen::Vector3d(0, 8, 0), Eigen::Vector3d(0, -8, 0), Eigen::Vector3d(0, 0, 8), Eigen::Vector3d(0, 0, -8)}) {
    const Eigen::Vector3d p = (Eigen::Vector3d(100, 0, 0) + d).normalized() * 100;
    landings.push_back({static_cast<int>(landings.size()), 0, p, p.normalized(), 50});
  }
  for (bool with_printer : {false, true}) {
    SCOPED_TRACE(with_printer ? "ultimaker3" : "no printer");
    PartitionOptions o;
    o.start_spacing_mm = 0;
    o.label_cost = 0;
    o.min_piece_area_mm2 = 3000;
    if (with_printer) o.printer = *parse_printer("ultimaker3");
    PartitionOptions loose = o;
    loose.min_piece_area_mm2 = 0;
    auto unmerged = partition_surface(m, landings, loose);
    ASSERT_TRUE(unmerged);
    double smallest = 1e300;
    for (const auto& piece : unmerged->piece_info) smallest = std::min(smallest, piece.area_mm2);
    ASSERT_LT(smallest, o.min_piece_area_mm2);  // without the minimum there are small pieces

    auto p = partition_surface(m, landings, o);
    ASSERT_TRUE(p) << p.error().message;
    EXPECT_LT(p->pieces, unmerged->pieces);
    expect_all_constraints(m, *p, o);
  }
}

TEST(Partition, PieceThatCannotFitIsReported) {
  // One landing on a sphere twice the printer's size: nothing to split between.
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {150, 150, 150}, 3);
  PartitionOptions o;
  o.printer = *parse_printer("custom:120x120x120");
  auto p = partition_surface(m, {{0, 0, {150, 0, 0}, {1, 0, 0}, 50}}, o);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->pieces, 1);
  ASSERT_EQ(p->problems.size(), 1u);
  EXPECT_NE(p->problems.front().find("no orientation"), std::string::npos) << p->problems.front();
  EXPECT_FALSE(p->piece_info.front().fits);
}

TEST(Partition, PrinterWithoutRoomIsAnError) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {50, 50, 50}, 2);
  PartitionOptions o;
  o.printer = *parse_printer("custom:8x100x100");
  auto p = partition_surface(m, six_landings({50, 50, 50}), o);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, ErrorCode::kInvalidArgument);
}
