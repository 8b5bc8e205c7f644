#include <cmath>

#include "zomefab/zome.hpp"

namespace zomefab {

namespace {

// Part weights in grams (zome-system.md: ZometoolConstructor / ZomeFab authors). Size 3 and R00
// have no published weight; they are scaled from the neighbouring sizes by length (estimates).
double part_weight(Color c, int size) {
  static const double blue[] = {1.7, 3.0, 4.9, 7.9};
  static const double yellow[] = {1.7, 2.9, 4.8, 7.7};
  static const double red[] = {1.8, 3.1, 5.1, 8.2};
  if (size < 0) return 1.2;  // R00
  const double* w = c == Color::kBlue ? blue : c == Color::kYellow ? yellow : red;
  return w[size];
}

std::string part_name(Color c, int size) {
  const char letter = c == Color::kBlue ? 'B' : c == Color::kYellow ? 'Y' : 'R';
  return size < 0 ? std::string(1, letter) + "00" : std::string(1, letter) + std::to_string(size);
}

StrutPart make_part(Color c, int size) {
  // vector = axis × factor: blue and red φ^(k+2), yellow φ^(k+1) (R00 is k = -1).
  const int power = c == Color::kYellow ? size + 1 : size + 2;
  const Golden factor = Golden::phi_pow(power);
  // Length from any hole of this colour: all have the same |axis|.
  double axis_len = 0;
  for (const Hole& h : holes())
    if (h.color == c) {
      axis_len = h.axis.to_double().norm();
      break;
    }
  return StrutPart{c, size, part_name(c, size), factor, axis_len * factor.to_double() * kMmPerUnit,
                   part_weight(c, size)};
}

}  // namespace

const std::vector<StrutPart>& all_parts() {
  static const std::vector<StrutPart> parts = [] {
    std::vector<StrutPart> p;
    for (int s = 0; s <= 3; ++s) p.push_back(make_part(Color::kBlue, s));
    for (int s = 0; s <= 3; ++s) p.push_back(make_part(Color::kYellow, s));
    for (int s = -1; s <= 3; ++s) p.push_back(make_part(Color::kRed, s));
    return p;
  }();
  return parts;
}

std::vector<StrutPart> catalogue(const CatalogueOptions& options) {
  std::vector<StrutPart> out;
  for (const StrutPart& p : all_parts()) {
    if (p.size == 3 && !options.size3) continue;
    if (p.size < 0 && !options.r00) continue;
    out.push_back(p);
  }
  return out;
}

std::optional<StrutPart> find_part(std::string_view name) {
  for (const StrutPart& p : all_parts())
    if (p.name == name) return p;
  return std::nullopt;
}

std::optional<StrutPart> find_part(Color color, int size) {
  for (const StrutPart& p : all_parts())
    if (p.color == color && p.size == size) return p;
  return std::nullopt;
}

GVec3 strut_vector(int hole_index, const StrutPart& part) { return part.factor * hole(hole_index).axis; }

std::optional<StrutMatch> match_strut(const GVec3& delta, std::span<const StrutPart> parts) {
  const auto h = hole_along(delta);
  if (!h) return std::nullopt;
  const Hole& hl = hole(*h);
  for (const StrutPart& p : parts)
    if (p.color == hl.color && p.factor * hl.axis == delta) return StrutMatch{*h, p};
  return std::nullopt;
}

std::optional<StrutMatch> match_strut(const GVec3& delta) { return match_strut(delta, all_parts()); }

const std::vector<Kit>& kits() {
  static const std::vector<Kit> k = {
      {"basic", 30, {{"B0", 15}, {"B1", 15}, {"B2", 15}, {"Y0", 10}, {"Y1", 10}, {"Y2", 10}, {"R0", 6}, {"R1", 6}, {"R2", 6}}},
      {"creator1", 60, {{"B0", 30}, {"B1", 30}, {"B2", 30}, {"Y0", 20}, {"Y1", 20}, {"Y2", 20}, {"R0", 12}, {"R1", 12}, {"R2", 12}}},
  };
  return k;
}

std::optional<Kit> find_kit(std::string_view name) {
  for (const Kit& k : kits())
    if (k.name == name) return k;
  return std::nullopt;
}

}  // namespace zomefab
