// Cutting the shell into pieces (src/shell/cut_pieces.cpp): generated shapes split by planes,
// with exact expectations on volumes, closedness, the kerf and the outer surface.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>

#include "shapes.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/pieces.hpp"
#include "zomefab/connect.hpp"

namespace zomefab {
namespace {

Eigen::Vector3d centroid(const TriangleMesh& m, std::size_t f) {
  const auto& t = m.triangles[f];
  return (m.vertices[static_cast<std::size_t>(t[0])] + m.vertices[static_cast<std::size_t>(t[1])] + m.vertices[static_cast<std::size_t>(t[2])]) / 3;
}

// Labels by octant-like sectors: the sign of x (2 labels) or of x and y (4 labels).
std::vector<int> sector_labels(const TriangleMesh& m, bool four) {
  std::vector<int> l(m.triangles.size());
  for (std::size_t f = 0; f < l.size(); ++f) {
    const Eigen::Vector3d c = centroid(m, f);
    l[f] = (c.x() > 0 ? 1 : 0) + (four && c.y() > 0 ? 2 : 0);
  }
  return l;
}

// A 2.5 mm shell at 0.5 mm voxels with a 0.2 mm kerf: the cut the sector and slab tests use.
PieceCutOptions thin_shell_options() {
  PieceCutOptions o;
  o.thickness_mm = 2.5;
  o.voxel_mm = 0.5;
  o.kerf_mm = 0.2;
  return o;
}

// A box with every face cut into squares of about `step` (shared corners merged): closed,
// outward, fine enough that labels by triangle centroid follow a plane.
TriangleMesh make_grid_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double step) {
  TriangleMesh m;
  std::map<std::array<long, 3>, int> index;
  const auto vertex = [&](const Eigen::Vector3d& p) {
    const std::array<long, 3> key{std::lround(p.x() * 1000), std::lround(p.y() * 1000), std::lround(p.z() * 1000)};
    const auto [it, fresh] = index.emplace(key, static_cast<int>(m.vertices.size()));
    if (fresh) m.vertices.push_back(p);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = std::max(1, static_cast<int>(std::lround((hi[u] - lo[u]) / step)));
      const int nv = std::max(1, static_cast<int>(std::lround((hi[v] - lo[v]) / step)));
      const auto at = [&](int i, int j) {
        Eigen::Vector3d p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = lo[u] + (hi[u] - lo[u]) * i / nu;
        p[v] = lo[v] + (hi[v] - lo[v]) * j / nv;
        return vertex(p);
      };
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side) {
            m.triangles.push_back({a, b, c});
            m.triangles.push_back({a, c, d});
          } else {
            m.triangles.push_back({a, c, b});
            m.triangles.push_back({a, d, c});
          }
        }
    }
  return m;
}

void expect_solid(const CutPiece& p) {
  const MeshReport r = analyze_mesh(p.mesh);
  EXPECT_TRUE(r.closed()) << r.open_edges << " open edges";
  EXPECT_TRUE(r.manifold()) << r.nonmanifold_edges << " non-manifold edges, " << r.nonmanifold_vertices << " vertices";
  EXPECT_TRUE(r.consistently_oriented());
  EXPECT_GT(r.signed_volume, 0);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(p.closed_manifold);
}

TEST(Pieces, EllipsoidInFourPiecesAddsUpToTheShell) {
  const Eigen::Vector3d radii(60, 50, 40);
  const TriangleMesh m = test::make_ellipsoid({0.3, 0.2, 0.1}, radii, 5);
  const PieceCutOptions o = thin_shell_options();
  auto cut = cut_pieces(m, sector_labels(m, true), 4, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 4u);
  double sum = 0;
  for (const CutPiece& p : cut->pieces) {
    expect_solid(p);
    sum += p.volume_mm3;
  }
  // Shell of an ellipsoid: V(a,b,c) - V(a-t, b-t, c-t) is close (not exact: the offset of an
  // ellipsoid is not an ellipsoid) to the meshed shell; the meshed one is the reference.
  const double pi = std::acos(-1.0);
  const double approx = 4.0 / 3 * pi * (radii.prod() - (radii.array() - 2.5).prod());
  EXPECT_NEAR(cut->shell_volume_mm3, approx, 0.02 * approx);
  // The kerf removes a slab of kerf x the cut's area: two planes through the thickness, each a
  // ring of about perimeter x t.
  const double kerf_loss = 0.2 * 2.5 * (2 * pi * std::sqrt((60.0 * 60 + 40.0 * 40) / 2) + 2 * pi * std::sqrt((50.0 * 50 + 40.0 * 40) / 2));
  // The rest: marching cubes rounds the cut's edges where it meets the outer and inner surfaces
  // (about 0.3 mm³ per mm of seam at 0.5 mm voxels), and the gap widens below the surface (up to
  // ~1.75 kerf, cut_pieces.cpp): 0.72 % here; the validator's bound is 1 %.
  EXPECT_NEAR(sum + kerf_loss, cut->shell_volume_mm3, 0.01 * cut->shell_volume_mm3);
  EXPECT_LT(sum + kerf_loss, cut->shell_volume_mm3);
  // Away from the seams, within a voxel; input points on a seam are half a kerf (or, below a
  // rounded edge of the cut, a little more) from either piece by design.
  EXPECT_LE(cut->outer_hausdorff_mm, o.voxel_mm);
  EXPECT_GT(cut->seam_hausdorff_mm, o.kerf_mm / 2);
  EXPECT_LE(cut->seam_hausdorff_mm, o.voxel_mm + o.kerf_mm);
}

