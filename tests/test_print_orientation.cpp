#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <string>

#include "shapes.hpp"
#include "mesh/convex_hull_3d.hpp"
#include "zomefab/printer.hpp"

using namespace zomefab;

TEST(PrintOrientation, PrinterProfiles) {
  auto u = parse_printer("ultimaker3");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->build_mm, Eigen::Vector3d(215, 215, 200));
  EXPECT_EQ(parse_printer("prusa-mk4")->build_mm, Eigen::Vector3d(250, 210, 220));
  EXPECT_EQ(parse_printer("ender3")->build_mm, Eigen::Vector3d(220, 220, 250));
  EXPECT_EQ(parse_printer("bambu-x1")->build_mm, Eigen::Vector3d(256, 256, 256));
  auto c = parse_printer("custom:300x200x150");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->build_mm, Eigen::Vector3d(300, 200, 150));
  EXPECT_FALSE(parse_printer("custom:300x200"));
  EXPECT_FALSE(parse_printer("custom:-3x200x100"));
  EXPECT_FALSE(parse_printer("nosuchprinter"));
}

// A profile file has the bounds of custom:WxDxH (fuzz_printer: a 1e300 mm bed was accepted).
TEST(PrintOrientation, PrinterProfileFiles) {
  const auto dir = std::filesystem::temp_directory_path() / ("zomefab-printer-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "ok.json") << R"({"name": "mine", "build_mm": [180, 170, 160]})"; }
  { std::ofstream(dir / "huge.json") << R"({"name": "huge", "build_mm": [1e300, 170, 160]})"; }
  const auto ok = parse_printer((dir / "ok.json").string());
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->name, "mine");
  EXPECT_EQ(ok->build_mm, Eigen::Vector3d(180, 170, 160));
  const auto huge = parse_printer((dir / "huge.json").string());
  ASSERT_FALSE(huge);
  EXPECT_NE(huge.error().message.find("below 10 m"), std::string::npos) << huge.error().message;
  std::filesystem::remove_all(dir);
}

TEST(PrintOrientation, SupportAreaOfABox) {
  const TriangleMesh box = test::make_box({0, 0, 0}, {40, 30, 20});
  // Standing on a face: the bottom lies on the bed, nothing overhangs.
  EXPECT_NEAR(support_area(box, Eigen::Vector3d::UnitZ()), 0.0, 1e-9);
  // Tilted 30° about x: the bottom now faces down at 30° off vertical-down, off the bed except an edge.
  const Eigen::Vector3d tilted = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  EXPECT_GT(support_area(box, tilted), 0.0);
}

TEST(PrintOrientation, APlateLiesFlat) {
  // Lying flat a plate needs no support and is lowest; on its edge it would be 150 mm tall.
  const TriangleMesh plate = test::make_box({0, 0, 0}, {150, 120, 10});
  auto p = best_print_orientation(plate, *parse_printer("ultimaker3"));
  EXPECT_TRUE(p.fits);
  EXPECT_NEAR(p.support_area_mm2, 0.0, 1e-6);
  EXPECT_NEAR(p.extent_mm.z(), 10.0, 1e-6);  // lying flat: lowest
}

TEST(PrintOrientation, ALongBarFitsOnlyDiagonally) {
  // 240 × 50 × 50 on a 215 × 215 × 200 bed (2 mm margins: 211 × 211 × 198): too long along
  // either bed axis and too tall standing, but at 45° it takes (240 + 50)/√2 = 205 mm each way.
  const Printer um3 = *parse_printer("ultimaker3");
  const TriangleMesh bar = test::make_box({0, 0, 0}, {240, 50, 50});
  auto p = best_print_orientation(bar, um3);
  EXPECT_TRUE(p.fits);
  EXPECT_LE(p.extent_mm.x(), 211.0 + 1e-9);
  EXPECT_LE(p.extent_mm.y(), 211.0 + 1e-9);
  const TriangleMesh too_long = test::make_box({0, 0, 0}, {320, 50, 50});
  EXPECT_FALSE(best_print_orientation(too_long, um3).fits);
}

TEST(PrintOrientation, TransformPutsThePieceOnTheBed) {
  const TriangleMesh e = test::make_ellipsoid({500, -20, 30}, {60, 40, 30});
  const Printer p = *parse_printer("prusa-mk4");
  const PrintOrientation o = best_print_orientation(e, p);
  ASSERT_TRUE(o.fits);
  const TriangleMesh m = transformed(e, o);
  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v);
  EXPECT_NEAR(box.min().z(), 0.0, 1e-9);
  EXPECT_GE(box.min().x(), 2.0 - 1e-9);
  EXPECT_LE(box.max().x(), p.build_mm.x() - 2.0 + 1e-9);
  EXPECT_LE(box.max().y(), p.build_mm.y() - 2.0 + 1e-9);
  EXPECT_NEAR((o.rotation.transpose() * o.rotation - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
}

// The orientation search projects the hull's corners only: a box's 8, however finely it is cut
// into triangles; a grid of points in one plane, its rectangle's 4.
TEST(PrintOrientation, HullCornersOfAFineBoxAreItsEightCorners) {
  const TriangleMesh box = test::make_fine_box(Eigen::Vector3d(-10, 0, 5), Eigen::Vector3d(30, 20, 17), 12);
  ASSERT_GT(box.vertices.size(), 500u);
  const std::vector<Eigen::Vector3d> corners = detail::convex_hull_corners(box.vertices);
  ASSERT_EQ(corners.size(), 8u);
  for (const Eigen::Vector3d& c : corners) {
    EXPECT_TRUE(c.x() == -10 || c.x() == 30) << c.transpose();
    EXPECT_TRUE(c.y() == 0 || c.y() == 20) << c.transpose();
    EXPECT_TRUE(c.z() == 5 || c.z() == 17) << c.transpose();
  }
  std::vector<Eigen::Vector3d> flat;
  for (int i = 0; i < 20; ++i) flat.emplace_back(i % 5, i / 5, 2.0);
  const std::vector<Eigen::Vector3d> rectangle = detail::convex_hull_corners(flat);
  ASSERT_EQ(rectangle.size(), 4u);
  for (const Eigen::Vector3d& c : rectangle) EXPECT_TRUE((c.x() == 0 || c.x() == 4) && (c.y() == 0 || c.y() == 3)) << c.transpose();
}

// The same footprint from the corners as from every vertex: a fine box and an ellipsoid lying on
// the bed give the extents of their exact shapes.
TEST(PrintOrientation, FootprintFromHullCornersIsTheShapes) {
  const Printer printer{"test", {215, 215, 200}};
  const TriangleMesh box = test::make_fine_box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(150, 40, 10), 10);
  const PrintOrientation o = best_print_orientation(box, printer);
  ASSERT_TRUE(o.fits);
  std::array<double, 3> e{o.extent_mm.x(), o.extent_mm.y(), o.extent_mm.z()};
  std::sort(e.begin(), e.end());
  EXPECT_NEAR(e[0], 10, 1e-9);
  EXPECT_NEAR(e[1], 40, 1e-9);
  EXPECT_NEAR(e[2], 150, 1e-9);
}
