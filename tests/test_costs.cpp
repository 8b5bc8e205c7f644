// Costs and savings (costs.hpp), against figures computed by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "zomefab/costs.hpp"

namespace zomefab {
namespace {

namespace fs = std::filesystem;

TEST(Costs, SummaryArithmeticByHand) {
  // ZomeFab 600 g, 30 h, 15 USD of filament; solid 4000 g, 200 h, 100 USD; 20 % 1500 g, 60 h, 37.5 USD.
  const PrintTotals ours{12, 600, 200, 30, 15}, solid{4, 4000, 50, 200, 100}, infill{4, 1500, 50, 60, 37.5};
  ZomeCost zome;
  zome.parts_usd = 45;
  const SavingsSummary s = summarize(ours, solid, infill, zome);
  EXPECT_DOUBLE_EQ(s.zomefab_cost_usd, 60.0);                 // 15 + 45
  EXPECT_DOUBLE_EQ(s.vs_solid.filament_pct, 85.0);            // 1 - 600/4000
  EXPECT_DOUBLE_EQ(s.vs_solid.hours_pct, 85.0);               // 1 - 30/200
  EXPECT_DOUBLE_EQ(s.vs_solid.cost_pct, 40.0);                // 1 - 60/100
  EXPECT_DOUBLE_EQ(s.vs_infill20.filament_pct, 60.0);         // 1 - 600/1500
  EXPECT_DOUBLE_EQ(s.vs_infill20.hours_pct, 50.0);            // 1 - 30/60
  EXPECT_DOUBLE_EQ(s.vs_infill20.cost_pct, -60.0);            // 1 - 60/37.5: dearer, the Zome parts
  EXPECT_DOUBLE_EQ(saving_pct(5, 0), 0.0);
  const auto j = savings_json(s);
  EXPECT_DOUBLE_EQ(j["vs_infill20"]["hours_pct"].get<double>(), 50.0);
}

TEST(Costs, ZomePartsAndAssemblyTime) {
  ZomePrices prices;
  // The default: the paper's Moai, $70.57 for its 73 balls and 112 struts.
  const ZomeCost moai = zome_cost({{"ball", 73}, {"B0", 112}}, 11, prices);
  EXPECT_NEAR(moai.parts_usd, 70.57, 1e-9);
  EXPECT_EQ(moai.balls, 73);
  EXPECT_EQ(moai.struts, 112);
  EXPECT_NEAR(moai.assembly_hours, 2.75, 1e-9);  // the paper's 2.5-3 h
  prices.usd["ball"] = 0.5;
  prices.default_usd = 0.25;
  const ZomeCost c = zome_cost({{"ball", 10}, {"B0", 4}, {"Y1", 6}}, 2, prices);
  EXPECT_DOUBLE_EQ(c.parts_usd, 10 * 0.5 + 10 * 0.25);
}

TEST(Costs, PriceFiles) {
  const fs::path d = fs::temp_directory_path() / "zomefab_costs_test";
  fs::create_directories(d);
  std::ofstream(d / "p.csv") << "part,usd\nball,0.45\n*,0.30\nB2,0.60\n";
  auto csv = read_zome_prices(d / "p.csv");
  ASSERT_TRUE(csv.ok()) << csv.error().message;
  EXPECT_DOUBLE_EQ(csv->price("ball"), 0.45);
  EXPECT_DOUBLE_EQ(csv->price("B2"), 0.60);
  EXPECT_DOUBLE_EQ(csv->price("R0"), 0.30);
  std::ofstream(d / "p.json") << R"({"ball": 1.5, "*": 0.2})";
  auto json = read_zome_prices(d / "p.json");
  ASSERT_TRUE(json.ok()) << json.error().message;
  EXPECT_DOUBLE_EQ(json->price("ball"), 1.5);
  EXPECT_DOUBLE_EQ(json->price("Y0"), 0.2);
  std::ofstream(d / "bad.csv") << "part,usd\nball,cheap\n";
  auto bad = read_zome_prices(d / "bad.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("line 2"), std::string::npos) << bad.error().message;
  std::ofstream(d / "neg.json") << R"({"ball": -1})";
  EXPECT_FALSE(read_zome_prices(d / "neg.json").ok());
  EXPECT_FALSE(read_zome_prices(d / "missing.csv").ok());
  fs::remove_all(d);
}

}  // namespace
}  // namespace zomefab