TEST(Pieces, AJoinedCutTakesTheBandFromTheCacheAndGivesTheSamePieces) {
  // Four sectors, then sectors 0 and 1 joined (the build's joining of interlocked pieces): the
  // second cut with the first's band gives what a cut of its own gives; another voxel is not
  // taken from the cache.
  const TriangleMesh m = test::make_ellipsoid({0.3, 0.2, 0.1}, {40, 35, 30}, 4);
  const PieceCutOptions o = thin_shell_options();
  const std::vector<int> four = sector_labels(m, true);
  std::vector<int> three = four;
  for (int& l : three) l = l == 0 ? 0 : l - 1;  // 0 and 1 as one, 2 -> 1, 3 -> 2
  CutBandCache cache;
  auto first = cut_pieces(m, four, 4, o, &cache);
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_FALSE(first->band_reused);
  EXPECT_TRUE(cache.holds_band());
  auto joined = cut_pieces(m, three, 3, o, &cache);
  ASSERT_TRUE(joined) << joined.error().message;
  EXPECT_TRUE(joined->band_reused);
  EXPECT_EQ(cache.reuses(), 1u);
  auto alone = cut_pieces(m, three, 3, o);
  ASSERT_TRUE(alone) << alone.error().message;
  EXPECT_FALSE(alone->band_reused);
  ASSERT_EQ(joined->pieces.size(), alone->pieces.size());
  ASSERT_EQ(joined->pieces.size(), 3u);
  for (std::size_t i = 0; i < alone->pieces.size(); ++i) {
    EXPECT_EQ(joined->pieces[i].mesh.vertices, alone->pieces[i].mesh.vertices);
    EXPECT_EQ(joined->pieces[i].mesh.triangles, alone->pieces[i].mesh.triangles);
  }
  EXPECT_EQ(joined->shell_volume_mm3, alone->shell_volume_mm3);
  EXPECT_EQ(joined->outer_hausdorff_mm, alone->outer_hausdorff_mm);
  PieceCutOptions coarser = o;
  coarser.voxel_mm = 0.6;
  auto other = cut_pieces(m, three, 3, coarser, &cache);
  ASSERT_TRUE(other) << other.error().message;
  EXPECT_FALSE(other->band_reused);
  EXPECT_EQ(cache.reuses(), 1u);
  cache.clear();
  EXPECT_FALSE(cache.holds_band());
}

