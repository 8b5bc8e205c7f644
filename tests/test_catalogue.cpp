#include <gtest/gtest.h>

#include <map>

#include "zomefab/zome.hpp"

using namespace zomefab;

TEST(Catalogue, DefaultPartsAreTheRetailOnes) {
  std::vector<std::string> names;
  for (const auto& p : catalogue()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"B0", "B1", "B2", "Y0", "Y1", "Y2", "R00", "R0", "R1", "R2"}));
  EXPECT_EQ(catalogue({.size3 = true, .r00 = false}).size(), 12u);
}

TEST(Catalogue, LengthsMatchTheReferenceTable) {
  // zome-system.md, centre to centre, mm (one decimal).
  const std::map<std::string, double> mm = {{"R00", 27.2}, {"B0", 46.3}, {"R0", 44.0}, {"Y0", 40.1}, {"B1", 74.9},
                                            {"R1", 71.2},  {"Y1", 64.8}, {"B2", 121.1}, {"R2", 115.2}, {"Y2", 104.9},
                                            {"B3", 196.0}, {"R3", 186.4}, {"Y3", 169.7}};
  for (const auto& [name, len] : mm) {
    const auto p = find_part(name);
    ASSERT_TRUE(p) << name;
    EXPECT_NEAR(p->length_mm, len, 0.051) << name;
  }
}

TEST(Catalogue, VzomeLenAttributes) {
  // vZome's len values (a b) with its normals: blue 2 2, 2 4, 4 6, 6 10; red 1 1, 1 2, 2 3, 3 5;
  // yellow 0 1, 1 1, 1 2, 2 3. Our vector = axis × factor, where blue's axis is twice vZome's normal.
  const std::map<std::string, Golden> len = {{"B0", {2, 2}}, {"B1", {2, 4}}, {"B2", {4, 6}}, {"B3", {6, 10}},
                                             {"R0", {1, 1}}, {"R1", {1, 2}}, {"R2", {2, 3}}, {"R3", {3, 5}},
                                             {"Y0", {0, 1}}, {"Y1", {1, 1}}, {"Y2", {1, 2}}, {"Y3", {2, 3}}};
  for (const auto& [name, l] : len) {
    const auto p = find_part(name);
    ASSERT_TRUE(p);
    const Golden vzome_factor = p->color == Color::kBlue ? Golden{2, 0} * p->factor : p->factor;
    EXPECT_EQ(vzome_factor, l) << name;
  }
}

TEST(Catalogue, SizeKPlusOneIsKPlusKMinusOne) {
  for (const Hole& h : holes()) {
    const char c = h.color == Color::kBlue ? 'B' : h.color == Color::kYellow ? 'Y' : 'R';
    for (int k = 1; k <= 2; ++k) {
      const auto big = find_part(std::string(1, c) + std::to_string(k + 1));
      const auto mid = find_part(std::string(1, c) + std::to_string(k));
      const auto small = find_part(std::string(1, c) + std::to_string(k - 1));
      EXPECT_EQ(strut_vector(h.index, *big), strut_vector(h.index, *mid) + strut_vector(h.index, *small));
    }
  }
  // R00 = R0 / φ, and R1 = R0 + R00.
  const Hole& red = hole(50);
  ASSERT_EQ(red.color, Color::kRed);
  EXPECT_EQ(Golden::phi() * strut_vector(50, *find_part("R00")), strut_vector(50, *find_part("R0")));
  EXPECT_EQ(strut_vector(50, *find_part("R1")), strut_vector(50, *find_part("R0")) + strut_vector(50, *find_part("R00")));
}

TEST(Catalogue, MatchStrutRecoversEveryHoleAndPart) {
  int matched = 0;
  for (const Hole& h : holes())
    for (const StrutPart& p : all_parts()) {
      if (p.color != h.color) continue;
      const auto m = match_strut(strut_vector(h.index, p));
      ASSERT_TRUE(m);
      EXPECT_EQ(m->hole, h.index);
      EXPECT_EQ(m->part.name, p.name);
      ++matched;
    }
  EXPECT_EQ(matched, 30 * 4 + 20 * 4 + 12 * 5);
  // Not struts: a blue direction at a non-strut length, a sum of two different directions.
  EXPECT_FALSE(match_strut(GVec3{{2, 0}, {0, 0}, {0, 0}}));  // blue at length 2 units
  EXPECT_FALSE(match_strut(strut_vector(0, *find_part("B0")) + strut_vector(1, *find_part("B0"))));
  // Restricted to retail parts, B3 is not matched.
  EXPECT_FALSE(match_strut(strut_vector(0, *find_part("B3")), catalogue()));
}

TEST(Catalogue, StrutEndsStayOnTheIntegerLattice) {
  // Every strut vector is integral by construction; check values for the +x blue B0: 2φ²·x.
  EXPECT_EQ(strut_vector(0, *find_part("B0")), (GVec3{{2, 2}, {0, 0}, {0, 0}}));
  EXPECT_EQ(strut_vector(0, *find_part("B1")), (GVec3{{2, 4}, {0, 0}, {0, 0}}));
}

TEST(Catalogue, WeightsAndKits) {
  EXPECT_DOUBLE_EQ(find_part("B0")->weight_g, 1.7);
  EXPECT_DOUBLE_EQ(find_part("R2")->weight_g, 5.1);
  EXPECT_DOUBLE_EQ(find_part("Y1")->weight_g, 2.9);
  const auto basic = find_kit("basic");
  ASSERT_TRUE(basic);
  EXPECT_EQ(basic->balls, 30);
  int struts = 0;
  for (const auto& [n, c] : basic->struts) struts += c;
  EXPECT_EQ(struts, 3 * 15 + 3 * 10 + 3 * 6);
  EXPECT_EQ(find_kit("creator1")->balls, 60);
  EXPECT_FALSE(find_kit("nope"));
}
