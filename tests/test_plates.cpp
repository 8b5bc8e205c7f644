// Print plates (plates.hpp): packing keeps every piece on the bed, apart from the others, on as
// few plates as its area allows here; a plate's 3MF reads back with its objects where they were.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "shapes.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/plates.hpp"
#include "zomefab/slicer.hpp"

namespace zomefab {
namespace {

using test::make_box;
namespace fs = std::filesystem;

TEST(Plates, PackingKeepsPiecesOnTheBedAndApart) {
  const Printer um3{"ultimaker3", Eigen::Vector3d(215, 215, 200)};
  // Four 100 × 100 footprints fill one 215 mm bed (2 × 2 with 6 mm between, 3 mm margins: 209 ≤ 215);
  // a fifth needs a second plate.
  std::vector<Eigen::Vector2d> f(5, Eigen::Vector2d(100, 100));
  auto plates = pack_plates(f, um3, 6, 3);
  ASSERT_EQ(plates.size(), 2u);
  EXPECT_EQ(plates[0].items.size() + plates[1].items.size(), 5u);
  // Mixed sizes: every item within the bed less the margin, no two closer than the spacing.
  std::vector<Eigen::Vector2d> mixed = {{150, 60}, {60, 150}, {40, 40}, {200, 30}, {90, 120}, {30, 30}, {209, 209}, {10, 180}};
  plates = pack_plates(mixed, um3, 6, 3);
  std::set<int> seen;
  for (const Plate& p : plates) {
    for (std::size_t i = 0; i < p.items.size(); ++i) {
      const PlateItem& a = p.items[i];
      EXPECT_TRUE(seen.insert(a.piece).second);
      const Eigen::Vector2d sa = a.turned ? Eigen::Vector2d(mixed[a.piece].y(), mixed[a.piece].x()) : mixed[a.piece];
      EXPECT_GE(a.x, 3 - 1e-9);
      EXPECT_GE(a.y, 3 - 1e-9);
      EXPECT_LE(a.x + sa.x(), 212 + 1e-9);
      EXPECT_LE(a.y + sa.y(), 212 + 1e-9);
      for (std::size_t j = i + 1; j < p.items.size(); ++j) {
        const PlateItem& b = p.items[j];
        const Eigen::Vector2d sb = b.turned ? Eigen::Vector2d(mixed[b.piece].y(), mixed[b.piece].x()) : mixed[b.piece];
        const bool apart = a.x + sa.x() + 6 <= b.x + 1e-9 || b.x + sb.x() + 6 <= a.x + 1e-9 || a.y + sa.y() + 6 <= b.y + 1e-9 ||
                           b.y + sb.y() + 6 <= a.y + 1e-9;
        EXPECT_TRUE(apart) << a.piece << " and " << b.piece;
      }
    }
  }
  EXPECT_EQ(seen.size(), mixed.size());
  // Total area 69,521 mm² over 43,681 mm² plates: at least 2; MaxRects does it in 3 at most.
  EXPECT_GE(plates.size(), 2u);
  EXPECT_LE(plates.size(), 3u);
  // Deterministic.
  const auto again = pack_plates(mixed, um3, 6, 3);
  ASSERT_EQ(again.size(), plates.size());
  for (std::size_t p = 0; p < plates.size(); ++p)
    for (std::size_t i = 0; i < plates[p].items.size(); ++i) EXPECT_EQ(again[p].items[i].x, plates[p].items[i].x);
}

TEST(Plates, PlacedOnPlateTurnsAndMoves) {
  const TriangleMesh piece = make_box({5, 7, 2}, {25, 17, 12});  // 20 × 10 × 10, off the bed
  const TriangleMesh m = placed_on_plate(piece, {0, 50, 60, true});
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3d(50, 60, 0)));
  EXPECT_TRUE(b.sizes().isApprox(Eigen::Vector3d(10, 20, 10)));  // a quarter turn
  EXPECT_GT(analyze_mesh(m).signed_volume, 0);
}