TEST(Pieces, AJoinedCutTakesTheLabelsFarFromTheJoinFromTheCache) {
  // Four slabs along x (a 120 mm ellipsoid), then the first two joined: the last two slabs are
  // more than a mask's reach (two leaves of 8 voxels) from the seam that goes, so their fields
  // and masks come out as before and their pieces are taken from the first cut; every piece
  // equals the one a cut of its own gives, and so do the shell and the Hausdorff measures.
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {60, 25, 20}, 4);
  const PieceCutOptions o = thin_shell_options();
  std::vector<int> four(m.triangles.size()), three(m.triangles.size());
  for (std::size_t f = 0; f < four.size(); ++f) {
    const double x = centroid(m, f).x();
    four[f] = x < -30 ? 0 : x < 0 ? 1 : x < 30 ? 2 : 3;
    three[f] = std::max(0, four[f] - 1);
  }
  CutBandCache cache;
  auto first = cut_pieces(m, four, 4, o, &cache);
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_EQ(first->labels_reused, 0);
  const std::size_t held = cache.bytes();
  auto joined = cut_pieces(m, three, 3, o, &cache);
  ASSERT_TRUE(joined) << joined.error().message;
  EXPECT_EQ(joined->labels_reused, 2);
  auto alone = cut_pieces(m, three, 3, o);
  ASSERT_TRUE(alone) << alone.error().message;
  EXPECT_EQ(alone->labels_reused, 0);
  ASSERT_EQ(joined->pieces.size(), 3u);
  ASSERT_EQ(alone->pieces.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(joined->pieces[i].label, static_cast<int>(i));
    EXPECT_EQ(joined->pieces[i].mesh.vertices, alone->pieces[i].mesh.vertices);
    EXPECT_EQ(joined->pieces[i].mesh.triangles, alone->pieces[i].mesh.triangles);
    EXPECT_EQ(joined->pieces[i].outer_area_mm2, alone->pieces[i].outer_area_mm2);
    EXPECT_EQ(joined->pieces[i].snapped_vertices, alone->pieces[i].snapped_vertices);
  }
  EXPECT_EQ(joined->shell_volume_mm3, alone->shell_volume_mm3);
  EXPECT_EQ(joined->outer_hausdorff_mm, alone->outer_hausdorff_mm);
  EXPECT_EQ(joined->outer_hausdorff_at, alone->outer_hausdorff_at);
  EXPECT_EQ(joined->thin_feature_hausdorff_mm, alone->thin_feature_hausdorff_mm);
  // The cache holds the last cut's pieces with the band: the joined cut's three, not the first four.
  EXPECT_GT(held, 0u);
  EXPECT_LT(cache.bytes(), held);
  // The same labels again: all three taken.
  auto again = cut_pieces(m, three, 3, o, &cache);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->labels_reused, 3);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(again->pieces[i].mesh.vertices, alone->pieces[i].mesh.vertices);
}

TEST(Pieces, NeighboursKeepTheKerfAndDoNotOverlap) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {50, 40, 35}, 5);
  PieceCutOptions o;
  o.kerf_mm = 0.3;
  auto cut = cut_pieces(m, sector_labels(m, false), 2, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 2u);
  const SurfaceDistance b(cut->pieces[1].mesh);
  double gap = 1e9;
  for (const auto& v : cut->pieces[0].mesh.vertices) {
    EXPECT_FALSE(b.inside(v));
    gap = std::min(gap, b.unsigned_distance(v));
  }
  // At least the kerf everywhere; wider below the surface where the crease term dominates.
  EXPECT_GT(gap, 0.5 * o.kerf_mm);
  EXPECT_LT(gap, 2.0 * o.kerf_mm);  // up to ~1.75 kerf below the surface (cut_pieces.cpp)
}

TEST(Pieces, ACutLeansAlongTheMotionOfThePieceThatGoesOnLater) {
  // A slab split at x = 0. The +x piece goes on later and comes off along w, 30° from the top's
  // normal towards the -x piece: under the top face the cut leans with w, so the +x piece's
  // side of the cut lies d·tan 30° further out at depth d. The -x piece coming off straight up
  // needs no lean.
  const TriangleMesh m = make_grid_box({-40, -30, -10}, {40, 30, 10}, 2);
  PieceCutOptions o;
  o.voxel_mm = 0.5;  // the tolerances below are one voxel
  o.kerf_mm = 0.3;
  const auto labels = sector_labels(m, false);
  const double tilt = 30 * 3.14159265358979323846 / 180;
  o.label_direction = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d(-std::sin(tilt), 0, std::cos(tilt))};
  o.label_rank = {0, 1};
  auto cut = cut_pieces(m, labels, 2, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 2u);
  for (const CutPiece& p : cut->pieces) EXPECT_EQ(p.components, 1u);
  // The +x piece's vertices near the top's middle (|y| < 20), by depth: the smallest x.
  double at_top = 1e9, deep = 1e9;
  for (const auto& v : cut->pieces[1].mesh.vertices) {
    if (std::abs(v.y()) > 20) continue;
    if (v.z() > 10 - 0.3) at_top = std::min(at_top, v.x());
    if (std::abs(v.z() - (10 - 2.0)) < 0.3) deep = std::min(deep, v.x());
  }
  EXPECT_NEAR(at_top, o.kerf_mm / 2, o.voxel_mm);
  EXPECT_NEAR(deep, o.kerf_mm / 2 + 2.0 * std::tan(tilt), o.voxel_mm);
  // Without directions the cut is straight down.
  PieceCutOptions straight = o;
  straight.label_direction.clear();
  straight.label_rank.clear();
  auto plain = cut_pieces(m, labels, 2, straight);
  ASSERT_TRUE(plain);
  double plain_deep = 1e9;
  for (const auto& v : plain->pieces[1].mesh.vertices)
    if (std::abs(v.y()) < 20 && std::abs(v.z() - (10 - 2.0)) < 0.3) plain_deep = std::min(plain_deep, v.x());
  EXPECT_NEAR(plain_deep, o.kerf_mm / 2, o.voxel_mm);
}

