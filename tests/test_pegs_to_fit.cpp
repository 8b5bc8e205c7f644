// drop_pegs_to_fit (src/pipeline/pegs_to_fit.hpp): a plate that fits the printer flat, and a
// post standing up out of it as its "peg", which no orientation fits.
#include <gtest/gtest.h>

#include "pipeline/pegs_to_fit.hpp"
#include "shapes.hpp"

namespace zomefab {
namespace {

using test::make_box;

struct Pegged {
  TriangleMesh bare = make_box({0, 0, 0}, {150, 150, 5});
  PrintedPiece p;
  LabelPlacement label;
  explicit Pegged(const Printer& printer) {
    p.name = "piece_01";
    p.assembled = bare;
    test::append_mesh(p.assembled, make_box({70, 70, 5}, {80, 80, 65}));  // the post, 60 mm
    p.volume_mm3 = analyze_mesh(p.assembled).signed_volume;
    p.pegs_volume_mm3 = p.volume_mm3 - analyze_mesh(bare).signed_volume;
    p.connectors.direction = -Eigen::Vector3d::UnitZ();
    p.connectors.direction_index = 3;
    p.connectors.pegs.push_back(Peg{});
    p.print = best_print_orientation(p.assembled, printer);
  }
};

TEST(PegsToFit, APieceOnlyItsPegsPushOutOfThePrinterIsPrintedWithoutThem) {
  const Printer printer = *parse_printer("custom:160x160x40");
  Pegged t(printer);
  ASSERT_FALSE(t.p.print.fits);
  std::size_t found = 9, left = 9;
  ASSERT_TRUE(drop_pegs_to_fit(t.p, t.bare, t.label, {}, printer, {}, found, left));
  EXPECT_TRUE(t.p.connectors.pegs.empty());
  EXPECT_EQ(t.p.connectors.problem.rfind("pegs dropped: with them it is", 0), 0u) << t.p.connectors.problem;
  EXPECT_NE(t.p.connectors.problem.find("does not fit custom"), std::string::npos) << t.p.connectors.problem;
  EXPECT_TRUE(t.p.print.fits);
  EXPECT_NEAR(t.p.print.extent_mm.minCoeff(), 5.0, 1e-6);  // lying flat
  EXPECT_NEAR(t.p.volume_mm3, 150.0 * 150 * 5, 1e-6);
  EXPECT_NEAR(t.p.pegs_volume_mm3, 0.0, 1e-6);
  EXPECT_EQ(t.p.assembled.triangles.size(), 12u);
  // It keeps its direction: the order found with the pegs holds for the smaller solid.
  EXPECT_EQ(t.p.connectors.direction, -Eigen::Vector3d::UnitZ());
  EXPECT_EQ(t.p.connectors.direction_index, 3);
  EXPECT_EQ(found, 0u);
  EXPECT_EQ(left, 0u);
}

TEST(PegsToFit, PiecesThatFitWithTheirPegsOrNotEvenBareKeepThem) {
  const Printer roomy = *parse_printer("custom:160x160x80");
  Pegged fits(roomy);
  ASSERT_TRUE(fits.p.print.fits);
  std::size_t found = 0, left = 0;
  EXPECT_FALSE(drop_pegs_to_fit(fits.p, fits.bare, fits.label, {}, roomy, {}, found, left));
  EXPECT_EQ(fits.p.connectors.pegs.size(), 1u);
  // Too small for the plate itself: nothing is gained by dropping them (the build reports it).
  const Printer small = *parse_printer("custom:100x100x40");
  Pegged too_big(small);
  EXPECT_FALSE(drop_pegs_to_fit(too_big.p, too_big.bare, too_big.label, {}, small, {}, found, left));
  EXPECT_EQ(too_big.p.connectors.pegs.size(), 1u);
  EXPECT_TRUE(too_big.p.connectors.problem.empty());
}

}  // namespace
}  // namespace zomefab
