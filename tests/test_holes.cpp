#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "zomefab/zome.hpp"

using namespace zomefab;

namespace {

// Twice a rational like "1/2" or "-1" as an integer.
std::int64_t twice(const std::string& t) {
  const auto slash = t.find('/');
  if (slash == std::string::npos) return 2 * std::stoll(t);
  const std::int64_t num = std::stoll(t.substr(0, slash)), den = std::stoll(t.substr(slash + 1));
  EXPECT_EQ((2 * num) % den, 0);
  return 2 * num / den;
}

struct CsvHole {
  std::string orbit;
  int index;
  GVec3 twice_normal;
  Eigen::Vector3d unit;
};

std::vector<CsvHole> read_reference_holes() {
  std::ifstream in(ZOMEFAB_SHARED_DIR "/reference/zome-holes.csv");
  EXPECT_TRUE(in.good()) << "cannot open zome-holes.csv";
  std::vector<CsvHole> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("orbit", 0) == 0) continue;
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    std::stringstream ns(cols[2]);
    std::string t[6];
    for (auto& x : t) ns >> x;
    out.push_back({cols[0], std::stoi(cols[1]),
                   GVec3{{twice(t[0]), twice(t[1])}, {twice(t[2]), twice(t[3])}, {twice(t[4]), twice(t[5])}},
                   {std::stod(cols[3]), std::stod(cols[4]), std::stod(cols[5])}});
  }
  return out;
}

GVec3 twice_normal(const Hole& h) { return h.color == Color::kBlue ? h.axis : Golden{2, 0} * h.axis; }

}  // namespace

TEST(Holes, SixtyTwoDistinctClosedUnderNegation) {
  ASSERT_EQ(holes().size(), 62u);
  std::set<GVec3> axes;
  int blue = 0, yellow = 0, red = 0;
  for (const Hole& h : holes()) {
    axes.insert(h.axis);
    blue += h.color == Color::kBlue;
    yellow += h.color == Color::kYellow;
    red += h.color == Color::kRed;
    EXPECT_EQ(hole(h.opposite).axis, -h.axis);
    EXPECT_EQ(hole(h.opposite).opposite, h.index);
    EXPECT_EQ(hole(h.opposite).color, h.color);
  }
  EXPECT_EQ(axes.size(), 62u);
  EXPECT_EQ(blue, 30);
  EXPECT_EQ(yellow, 20);
  EXPECT_EQ(red, 12);
}

TEST(Holes, MatchTheReferenceTableExactly) {
  const auto ref = read_reference_holes();
  ASSERT_EQ(ref.size(), 62u);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Hole& h = hole(static_cast<int>(i));
    EXPECT_EQ(color_name(h.color), ref[i].orbit);
    EXPECT_EQ(h.vzome_index, ref[i].index);
    EXPECT_EQ(twice_normal(h), ref[i].twice_normal) << i;
    EXPECT_LT((h.unit - ref[i].unit).norm(), 1e-5) << i;
  }
}

TEST(Holes, DirectionSetsOfTheZomeSystem) {
  // zome-system.md: blue ±x,±y,±z and cyclic permutations of (±1/2, ±φ/2, ±1/(2φ));
  // yellow (±φ,±φ,±φ) and cyclic permutations of (±φ², 0, ±1); red cyclic permutations of (±φ, ±1, 0).
  // Built here independently, as twice the normal.
  const Golden zero{0, 0}, two{2, 0}, two_phi{0, 2}, two_phi2{2, 2};
  std::set<GVec3> blue, yellow, red;
  const auto cyc = [](std::set<GVec3>& s, Golden a, Golden b, Golden c) {
    s.insert({a, b, c});
    s.insert({b, c, a});
    s.insert({c, a, b});
  };
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) {
        const Golden gx{sx, 0}, gy{sy, 0}, gz{sz, 0};
        cyc(blue, gx * two, zero, zero);
        cyc(blue, gx * Golden{1, 0}, gy * Golden{0, 1}, gz * Golden{-1, 1});  // 2 × (1/2, φ/2, 1/(2φ))
        yellow.insert({gx * two_phi, gy * two_phi, gz * two_phi});
        cyc(yellow, gx * two_phi2, zero, gz * two);
        cyc(red, gx * two_phi, gy * two, zero);
      }
  std::set<GVec3> got_blue, got_yellow, got_red;
  for (const Hole& h : holes())
    (h.color == Color::kBlue ? got_blue : h.color == Color::kYellow ? got_yellow : got_red).insert(twice_normal(h));
  EXPECT_EQ(got_blue, blue);
  EXPECT_EQ(got_yellow, yellow);
  EXPECT_EQ(got_red, red);
}

TEST(Holes, BlueAnglesAreTheKnownSet) {
  std::set<int> angles;
  for (const Hole& a : holes())
    for (const Hole& b : holes())
      if (a.color == Color::kBlue && b.color == Color::kBlue && a.index != b.index)
        angles.insert(static_cast<int>(std::lround(std::acos(std::clamp(a.unit.dot(b.unit), -1.0, 1.0)) * 180 / std::numbers::pi)));
  EXPECT_EQ(angles, (std::set<int>{36, 60, 72, 90, 108, 120, 144, 180}));
}

TEST(Holes, AxisLengthsPerColour) {
  for (const Hole& h : holes()) {
    const double n = h.axis.to_double().norm();
    if (h.color == Color::kBlue) EXPECT_NEAR(n, 2.0, 1e-12);
    if (h.color == Color::kYellow) EXPECT_NEAR(n, std::sqrt(3.0) * kPhi, 1e-12);
    if (h.color == Color::kRed) EXPECT_NEAR(n, std::sqrt(kPhi + 2), 1e-12);
  }
}

TEST(Holes, HoleAlongFindsEveryDirectionAtAnyScale) {
  for (const Hole& h : holes()) {
    EXPECT_EQ(hole_along(h.axis), h.index);
    EXPECT_EQ(hole_along(Golden::phi_pow(3) * h.axis), h.index);
    EXPECT_EQ(hole_along(-h.axis), h.opposite);
  }
  EXPECT_FALSE(hole_along(GVec3{{1, 0}, {1, 0}, {0, 0}}).has_value());  // 45° is no Zome direction
  EXPECT_FALSE(hole_along(GVec3{}).has_value());
}