TEST(Pieces, ALeaningCutLetsTheLaterPieceSlideOffPastTheOther) {
  // An ellipsoid cut in two at x = 0. The +x piece comes off along w, 30° from +z towards the
  // -x piece: with the plain cut it drags over the -x piece's cut face; with the cut leaning for
  // it (it goes on later), it slides off nearly clear.
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {50, 40, 35}, 5);
  const auto labels = sector_labels(m, false);
  const double tilt = 30 * 3.14159265358979323846 / 180;
  const Eigen::Vector3d w(-std::sin(tilt), 0, std::cos(tilt));
  PieceCutOptions o;
  auto plain = cut_pieces(m, labels, 2, o);
  ASSERT_TRUE(plain);
  o.label_direction = {Eigen::Vector3d::UnitZ(), w};
  o.label_rank = {0, 1};
  auto leaning = cut_pieces(m, labels, 2, o);
  ASSERT_TRUE(leaning) << leaning.error().message;
  // The test sweeps the moving piece's cap (z > 28) against the other's (z > 22) only: lower down the seam runs along w (the
  // surface's normal there is nearly across w) and no cut through the shell can contain w;
  // there the +x piece has to go on first (cut_pieces.cpp).
  const auto upper = [](const TriangleMesh& mm, double above) {
    TriangleMesh u;
    std::map<int, int> index;
    for (const auto& t : mm.triangles) {
      if (mm.vertices[static_cast<std::size_t>(t[0])].z() <= above || mm.vertices[static_cast<std::size_t>(t[1])].z() <= above ||
          mm.vertices[static_cast<std::size_t>(t[2])].z() <= above)
        continue;
      std::array<int, 3> f{};
      for (int k = 0; k < 3; ++k) {
        const auto [it, fresh] = index.emplace(t[static_cast<std::size_t>(k)], static_cast<int>(u.vertices.size()));
        if (fresh) u.vertices.push_back(mm.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]);
        f[static_cast<std::size_t>(k)] = it->second;
      }
      u.triangles.push_back(f);
    }
    return u;
  };
  const std::size_t before = sweep_blocked(upper(plain->pieces[1].mesh, 28), w, upper(plain->pieces[0].mesh, 22)).rays;
  const std::size_t after = sweep_blocked(upper(leaning->pieces[1].mesh, 28), w, upper(leaning->pieces[0].mesh, 22)).rays;
  // Measured: 710 rays hit with the plain cut, 44 with the leaning one, all at the cap's lower
  // rim (z ~ 28, |y| ~ 22, where the seam turns down and the first-order lean falls short).
  EXPECT_GT(before, 100u);
  EXPECT_LT(after * 10, before);
}

TEST(Pieces, ZeroKerfPiecesTileTheShell) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {50, 40, 35}, 5);
  PieceCutOptions o;
  o.kerf_mm = 0;
  auto cut = cut_pieces(m, sector_labels(m, true), 4, o);
  ASSERT_TRUE(cut) << cut.error().message;
  double sum = 0;
  for (const CutPiece& p : cut->pieces) sum += p.volume_mm3;
  // Only the rounding of the cut's edges is lost (see above): 0.35 % here, two cut planes.
  EXPECT_NEAR(sum, cut->shell_volume_mm3, 0.005 * cut->shell_volume_mm3);
  EXPECT_LT(sum, cut->shell_volume_mm3);
}

TEST(Pieces, SlabThinnerThanTwiceTheThicknessIsCutSolid) {
  const TriangleMesh m = make_grid_box({-40, -30, 0}, {40, 30, 4}, 2);  // 4 mm < 2 x 2.5 mm
  ASSERT_TRUE(analyze_mesh(m).closed() && analyze_mesh(m).outward());
  PieceCutOptions o;
  o.kerf_mm = 0;
  auto cut = cut_pieces(m, sector_labels(m, false), 2, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 2u);
  double sum = 0;
  for (const CutPiece& p : cut->pieces) {
    expect_solid(p);
    sum += p.volume_mm3;
  }
  EXPECT_NEAR(sum, 80.0 * 60 * 4, 0.02 * 80 * 60 * 4);  // the whole slab (edges rounded by a voxel)
}

