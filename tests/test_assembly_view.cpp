// The per-piece pictures of assembly.md (assembly_io.hpp, piece_view_svg): a frame and a piece
// whose picture is known.
#include <gtest/gtest.h>

#include <pugixml.hpp>

#include <cmath>
#include <string>

#include "shapes.hpp"
#include "zomefab/assembly_io.hpp"
#include "zomefab/connect.hpp"

namespace zomefab {
namespace {

TEST(AssemblyView, ThePegsBallsAreRingedWhereTheyAppearAlongThePush) {
  // Two balls one B0 apart along x under a plate; its pegs go straight down (+z out): seen from
  // above with +y up, ball b sits at (x, -y) of its centre in the picture.
  Frame frame;
  frame.add_ball(GVec3{});
  frame.add_ball(strut_vector(0, *find_part("B0")));
  ASSERT_TRUE(frame.add_strut(0, 1).has_value());
  const TriangleMesh plate = test::make_box({-60, -60, 30}, {110, 60, 32.5});
  const auto pegs = place_pegs(frame, {plate});
  ASSERT_TRUE(pegs.ok());
  ASSERT_EQ(pegs->front().pegs.size(), 2u);
  std::vector<PrintedPiece> pieces(1);
  pieces[0].name = "piece_1";
  pieces[0].assembled = plate;
  pieces[0].connectors = pegs->front();
  AssemblyOrder order;
  order.order = {0};
  AssemblyDoc doc;
  doc.frame = &frame;
  doc.pieces = &pieces;
  doc.order = &order;
  doc.up = Eigen::Vector3d::UnitY();
  const std::string svg = piece_view_svg(doc, 0);
  pugi::xml_document x;
  ASSERT_TRUE(x.load_string(svg.c_str())) << svg.substr(0, 200);
  const pugi::xml_node root = x.child("svg");
  ASSERT_TRUE(root);
  int balls = 0, rings = 0, struts = 0;
  for (const pugi::xml_node n : root.children()) {
    const std::string name = n.name();
    if (name == "line") ++struts;
    if (name != "circle") continue;
    if (std::string(n.attribute("fill").value()) == "none") {
      // A ring: at one of the pegs' balls, projected.
      const double cx = n.attribute("cx").as_double(), cy = n.attribute("cy").as_double();
      bool at_ball = false;
      for (const Peg& g : pieces[0].connectors.pegs) {
        const Eigen::Vector3d c = frame.ball_mm(g.ball);
        at_ball = at_ball || (std::abs(cx - c.x()) < 0.1 && std::abs(cy + c.y()) < 0.1);
      }
      EXPECT_TRUE(at_ball) << cx << " " << cy;
      ++rings;
    } else {
      ++balls;
    }
  }
  EXPECT_EQ(balls, 2);
  EXPECT_EQ(struts, 1);
  EXPECT_EQ(rings, 2);
  EXPECT_NE(svg.find("polygon"), std::string::npos);  // the piece's outline
}

}  // namespace
}  // namespace zomefab
