// PrusaSlicer as the estimator (slicer.hpp): the G-code's figures read exactly from small
// hand-written G-code, the durations it prints, the configuration written for it, and one real
// slice of a 20 mm cube.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "shapes.hpp"
#include "zomefab/slicer.hpp"
#include "zomefab/stl.hpp"

namespace zomefab {
namespace {

namespace fs = std::filesystem;

TEST(Slicer, DurationsAsPrusaSlicerPrintsThem) {
  EXPECT_DOUBLE_EQ(parse_slicer_duration("1h 30m 0s"), 1.5);
  EXPECT_DOUBLE_EQ(parse_slicer_duration("8d 20h 14m 24s"), 8 * 24 + 20 + 14 / 60.0 + 24 / 3600.0);
  EXPECT_DOUBLE_EQ(parse_slicer_duration("45s"), 45 / 3600.0);
  EXPECT_LT(parse_slicer_duration(""), 0);
  EXPECT_LT(parse_slicer_duration("1x 2h"), 0);
  EXPECT_LT(parse_slicer_duration("12"), 0);
}

TEST(Slicer, FiguresFromTheFooterAndSupportFromItsMoves) {
  // Support: 2 + 3 mm of filament on extruding moves; the retract, the deretract without XY and
  // the move without E are not extrusion; the perimeter's 7 mm is not support.
  const std::string gcode =
      ";TYPE:Support material\n"
      "G1 X10 Y10 E2 F1800\n"
      "G1 E-0.8 F2100\n"
      "G1 E0.8\n"
      "G1 X20 Y10 F9000\n"
      ";TYPE:Support material interface\n"
      "G1 X20 Y20 E3 ; a comment\n"
      ";TYPE:External perimeter\n"
      "G1 X30 Y20 E7\n"
      "; filament used [mm] = 12.00\n"
      "; filament used [cm3] = 0.03\n"
      "; filament used [g] = 0.04\n"
      "; estimated printing time (normal mode) = 1h 2m 3s\n";
  auto f = read_gcode_figures(gcode, 1.75, 1.24);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_DOUBLE_EQ(f->filament_g, 0.04);
  EXPECT_DOUBLE_EQ(f->filament_mm, 12.0);
  EXPECT_DOUBLE_EQ(f->hours, 1 + 2 / 60.0 + 3 / 3600.0);
  const double section = std::numbers::pi * 1.75 * 1.75 / 4;
  EXPECT_NEAR(f->support_g, 5.0 * section / 1000 * 1.24, 1e-12);
  // No footer: an error that says what is missing.
  auto none = read_gcode_figures(";TYPE:Perimeter\nG1 X1 Y1 E1\n", 1.75, 1.24);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("filament used"), std::string::npos);
}

TEST(Slicer, ConfigurationCarriesThePrinterAndSettings) {
  const Printer um3{"ultimaker3", Eigen::Vector3d(215, 215, 200)};
  PrintSettings s;
  s.layer_mm = 0.3;
  const std::string ini = slicer_config(um3, s, 1.0);
  for (const char* line : {"bed_shape = 0x0,215x0,215x215,0x215\n", "max_print_height = 200\n", "filament_diameter = 2.85\n",
                           "layer_height = 0.3\n", "fill_density = 100%\n", "fill_pattern = rectilinear\n",
                           "use_relative_e_distances = 1\n", "layer_gcode = G92 E0\n", "support_material = 1\n"})
    EXPECT_NE(ini.find(line), std::string::npos) << line;
  EXPECT_DOUBLE_EQ(filament_diameter(s, Printer{"prusa-mk4", Eigen::Vector3d(250, 210, 220)}), 1.75);
  s.filament_diameter_mm = 2.0;
  EXPECT_DOUBLE_EQ(filament_diameter(s, um3), 2.0);
}

TEST(Slicer, MissingSlicerIsAClearError) {
  SlicerRun none{"/nonexistent/prusa-slicer"};
  auto r = find_slicer(none);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("--no-estimate"), std::string::npos);
  SlicerRun not_on_path{"zomefab-no-such-slicer"};
  EXPECT_FALSE(find_slicer(not_on_path).ok());
}

// The real PrusaSlicer (installed by scripts/setup.sh) slicing a 20 mm cube solid: its figures
// come back, and the filament's volume is the cube's (8 cm³, within the slicer's rounding of
// the top and bottom layers and perimeters' overlap).
TEST(Slicer, RealSliceOfACube) {
  auto slicer = find_slicer({});
  ASSERT_TRUE(slicer.ok()) << slicer.error().message;
  const fs::path d = fs::temp_directory_path() / "zomefab_slicer_test";
  fs::create_directories(d);
  std::ofstream(d / "cube.stl", std::ios::binary) << stl_binary(test::make_box({0, 0, 0}, {20, 20, 20}));
  const Printer p{"prusa-mk4", Eigen::Vector3d(250, 210, 220)};
  PrintSettings s;
  std::ofstream(d / "solid.ini") << slicer_config(p, s, 1.0);
  auto f = slice_file(*slicer, d / "cube.stl", d / "solid.ini", d / "cube.gcode", 1.75, 1.24);
  ASSERT_TRUE(f.ok()) << f.error().message;
  const double section = std::numbers::pi * 1.75 * 1.75 / 4;
  EXPECT_NEAR(f->filament_mm * section / 1000, 8.0, 0.4);
  EXPECT_NEAR(f->filament_g, f->filament_mm * section / 1000 * 1.24, 0.02);
  EXPECT_GT(f->hours, 0.2);
  EXPECT_LT(f->hours, 3.0);
  EXPECT_NEAR(f->support_g, 0.0, 1e-9);  // a cube has no overhang
  EXPECT_FALSE(fs::exists(d / "cube.gcode"));  // deleted after reading
  fs::remove_all(d);
}

// The support style reaches PrusaSlicer: a sphere resting on its bottom point needs support under
// its lower half; grid towers (projected onto a regular grid) take more of it than snug ones
// (following the overhang), and the same sphere without supports takes none.
TEST(Slicer, SnugSupportsTakeLessThanGridOnes) {
  auto slicer = find_slicer({});
  ASSERT_TRUE(slicer.ok()) << slicer.error().message;
  const fs::path d = fs::temp_directory_path() / "zomefab_slicer_support_style";
  fs::create_directories(d);
  std::ofstream(d / "ball.stl", std::ios::binary) << stl_binary(test::make_ellipsoid({0, 0, 15}, {15, 15, 15}, 4));
  const Printer p{"prusa-mk4", Eigen::Vector3d(250, 210, 220)};
  const auto support_g = [&](const std::string& style, bool supports) {
    PrintSettings s;
    s.support_style = style;
    s.supports = supports;
    const fs::path ini = d / (style + (supports ? "" : "-none") + ".ini");
    std::ofstream(ini) << slicer_config(p, s, 0.2);
    EXPECT_NE(slicer_config(p, s, 0.2).find("support_material_style = " + style + "\n"), std::string::npos);
    auto f = slice_file(*slicer, d / "ball.stl", ini, d / "ball.gcode", 1.75, 1.24);
    EXPECT_TRUE(f.ok()) << f.error().message;
    return f.ok() ? f->support_g : -1.0;
  };
  const double grid = support_g("grid", true), snug = support_g("snug", true);
  EXPECT_GT(snug, 0.1);
  EXPECT_LT(snug, 0.9 * grid);
  EXPECT_NEAR(support_g("grid", false), 0.0, 1e-9);
  fs::remove_all(d);
}

}  // namespace
}  // namespace zomefab