// A plate thinner than a voxel: the level set alone keeps little of it; min_feature thickens
// it to a printable wall.
TEST(Pieces, ThinPlateIsThickenedToTheMinimumFeature) {
  const TriangleMesh m = make_grid_box({0, 0, 0}, {30, 30, 0.3}, 1.0);
  const std::vector<int> one(m.triangles.size(), 0);
  PieceCutOptions o;
  o.voxel_mm = 0.5;  // the tolerance below is in voxels
  o.min_feature_mm = 0.8;
  auto cut = cut_pieces(m, one, 1, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 1u);
  expect_solid(cut->pieces[0]);
  // Top and bottom (the rim's inward rays run 30 mm across).
  EXPECT_EQ(cut->thin_wall_triangles, 2u * 30 * 30 * 2);
  EXPECT_NEAR(cut->thin_wall_area_mm2, 2 * 30 * 30, 1e-6);
  // 30 x 30 x 0.8 mm, its rim rounded by the mesher.
  EXPECT_NEAR(cut->pieces[0].volume_mm3, 30 * 30 * 0.8, 0.1 * 30 * 30 * 0.8);
  // Moved by up to (0.8 - 0.3) / 2 = 0.25 mm on purpose; the untouched surface: none.
  EXPECT_LE(cut->thin_feature_hausdorff_mm, 0.25 + o.voxel_mm);
  EXPECT_EQ(cut->outer_hausdorff_mm, 0);

  o.min_feature_mm = 0;
  auto lost = cut_pieces(m, one, 1, o);
  ASSERT_TRUE(lost) << lost.error().message;
  const double kept = lost->pieces.empty() ? 0.0 : lost->pieces[0].volume_mm3;
  EXPECT_LT(kept, 0.5 * 30 * 30 * 0.3);
}

// The boundary of the cells (i, j, k) of a rectilinear grid (coordinates xs, ys, zs) for which
// `solid` holds: closed and outward when no two solid cells touch only along an edge.
template <class Solid>
TriangleMesh make_cell_solid(const std::array<std::vector<double>, 3>& c, Solid solid) {
  TriangleMesh m;
  std::map<std::array<int, 3>, int> index;
  const auto vertex = [&](std::array<int, 3> g) {
    const auto [it, fresh] = index.emplace(g, static_cast<int>(m.vertices.size()));
    if (fresh) m.vertices.emplace_back(c[0][static_cast<std::size_t>(g[0])], c[1][static_cast<std::size_t>(g[1])], c[2][static_cast<std::size_t>(g[2])]);
    return it->second;
  };
  const std::array<int, 3> n = {static_cast<int>(c[0].size()) - 1, static_cast<int>(c[1].size()) - 1, static_cast<int>(c[2].size()) - 1};
  const auto inside = [&](std::array<int, 3> g) {
    for (int a = 0; a < 3; ++a)
      if (g[static_cast<std::size_t>(a)] < 0 || g[static_cast<std::size_t>(a)] >= n[static_cast<std::size_t>(a)]) return false;
    return solid(g[0], g[1], g[2]);
  };
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        if (!inside({i, j, k})) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            std::array<int, 3> nb = {i, j, k};
            nb[static_cast<std::size_t>(axis)] += side ? 1 : -1;
            if (inside(nb)) continue;
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            std::array<int, 3> o = {i, j, k};
            o[static_cast<std::size_t>(axis)] += side;
            const auto at = [&](int du, int dv) {
              std::array<int, 3> g = o;
              g[static_cast<std::size_t>(u)] += du;
              g[static_cast<std::size_t>(v)] += dv;
              return vertex(g);
            };
            const int a = at(0, 0), b = at(1, 0), cc = at(1, 1), d = at(0, 1);
            if (side) {
              m.triangles.push_back({a, b, cc});
              m.triangles.push_back({a, cc, d});
            } else {
              m.triangles.push_back({a, cc, b});
              m.triangles.push_back({a, d, cc});
            }
          }
      }
  return m;
}

