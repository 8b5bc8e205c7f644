#include <gtest/gtest.h>

#include <set>

#include "shapes.hpp"
#include "zomefab/partition.hpp"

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

TEST(Partition, NoLandingsIsAnError) {
  const TriangleMesh m = test::make_ellipsoid({0, 0, 0}, {50, 50, 50}, 2);
  auto p = partition_surface(m, {});
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, ErrorCode::kInvalidArgument);
}
