// The parts list of a frame and the kits that cover it (bom.csv, bom.json). src/io/bom.cpp.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "zomefab/frame.hpp"

namespace zomefab {

// Parts list.
struct BomLine {
  std::string part;  // "ball", "B0", ...
  int count = 0;
  double unit_weight_g = 0;
};
struct KitCoverage {
  std::string kit;
  int kits_needed = 0;  // how many of this kit cover the whole frame
  std::vector<std::pair<std::string, int>> missing_from_one;  // what one kit lacks
};
struct Bom {
  std::vector<BomLine> lines;  // ball first, then struts in catalogue order; zero counts omitted
  double total_weight_g = 0;
  int balls = 0, struts = 0;
  std::vector<KitCoverage> kits;  // Basic and Creator 1
};
Bom compute_bom(const Frame& frame);
std::string bom_csv(const Bom& bom);
nlohmann::json bom_json(const Bom& bom);

}  // namespace zomefab