// A block with a slit 0.1 mm wide cut 7 mm into it from the top: the level set alone fills the
// slit (no voxel centre need fall in it); min_feature keeps it open at about the minimum width.
TEST(Pieces, NarrowSlitIsWidenedToTheMinimumFeature) {
  // x: two prongs 2.2 mm thick (solid: under twice the shell) either side of the slit, x from
  // 2.2 to 2.3 (no voxel centre in it: they are at multiples of 0.5 mm here), open above z = 3.
  std::array<std::vector<double>, 3> c;
  c[0] = {0, 1.1, 2.2, 2.3, 3.4, 4.5};
  for (int i = 0; i <= 10; ++i) c[1].push_back(i), c[2].push_back(i);
  const TriangleMesh m = make_cell_solid(c, [](int i, int, int k) { return !(i == 2 && k >= 3); });
  ASSERT_TRUE(analyze_mesh(m).closed());
  ASSERT_TRUE(analyze_mesh(m).manifold());
  const std::vector<int> one(m.triangles.size(), 0);
  PieceCutOptions o;
  o.adaptivity = 0;  // vertices on every voxel face, to measure the slit
  // Half the slit's width in its middle (y and z away from its ends).
  const auto half_slit = [](const TriangleMesh& piece) {
    double gap = 1e9;
    for (const auto& v : piece.vertices)
      if (v.x() > 1.5 && v.x() < 2.25 && v.y() > 2 && v.y() < 8 && v.z() > 5 && v.z() < 9) gap = std::min(gap, 2.25 - v.x());
    return gap;
  };
  o.min_feature_mm = 0.8;
  auto cut = cut_pieces(m, one, 1, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 1u);
  expect_solid(cut->pieces[0]);
  EXPECT_EQ(cut->thin_gap_triangles, 2u * 10 * 7 * 2);  // the slit's two sides
  EXPECT_NEAR(half_slit(cut->pieces[0].mesh), 0.4, 0.1);

  o.min_feature_mm = 0;
  auto plain = cut_pieces(m, one, 1, o);
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(plain->thin_gap_triangles, 0u);
  EXPECT_GT(half_slit(plain->pieces[0].mesh), 1e8);  // no surface in the slit: filled
}

// A cube's corners and edges come out of the level set rounded; snapping the outer face onto
// the input's planes restores them.
TEST(Pieces, SnappingKeepsACubesCornersSharp) {
  const TriangleMesh m = make_grid_box({0.13, 0.21, 0.37}, {30.13, 30.21, 30.37}, 1.0);  // off the voxel grid
  const std::vector<int> one(m.triangles.size(), 0);
  PieceCutOptions o;
  o.voxel_mm = 0.5;  // the bounds below are in voxels
  o.snap_to_input = false;
  auto rounded = cut_pieces(m, one, 1, o);
  o.snap_to_input = true;
  auto snapped = cut_pieces(m, one, 1, o);
  ASSERT_TRUE(rounded) << rounded.error().message;
  ASSERT_TRUE(snapped) << snapped.error().message;
  EXPECT_TRUE(snapped->pieces[0].closed_manifold);  // two components: outer and hollow
  EXPECT_EQ(rounded->pieces[0].snapped_vertices, 0u);
  EXPECT_GT(snapped->pieces[0].snapped_vertices, 0u);
  // Measured: 0.577 mm rounded (a corner cut off), 0.289 mm snapped, with 0.5 mm voxels.
  EXPECT_GT(rounded->outer_hausdorff_mm, o.voxel_mm);
  EXPECT_LT(snapped->outer_hausdorff_mm, 0.6 * o.voxel_mm);
  // The exact shell: 30^3 - 25^3 mm³; rounded 0.6 % short, snapped 0.16 %.
  const double exact = 30.0 * 30 * 30 - 25.0 * 25 * 25;
  EXPECT_NEAR(snapped->pieces[0].volume_mm3, exact, 0.003 * exact);
  EXPECT_LT(std::abs(snapped->pieces[0].volume_mm3 - exact), std::abs(rounded->pieces[0].volume_mm3 - exact));
  EXPECT_NEAR(snapped->pieces[0].volume_mm3, snapped->shell_volume_mm3, 1e-6 * exact);
}

TEST(Pieces, UnusedLabelsGiveNoPiece) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {30, 30, 30}, 4);
  std::vector<int> l(m.triangles.size(), 2);
  auto cut = cut_pieces(m, l, 5);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 1u);
  EXPECT_EQ(cut->pieces[0].label, 2);
  // Same zero set; the adaptive mesher also sees the values away from it (clamped in the piece).
  EXPECT_NEAR(cut->pieces[0].volume_mm3, cut->shell_volume_mm3, 5e-3 * cut->shell_volume_mm3);
}

