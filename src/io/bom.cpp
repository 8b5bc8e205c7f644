// Parts list: counts, weights and how many of each Zometool kit the frame needs.
#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "zomefab/bom.hpp"

namespace zomefab {

namespace {

int kit_count(const Kit& kit, const std::string& part) {
  if (part == "ball") return kit.balls;
  for (const auto& [name, n] : kit.struts)
    if (name == part) return n;
  return 0;
}

std::string number(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }

}  // namespace

Bom compute_bom(const Frame& frame) {
  Bom bom;
  bom.balls = static_cast<int>(frame.balls.size());
  bom.struts = static_cast<int>(frame.struts.size());
  // The ball row is always present (it may be 0 for an empty frame); strut rows only when used.
  bom.lines.push_back({"ball", bom.balls, kBallWeightG});
  const auto counts = frame.part_counts();
  for (const StrutPart& p : all_parts())
    if (auto it = counts.find(p.name); it != counts.end() && it->second > 0)
      bom.lines.push_back({p.name, it->second, p.weight_g});
  for (const BomLine& l : bom.lines) bom.total_weight_g += l.count * l.unit_weight_g;

  for (const Kit& kit : kits()) {
    KitCoverage c;
    c.kit = kit.name;
    c.kits_needed = 0;
    for (const BomLine& l : bom.lines) {
      if (l.count <= 0) continue;
      const int have = kit_count(kit, l.part);
      if (have < l.count) c.missing_from_one.emplace_back(l.part, l.count - have);
      if (have <= 0) {
        c.kits_needed = -1;  // no number of this kit provides this part
      } else if (c.kits_needed >= 0) {
        c.kits_needed = std::max(c.kits_needed, (l.count + have - 1) / have);
      }
    }
    bom.kits.push_back(std::move(c));
  }
  return bom;
}

std::string bom_csv(const Bom& bom) {
  std::string out = "part,color,size,count,unit_weight_g,total_weight_g,length_mm\n";
  int total = 0;
  for (const BomLine& l : bom.lines) {
    total += l.count;
    if (l.part == "ball") {
      out += fmt::format("ball,white,,{},{},{},\n", l.count, number(l.unit_weight_g, 2),
                         number(l.count * l.unit_weight_g, 2));
      continue;
    }
    const auto p = find_part(l.part);
    out += fmt::format("{},{},{},{},{},{},{}\n", l.part, p ? color_name(p->color) : "", p ? std::to_string(p->size) : "",
                       l.count, number(l.unit_weight_g, 2), number(l.count * l.unit_weight_g, 2),
                       p ? number(p->length_mm, 1) : "");
  }
  out += fmt::format("total,,,{},,{},\n", total, number(bom.total_weight_g, 2));
  return out;
}

nlohmann::json bom_json(const Bom& bom) {
  using nlohmann::json;
  json parts = json::array();
  for (const BomLine& l : bom.lines) {
    if (l.part == "ball") {
      parts.push_back({{"part", "ball"}, {"color", "white"}, {"size", nullptr}, {"count", l.count},
                       {"unit_weight_g", l.unit_weight_g}, {"length_mm", nullptr}});
      continue;
    }
    const auto p = find_part(l.part);
    parts.push_back({{"part", l.part},
                     {"color", p ? json(color_name(p->color)) : json(nullptr)},
                     {"size", p ? json(p->size) : json(nullptr)},
                     {"count", l.count},
                     {"unit_weight_g", l.unit_weight_g},
                     {"length_mm", p ? json(p->length_mm) : json(nullptr)}});
  }
  json kits_json = json::array();
  for (const KitCoverage& k : bom.kits) {
    json missing = json::object();
    for (const auto& [name, n] : k.missing_from_one) missing[name] = n;
    kits_json.push_back({{"kit", k.kit},
                         {"kits_needed", k.kits_needed},
                         {"covers", k.missing_from_one.empty()},
                         {"missing_from_one_kit", missing}});
  }
  return {{"balls", bom.balls},
          {"struts", bom.struts},
          {"total_weight_g", bom.total_weight_g},
          {"parts", parts},
          {"kits", kits_json}};
}

}  // namespace zomefab
