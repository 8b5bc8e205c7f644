// PrusaSlicer vendor bundles resolved into a configuration (src/fab/vendor_profile.cpp): the
// inheritance on a small hand-written bundle with exact expectations, then the real bundles
// Debian's PrusaSlicer installs and a real slice with the resolved Ender-3 profile.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "shapes.hpp"
#include "zomefab/slicer.hpp"
#include "zomefab/stl.hpp"

namespace zomefab {
namespace {

namespace fs = std::filesystem;

const char* kBundle = R"([vendor]
name = Test
config_version = 1.0

# a comment
[print:*common*]
perimeter_speed = 40
infill_speed = 60
compatible_printers_condition = nozzle_diameter[0]==0.4

[print:*fast*]
infill_speed = 100
top_solid_layers = 5

[print:*tall*]
inherits = *common*
external_perimeter_speed = 20

[print:0.20 mm FAST]
inherits = *tall*; *fast*
perimeter_speed = 50

[print:Loop A]
inherits = Loop B

[print:Loop B]
inherits = Loop A
)";

VendorBundle bundle() {
  std::istringstream in(kBundle);
  auto b = parse_vendor_bundle(in);
  EXPECT_TRUE(b.ok());
  return b.ok() ? *b : VendorBundle{};
}

TEST(VendorProfile, ParentsInOrderThenOwnKeys) {
  auto keys = resolve_preset(bundle(), "print:0.20 mm FAST");
  ASSERT_TRUE(keys.ok()) << keys.error().message;
  const std::map<std::string, std::string> want = {{"perimeter_speed", "50"},  // own, over *common*'s 40
                                                   {"infill_speed", "100"},    // *fast* after *tall* (from *common*: 60)
                                                   {"external_perimeter_speed", "20"},
                                                   {"top_solid_layers", "5"}};
  EXPECT_EQ(*keys, want);  // no "inherits", no "compatible_printers_condition"
}

TEST(VendorProfile, MissingPresetAndLoopAreErrors) {
  const VendorBundle b = bundle();
  EXPECT_FALSE(resolve_preset(b, "print:0.30 mm DRAFT").ok());
  auto loop = resolve_preset(b, "print:Loop A");
  ASSERT_FALSE(loop.ok());
  EXPECT_NE(loop.error().message.find("inherits from itself"), std::string::npos);
  std::istringstream broken("[print:x\nkey = 1\n");
  EXPECT_FALSE(parse_vendor_bundle(broken).ok());
}

TEST(VendorProfile, PrintersWithoutAProfileGetOurs) {
  for (const char* name : {"ultimaker3", "prusa-mk4", "bambu-x1"})
    EXPECT_FALSE(vendor_profile(Printer{name, Eigen::Vector3d(200, 200, 200)}, vendor_profiles_dir({})).ok()) << name;
  EXPECT_FALSE(vendor_profile(Printer{"ender3", Eigen::Vector3d(220, 220, 250)}, "/nonexistent").ok());
}

// The Ender-3's profile from Debian's bundle (scripts/setup.sh installs prusa-slicer): the
// vendor's speeds and G-code, the settings' bed, layers and infill over them, and PrusaSlicer
// slices a cube with it.
TEST(VendorProfile, RealEnder3ProfileSlices) {
  auto slicer = find_slicer({});
  ASSERT_TRUE(slicer.ok()) << slicer.error().message;
  const Printer ender{"ender3", Eigen::Vector3d(220, 220, 250)};
  auto profile = vendor_profile(ender, vendor_profiles_dir(*slicer));
  ASSERT_TRUE(profile.ok()) << profile.error().message;
  EXPECT_NE(profile->name.find("Creality Ender-3"), std::string::npos);
  EXPECT_EQ(profile->keys.count("inherits"), 0u);
  ASSERT_EQ(profile->keys.count("start_gcode"), 1u);  // the printer preset's, through *common*
  ASSERT_EQ(profile->keys.count("perimeter_speed"), 1u);
  PrintSettings s;
  const std::string ini = slicer_config(ender, s, 0.2, *profile);
  for (const std::string& line : std::vector<std::string>{"bed_shape = 0x0,220x0,220x220,0x220\n", "fill_density = 20%\n", "layer_height = 0.2\n",
                                 "use_relative_e_distances = 1\n", "perimeter_speed = " + profile->keys.at("perimeter_speed") + "\n"})
    EXPECT_NE(ini.find(line), std::string::npos) << line;
  EXPECT_EQ(ini.find("machine_max_jerk_z = 0.4,0.4"), std::string::npos);  // not the project's stock limits
  EXPECT_EQ(print_settings_json(s, ender, *profile)["profile"], profile->name);

  const fs::path d = fs::temp_directory_path() / "zomefab_vendor_profile_test";
  fs::create_directories(d);
  std::ofstream(d / "cube.stl", std::ios::binary) << stl_binary(test::make_box({0, 0, 0}, {20, 20, 20}));
  std::ofstream(d / "ender.ini") << ini;
  std::ofstream(d / "ours.ini") << slicer_config(ender, s, 0.2);
  auto vendor = slice_file(*slicer, d / "cube.stl", d / "ender.ini", d / "cube.gcode", 1.75, 1.24);
  ASSERT_TRUE(vendor.ok()) << vendor.error().message;
  auto ours = slice_file(*slicer, d / "cube.stl", d / "ours.ini", d / "cube.gcode", 1.75, 1.24);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  // The same part with the same layers and infill: nearly the same filament; another machine's
  // speeds and limits: another time.
  EXPECT_NEAR(vendor->filament_g, ours->filament_g, 0.1 * ours->filament_g);
  EXPECT_GT(std::abs(vendor->hours - ours->hours), 0.005 * ours->hours);
  fs::remove_all(d);
}

}  // namespace
}  // namespace zomefab
