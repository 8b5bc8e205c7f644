// What a build costs and saves (the paper's Table 2): the Zome parts priced, the time to put the
// frame and pieces together, and ZomeFab's print against the usual ways of printing the model.
// Pure arithmetic on figures the slicer gave; src/fab/costs.cpp.
#pragma once
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "zomefab/status.hpp"

namespace zomefab {

// Retail prices of Zome parts, USD each. Zometool publishes no per-part price list
// (paper-notes.md), so the default is derived from the paper's one costed build: $70.57 for the
// Moai's 73 balls and 112 struts, $0.38 a part, for every part. `--zome-prices FILE` overrides it.
struct ZomePrices {
  double default_usd = 70.57 / 185.0;
  std::map<std::string, double> usd;  // "ball", "B0", ... when different from default_usd
  std::string source = "the paper's Moai: $70.57 for 73 balls and 112 struts, $0.38 a part";
  double price(const std::string& part) const {
    const auto it = usd.find(part);
    return it == usd.end() ? default_usd : it->second;
  }
};

// A CSV (`part,usd` lines, a header line allowed; part "*" sets the default) or JSON
// ({"ball": 0.5, "*": 0.4}) price file. Errors name the line.
Result<ZomePrices> read_zome_prices(const std::filesystem::path& path);

// Hand assembly: the paper built the Moai's frame (185 parts) and its 11 pieces in 2.5-3 h, about
// 50 s an item; the estimate is that rate times balls + struts + pieces.
struct AssemblyRates {
  double seconds_per_item = 2.75 * 3600 / (185 + 11);
};

struct ZomeCost {
  int balls = 0, struts = 0;
  double parts_usd = 0;
  double assembly_hours = 0;
};
// `counts`: part name -> count, as in bom.json's "parts" ("ball" for the balls).
ZomeCost zome_cost(const std::map<std::string, int>& counts, int pieces, const ZomePrices& prices, const AssemblyRates& rates = {});

// One way of printing the model, summed over its files.
struct PrintTotals {
  int parts = 0;            // files sliced (pieces, or the baseline's cut parts)
  double filament_g = 0, support_g = 0, hours = 0;
  double filament_usd = 0;  // filament_g at the price per kg
};

// Per cent saved by `ours` against `baseline` (positive: less): 100 (1 - ours / baseline); 0
// when the baseline is 0.
double saving_pct(double ours, double baseline);

// The summary table: ZomeFab (print + Zome parts) against the solid and the 20 % infill prints.
struct SavingsSummary {
  PrintTotals zomefab, solid, infill20;
  ZomeCost zome;
  double zomefab_cost_usd = 0;  // filament + Zome parts (bought once: the frame is taken apart after)
  struct Savings {
    double filament_pct = 0, hours_pct = 0, cost_pct = 0;
  } vs_solid, vs_infill20;
};
SavingsSummary summarize(const PrintTotals& zomefab, const PrintTotals& solid, const PrintTotals& infill20, const ZomeCost& zome);

nlohmann::json print_totals_json(const PrintTotals& t);
nlohmann::json savings_json(const SavingsSummary& s);

}  // namespace zomefab