// A 12 mm cavity in a 40 mm cube, open to the top only through a 0.2 mm shaft (narrower than a
// voxel): the volume fills it as solid, so the label of its walls gives no piece, and the
// cavity's surface is measured apart from the outer face's.
TEST(Pieces, ACavitySealedBelowAVoxelIsFilledSolid) {
  const auto in_box = [](const Eigen::Vector3d& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return (c.array() > lo.array()).all() && (c.array() < hi.array()).all();
  };
  const Eigen::Vector3d cav_lo(14, 14, 14), cav_hi(26, 26, 26), shaft_lo(19.9, 19.9, 26), shaft_hi(20.1, 20.1, 40);
  const std::vector<double> xy{0, 14, 19.9, 20.1, 26, 40}, z{0, 14, 26, 40};
  const TriangleMesh m = test::make_cells({xy, xy, z}, 2.0, [&](const Eigen::Vector3d& c) {
    return !in_box(c, cav_lo, cav_hi) && !in_box(c, shaft_lo, shaft_hi);
  });
  const MeshReport r = analyze_mesh(m);
  ASSERT_TRUE(r.closed() && r.manifold() && r.outward() && r.components == 1) << r.open_edges << " open, " << r.components << " components";
  ASSERT_NEAR(r.signed_volume, 40.0 * 40 * 40 - 12.0 * 12 * 12 - 0.2 * 0.2 * 14, 1e-6);
  std::vector<int> labels(m.triangles.size());
  for (std::size_t f = 0; f < labels.size(); ++f) {
    const Eigen::Vector3d c = centroid(m, f);
    // The shaft's top 6 mm go with the outer face (the partition's labels follow the surface).
    const bool outer = (c.array() < 1e-9).any() || (c.array() > 40 - 1e-9).any() || c.z() > 34;
    labels[f] = !outer ? 2 : c.x() < 20 ? 0 : 1;
  }
  PieceCutOptions o;
  o.min_feature_mm = 0;  // would widen the shaft
  auto cut = cut_pieces(m, labels, 3, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 2u);
  EXPECT_EQ(cut->labels_without_volume, 1u);
  EXPECT_NEAR(cut->area_without_volume_mm2, 6 * 12.0 * 12 - 0.04 + 4 * 0.2 * 8, 1e-6);
  for (const CutPiece& p : cut->pieces) expect_solid(p);
  EXPECT_LT(cut->outer_hausdorff_mm, 0.5);
  EXPECT_GT(cut->sealed_cavity_hausdorff_mm, 10);  // the cavity's walls lie 14 mm deep
  // With the cavity's walls in the outer labels (by x alone), the same two pieces; the walls
  // are told apart by the field, not by their label.
  for (std::size_t f = 0; f < labels.size(); ++f) labels[f] = centroid(m, f).x() < 20 ? 0 : 1;
  auto by_x = cut_pieces(m, labels, 2, o);
  ASSERT_TRUE(by_x) << by_x.error().message;
  ASSERT_EQ(by_x->pieces.size(), 2u);
  EXPECT_EQ(by_x->labels_without_volume, 0u);
  EXPECT_LT(by_x->outer_hausdorff_mm, 0.5);
  EXPECT_GT(by_x->sealed_cavity_hausdorff_mm, 10);
}

// A label whose patch is connected on the surface but whose solid is not: the top and the
// bottom of a 40 mm cube joined by a 0.1 mm strip down one side, narrower than the kerf, which
// cuts it away. Each part becomes a piece of its own (same label), both closed solids.
TEST(Pieces, ALabelCutInTwoLargePartsGivesTwoPieces) {
  const std::vector<double> x{0, 20, 20.1, 40}, yz{0, 40};
  const TriangleMesh m = test::make_cells({x, yz, yz}, 2.0, [](const Eigen::Vector3d&) { return true; });
  std::vector<int> labels(m.triangles.size());
  for (std::size_t f = 0; f < labels.size(); ++f) {
    const Eigen::Vector3d c = centroid(m, f);
    const bool cap = c.z() < 1e-9 || c.z() > 40 - 1e-9, strip = c.y() < 1e-9 && c.x() > 20 && c.x() < 20.1;
    labels[f] = cap || strip ? 0 : 1;
  }
  auto cut = cut_pieces(m, labels, 2, {});
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 3u);
  int of_label0 = 0;
  for (const CutPiece& p : cut->pieces) {
    expect_solid(p);
    if (p.label != 0) continue;
    ++of_label0;
    EXPECT_GT(p.volume_mm3, 0.8 * 40 * 40 * 2.5);
  }
  EXPECT_EQ(of_label0, 2);
  EXPECT_EQ(cut->parts_split_off, 1u);
}

