// Piece numbers engraved in the inner face (connect.hpp: place_label, engrave_label).
#include <gtest/gtest.h>

#include "shapes.hpp"
#include "zomefab/connect.hpp"

namespace zomefab {
namespace {

TEST(PieceLabel, TheNumberGoesInTheInnerFaceAndIsEngraved) {
  // The top 2.5 mm of a 100 × 100 × 50 mm box: its inner face is the slab's underside.
  const TriangleMesh model = test::make_box({0, 0, 0}, {100, 100, 50});
  const TriangleMesh slab = test::make_fine_box({0, 0, 47.5}, {100, 100, 50}, 50);
  const Frame frame;
  const LabelPlacement l = place_label(slab, SurfaceDistance(model), 2.5, "12", PieceConnectors{}, frame);
  ASSERT_TRUE(l.placed);
  EXPECT_NEAR(l.centre.z(), 47.5, 1e-9);
  EXPECT_NEAR(l.normal.z(), -1, 1e-9);  // out of the solid, towards the frame
  EXPECT_NEAR(l.reading.dot(l.normal), 0, 1e-9);
  // Away from the slab's edges by at least the label's half-diagonal.
  EXPECT_GT(std::min({l.centre.x(), 100 - l.centre.x(), l.centre.y(), 100 - l.centre.y()}), 8.0);
  const auto engraved = engrave_label(slab, l);
  ASSERT_TRUE(engraved.ok()) << engraved.error().message;
  const MeshReport r = analyze_mesh(*engraved);
  EXPECT_TRUE(r.closed() && r.manifold());
  EXPECT_EQ(r.components, 1u);
  const double removed = analyze_mesh(slab).signed_volume - r.signed_volume;
  EXPECT_GT(removed, 10.0);   // two digits' grooves, 0.6 mm deep
  EXPECT_LT(removed, 0.6 * 12 * 8 + 1e-6);  // no more than the label's box, 0.6 mm deep
}

TEST(PieceLabel, NoSpotOnAPieceTooSmallForTheLabel) {
  const TriangleMesh model = test::make_box({0, 0, 0}, {10, 10, 50});
  const TriangleMesh slab = test::make_fine_box({0, 0, 47.5}, {10, 10, 50}, 20);
  const LabelPlacement l = place_label(slab, SurfaceDistance(model), 2.5, "7", PieceConnectors{}, Frame{});
  EXPECT_FALSE(l.placed);
  const auto same = engrave_label(slab, l);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->triangles.size(), slab.triangles.size());
}

}  // namespace
}  // namespace zomefab