TEST(Plates, ThreeMfRoundTrip) {
  std::vector<std::pair<std::string, TriangleMesh>> placed = {{"piece_01", make_box({3, 3, 0}, {50, 40, 30})},
                                                              {"piece_02", make_box({60, 3, 0}, {100, 90, 12.5})}};
  auto bytes = plate_3mf(placed, "; fill_density = 20%\n");
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  EXPECT_NE(bytes->find("Metadata/Slic3r_PE.config"), std::string::npos);
  auto again = plate_3mf(placed, "; fill_density = 20%\n");
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(*again == *bytes) << "the same plate gives the same bytes";
  auto back = read_3mf_objects(*bytes);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ((*back)[i].first, placed[i].first);
    Eigen::AlignedBox3d want, got;
    for (const auto& v : placed[i].second.vertices) want.extend(v);
    for (const auto& v : (*back)[i].second.vertices) got.extend(v);
    EXPECT_TRUE(got.min().isApprox(want.min(), 1e-5) || (got.min() - want.min()).norm() < 1e-4);
    EXPECT_LT((got.max() - want.max()).norm(), 1e-4);
  }
  EXPECT_FALSE(read_3mf_objects("not a zip").ok());
}

// An octahedron standing on a vertex has no first layer to print without supports: PrusaSlicer
// refuses a plate holding it ("no extrusions in the first layer") unless that object alone has
// supports on (Metadata/Slic3r_PE_model.config), and then slices the plate, the cube beside it
// still without support (the settings of the plate say none).
TEST(Plates, PerObjectSupportsLetAPlateSliceThatOnePieceNeeds) {
  auto slicer = find_slicer({});
  ASSERT_TRUE(slicer.ok()) << slicer.error().message;
  TriangleMesh tip;
  const double a = 15;
  tip.vertices = {{80, 40, 0}, {80, 40, 2 * a}, {80 + a, 40, a}, {80 - a, 40, a}, {80, 40 + a, a}, {80, 40 - a, a}};
  // Faces outward: the bottom vertex 0 with the four round it, then the top vertex 1.
  tip.triangles = {{0, 5, 3}, {0, 2, 5}, {0, 4, 2}, {0, 3, 4}, {1, 3, 5}, {1, 5, 2}, {1, 2, 4}, {1, 4, 3}};
  ASSERT_GT(analyze_mesh(tip).signed_volume, 0);
  const std::vector<std::pair<std::string, TriangleMesh>> placed = {{"cube", make_box({5, 5, 0}, {35, 35, 20})}, {"tip", tip}};
  std::string config;
  for (const std::string& line : {std::string("; bed_shape = 0x0,215x0,215x215,0x215"), std::string("; support_material = 0"),
                                  std::string("; filament_diameter = 2.85"), std::string("; filament_density = 1.24")})
    config += line + "\n";
  const fs::path d = fs::temp_directory_path() / "zomefab_plate_supports_test";
  fs::create_directories(d);
  auto without = plate_3mf(placed, config);
  auto with = plate_3mf(placed, config, {{}, {{"support_material", "1"}}});
  ASSERT_TRUE(without.ok() && with.ok());
  EXPECT_NE(with->find("Metadata/Slic3r_PE_model.config"), std::string::npos);
  auto back = read_3mf_objects(*with);
  ASSERT_TRUE(back.ok() && back->size() == 2u);
  EXPECT_EQ((*back)[1].second.triangles.size(), 8u);
  std::ofstream(d / "without.3mf", std::ios::binary) << *without;
  std::ofstream(d / "with.3mf", std::ios::binary) << *with;
  EXPECT_FALSE(slice_file(*slicer, d / "without.3mf", {}, d / "without.gcode", 2.85, 1.24, true).ok());
  auto sliced = slice_file(*slicer, d / "with.3mf", {}, d / "with.gcode", 2.85, 1.24, true);
  ASSERT_TRUE(sliced.ok()) << sliced.error().message;
  EXPECT_GT(sliced->support_g, 0.0);
  // Both objects printed: more filament than the cube alone (18 cm³ at 20 % infill is well
  // over 2 g, the octahedron 4.5 cm³).
  EXPECT_GT(sliced->filament_g, 5.0);
  fs::remove_all(d);
  EXPECT_FALSE(plate_3mf(placed, config, {{}}).ok());  // settings for one object of two
}

}  // namespace
}  // namespace zomefab
