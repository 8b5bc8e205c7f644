// Costs and savings (costs.hpp).
#include "zomefab/costs.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace zomefab {

Result<ZomePrices> read_zome_prices(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return make_error(ErrorCode::kIo, fmt::format("cannot read the price file {}", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  ZomePrices prices;
  prices.usd.clear();
  prices.source = path.filename().string();
  const auto set = [&](const std::string& part, double usd, const std::string& where) -> Status {
    if (!(usd >= 0) || usd > 1e4) return make_error(ErrorCode::kInvalidArgument, fmt::format("{}: price {} for {} is not 0-10000 USD", where, usd, part));
    if (part == "*") prices.default_usd = usd;
    else prices.usd[part] = usd;
    return {};
  };
  if (path.extension() == ".json") {
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object())
      return make_error(ErrorCode::kFormat, fmt::format("{}: not a JSON object of part prices", path.string()));
    for (const auto& [part, value] : j.items()) {
      if (!value.is_number()) return make_error(ErrorCode::kFormat, fmt::format("{}: the price of {} is not a number", path.string(), part));
      if (Status s = set(part, value.get<double>(), path.string()); !s) return s.error();
    }
    return prices;
  }
  std::istringstream lines(text);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    const std::string where = fmt::format("{} line {}", path.string(), n);
    if (comma == std::string::npos) return make_error(ErrorCode::kFormat, where + ": expected part,usd");
    const std::string part = line.substr(0, comma);
    double usd = 0;
    try {
      std::size_t used = 0;
      usd = std::stod(line.substr(comma + 1), &used);
      if (line.find_first_not_of(' ', comma + 1 + used) != std::string::npos) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      if (n == 1) continue;  // a header line
      return make_error(ErrorCode::kFormat, where + ": the price is not a number");
    }
    if (Status s = set(part, usd, where); !s) return s.error();
  }
  return prices;
}

ZomeCost zome_cost(const std::map<std::string, int>& counts, int pieces, const ZomePrices& prices, const AssemblyRates& rates) {
  ZomeCost c;
  for (const auto& [part, count] : counts) {
    (part == "ball" ? c.balls : c.struts) += count;
    c.parts_usd += count * prices.price(part);
  }
  c.assembly_hours = (c.balls + c.struts + pieces) * rates.seconds_per_item / 3600.0;
  return c;
}

double saving_pct(double ours, double baseline) { return baseline > 0 ? 100.0 * (1.0 - ours / baseline) : 0.0; }

SavingsSummary summarize(const PrintTotals& zomefab, const PrintTotals& solid, const PrintTotals& infill20, const ZomeCost& zome) {
  SavingsSummary s;
  s.zomefab = zomefab;
  s.solid = solid;
  s.infill20 = infill20;
  s.zome = zome;
  s.zomefab_cost_usd = zomefab.filament_usd + zome.parts_usd;
  const auto against = [&](const PrintTotals& b) {
    SavingsSummary::Savings v;
    v.filament_pct = saving_pct(zomefab.filament_g, b.filament_g);
    v.hours_pct = saving_pct(zomefab.hours, b.hours);
    v.cost_pct = saving_pct(s.zomefab_cost_usd, b.filament_usd);
    return v;
  };
  s.vs_solid = against(solid);
  s.vs_infill20 = against(infill20);
  return s;
}

nlohmann::json print_totals_json(const PrintTotals& t) {
  return {{"parts", t.parts}, {"filament_g", t.filament_g}, {"support_g", t.support_g}, {"hours", t.hours}, {"filament_usd", t.filament_usd}};
}

nlohmann::json savings_json(const SavingsSummary& s) {
  const auto sv = [](const SavingsSummary::Savings& v) {
    return nlohmann::json{{"filament_pct", v.filament_pct}, {"hours_pct", v.hours_pct}, {"cost_pct", v.cost_pct}};
  };
  return {{"zomefab_cost_usd", s.zomefab_cost_usd}, {"vs_solid", sv(s.vs_solid)}, {"vs_infill20", sv(s.vs_infill20)}};
}

}  // namespace zomefab