// A 20 mm block with an arm that ends in a 7 mm thick plate: the plate's inside, deeper than the
// 2.5 mm shell, is a bubble apart from the block's (the arm is 4 mm thick), all under one label.
// Its piece is printed solid there: one component holding the bubble's volume. The block's
// inside (the frame's room in a real model) lies under both labels and stays open.
TEST(Pieces, ABubbleUnderOnePieceIsFilled) {
  const std::vector<double> x{0, 20, 30, 50}, y{0, 5, 15, 20}, z{0, 6.5, 8, 12, 13.5, 20};
  const auto in = [](double v, double lo, double hi) { return v > lo && v < hi; };
  const TriangleMesh m = test::make_cells({x, y, z}, 1.0, [&](const Eigen::Vector3d& c) {
    if (c.x() < 20) return true;                                                         // the block
    if (c.x() < 30) return in(c.y(), 5, 15) && in(c.z(), 8, 12);                        // the arm
    return in(c.z(), 6.5, 13.5);                                                         // the plate
  });
  const MeshReport r = analyze_mesh(m);
  ASSERT_TRUE(r.closed() && r.manifold() && r.outward() && r.components == 1);
  std::vector<int> labels(m.triangles.size());
  for (std::size_t f = 0; f < labels.size(); ++f) labels[f] = centroid(m, f).x() < 10 ? 0 : 1;
  PieceCutOptions o;
  o.kerf_mm = 0;  // so that the pieces tile the shell
  auto cut = cut_pieces(m, labels, 2, o);
  ASSERT_TRUE(cut) << cut.error().message;
  ASSERT_EQ(cut->pieces.size(), 2u);
  for (const CutPiece& p : cut->pieces) expect_solid(p);
  EXPECT_EQ(cut->pieces[0].filled_voids, 0u);
  EXPECT_EQ(cut->pieces[1].filled_voids, 1u);
  // 15 x 15 x 2 mm, its edges rounded by the distance field.
  EXPECT_NEAR(cut->pieces[1].filled_volume_mm3, 15.0 * 15 * 2, 0.15 * 15 * 15 * 2);
  double sum = 0;
  for (const CutPiece& p : cut->pieces) sum += p.volume_mm3;
  EXPECT_NEAR(sum, cut->shell_volume_mm3, 0.01 * cut->shell_volume_mm3);
}

TEST(Pieces, BadInputIsAnError) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {30, 30, 30}, 2);
  const std::vector<int> good(m.triangles.size(), 0);
  EXPECT_FALSE(cut_pieces(m, std::vector<int>(3, 0), 1));
  EXPECT_FALSE(cut_pieces(m, std::vector<int>(m.triangles.size(), 1), 1));
  EXPECT_FALSE(cut_pieces(m, good, 0));
  PieceCutOptions o;
  o.kerf_mm = 2.5;
  EXPECT_FALSE(cut_pieces(m, good, 1, o));
  o = {};
  o.voxel_mm = 2;
  EXPECT_FALSE(cut_pieces(m, good, 1, o));
  o = {};
  o.min_feature_mm = -0.1;
  EXPECT_FALSE(cut_pieces(m, good, 1, o));
  o.min_feature_mm = std::nan("");
  EXPECT_FALSE(cut_pieces(m, good, 1, o));
  o.min_feature_mm = 3;  // above the 2.5 mm thickness
  EXPECT_FALSE(cut_pieces(m, good, 1, o));
  o = {};
  o.max_voxels = 1000;
  auto r = cut_pieces(m, good, 1, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("voxels"), std::string::npos);
  EXPECT_FALSE(cut_pieces(TriangleMesh{}, {}, 1));
}

TEST(Pieces, AutomaticVoxelCoarsensForLargeModels) {
  const TriangleMesh small = test::make_ellipsoid({0, 0, 0}, {100, 100, 100}, 3);
  const TriangleMesh large = test::make_ellipsoid({0, 0, 0}, {1000, 1000, 1000}, 3);
  PieceCutOptions o;
  o.voxel_mm = 0;
  EXPECT_DOUBLE_EQ(auto_piece_voxel_mm(small, o), 0.5);
  const double h = auto_piece_voxel_mm(large, o);
  EXPECT_GT(h, 0.5);
  EXPECT_LE(h, 1.25);
}

// The default voxel grows with the model above 650 mm (1/1300 of the largest extent), capped at
// half the shell; models up to 650 mm are cut at 0.5 mm as before.
TEST(Pieces, DefaultVoxelFollowsTheModelsSize) {
  EXPECT_DOUBLE_EQ(default_piece_voxel_mm(300, 2.5), 0.5);
  EXPECT_DOUBLE_EQ(default_piece_voxel_mm(650, 2.5), 0.5);
  EXPECT_DOUBLE_EQ(default_piece_voxel_mm(1000, 2.5), 1000.0 / 1300);
  EXPECT_DOUBLE_EQ(default_piece_voxel_mm(2000, 2.5), 1.25);
  EXPECT_DOUBLE_EQ(default_piece_voxel_mm(2000, 4.0), 2000.0 / 1300);
  EXPECT_DOUBLE_EQ(default_piece_voxel_mm(300, 0.8), 0.4);  // a thin shell: half of it
  // A 1.3 m sphere (few triangles, so its band is far below max_voxels): the size rule alone.
  const TriangleMesh big = test::make_ellipsoid({0, 0, 0}, {650, 650, 650}, 3);
  PieceCutOptions o;
  EXPECT_NEAR(auto_piece_voxel_mm(big, o), 1300.0 / 1300, 0.02);
}

}  // namespace
}  // namespace zomefab
