// The Zometool system: the 62 holes of a ball, the strut catalogue, physical sizes.
// Facts from ../shared/reference/zome-system.md (vZome's IcosahedralSymmetry and RealZomeScaling).
#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "zomefab/golden.hpp"

namespace zomefab {

// 1 vZome unit in millimetres (ball 2 units = 17.673 mm across its blue faces).
inline constexpr double kMmPerUnit = 8.8365;

enum class Color { kBlue = 0, kYellow = 1, kRed = 2 };
inline constexpr int kHoleCount = 62;

const char* color_name(Color c);  // "blue", "yellow", "red"
std::optional<Color> parse_color(std::string_view name);

// One hole of a ball: an exact direction shared by every ball of a model.
struct Hole {
  int index;            // 0..61: blue 0-29, yellow 30-49, red 50-61
  Color color;
  GVec3 axis;           // integral vector along the hole: 2 × vZome's normal for blue (whose
                        // normals have halves), the normal itself for yellow and red
  Eigen::Vector3d unit; // unit vector along the hole axis
  int opposite;         // index of the hole pointing the other way
  int vzome_index;      // vZome's StrutCreation index for this direction (zome-holes.csv)
};

// The 62 holes, blue first, in a fixed order (see holes.cpp for how it is built).
std::span<const Hole> holes();
const Hole& hole(int index);
// The hole whose direction is parallel (same sense) to v, if any. Exact.
std::optional<int> hole_along(const GVec3& v);

// Strut sizes: 0, 1, 2 are retail; 3 is no longer sold; -1 is the short red R00.
struct StrutPart {
  Color color;
  int size;               // -1 (R00), 0, 1, 2, 3
  std::string name;       // "B0", "Y1", "R00", ...
  Golden factor;          // strut vector = hole.axis × factor: φ^(k+2) blue/red, φ^(k+1) yellow
  double length_mm;       // centre-to-centre, ball to ball
  double weight_g;
};

struct CatalogueOptions {
  bool size3 = false;  // B3, Y3, R3: discontinued
  bool r00 = true;     // the short red
};

// The parts the frame may use, in a fixed order: blue, yellow, red; by size.
std::vector<StrutPart> catalogue(const CatalogueOptions& options = {});
// Every part that exists (including size 3), for reading and validating files.
const std::vector<StrutPart>& all_parts();
std::optional<StrutPart> find_part(std::string_view name);
std::optional<StrutPart> find_part(Color color, int size);

// The exact vector of a strut of `part` leaving through `hole_index` (colours must match).
GVec3 strut_vector(int hole_index, const StrutPart& part);

// What strut a ball-to-ball vector is, if it is one: the hole at the start ball and the part.
struct StrutMatch {
  int hole;       // hole at the start; the end ball uses hole(hole).opposite
  StrutPart part;
};
std::optional<StrutMatch> match_strut(const GVec3& delta, std::span<const StrutPart> parts);
std::optional<StrutMatch> match_strut(const GVec3& delta);  // against all_parts()

// Physical part geometry used for collision and clearance tests (millimetres).
struct PartGeometry {
  double ball_radius = 9.4;  // outer vertices ~18.8 mm across: a bounding sphere
  // Strut shafts as capsules with the circumradius of the cross-section:
  double blue_radius = 3.21;    // golden rectangle 5.46 × 3.38: half diagonal
  double yellow_radius = 3.16;  // equilateral triangle, side 5.46
  double red_radius = 2.88;     // regular pentagon, side 3.38
  double clearance = 1.0;       // extra gap between parts that do not touch
  double strut_radius(Color c) const {
    return c == Color::kBlue ? blue_radius : c == Color::kYellow ? yellow_radius : red_radius;
  }
};

// Zometool's kits (zome-system.md): counts per part name and balls.
struct Kit {
  std::string name;
  int balls = 0;
  std::vector<std::pair<std::string, int>> struts;
};
const std::vector<Kit>& kits();
std::optional<Kit> find_kit(std::string_view name);
inline constexpr double kBallWeightG = 3.0;

}  // namespace zomefab
