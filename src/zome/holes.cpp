#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "zomefab/zome.hpp"

namespace zomefab {

namespace {

struct HoleRow {
  Color color;
  int vzome_index;
  std::array<std::int64_t, 6> twice_normal;  // 2 × vZome's Axis.normal(), as a b per coordinate
};

// The 62 directions exactly as vZome's core gives them (../shared/reference/zome-holes.csv),
// doubled so that the blue halves are integers. Row order is the hole index.
constexpr HoleRow kRows[kHoleCount] = {
    {Color::kBlue, 0, {2, 0, 0, 0, 0, 0}},
    {Color::kBlue, 1, {0, 0, 2, 0, 0, 0}},
    {Color::kBlue, 2, {0, 0, 0, 0, 2, 0}},
    {Color::kBlue, 3, {0, 1, -1, 1, -1, 0}},
    {Color::kBlue, 4, {-1, 0, 0, 1, -1, 1}},
    {Color::kBlue, 5, {-1, 1, -1, 0, 0, 1}},
    {Color::kBlue, 6, {1, 0, 0, 1, 1, -1}},
    {Color::kBlue, 7, {1, -1, 1, 0, 0, 1}},
    {Color::kBlue, 8, {0, 1, 1, -1, 1, 0}},
    {Color::kBlue, 9, {1, 0, 0, 1, -1, 1}},
    {Color::kBlue, 10, {-1, 1, 1, 0, 0, 1}},
    {Color::kBlue, 11, {0, 1, -1, 1, 1, 0}},
    {Color::kBlue, 16, {0, 0, -2, 0, 0, 0}},
    {Color::kBlue, 17, {0, 0, 0, 0, -2, 0}},
    {Color::kBlue, 19, {-1, 0, 0, -1, 1, -1}},
    {Color::kBlue, 20, {-1, 1, 1, 0, 0, -1}},
    {Color::kBlue, 21, {1, 0, 0, -1, -1, 1}},
    {Color::kBlue, 22, {1, -1, -1, 0, 0, -1}},
    {Color::kBlue, 24, {1, 0, 0, -1, 1, -1}},
    {Color::kBlue, 25, {-1, 1, -1, 0, 0, -1}},
    {Color::kBlue, 26, {0, 1, 1, -1, -1, 0}},
    {Color::kBlue, 30, {-2, 0, 0, 0, 0, 0}},
    {Color::kBlue, 33, {0, -1, 1, -1, -1, 0}},
    {Color::kBlue, 38, {0, -1, -1, 1, 1, 0}},
    {Color::kBlue, 39, {-1, 0, 0, -1, -1, 1}},
    {Color::kBlue, 40, {1, -1, -1, 0, 0, 1}},
    {Color::kBlue, 41, {0, -1, 1, -1, 1, 0}},
    {Color::kBlue, 54, {-1, 0, 0, 1, 1, -1}},
    {Color::kBlue, 55, {1, -1, 1, 0, 0, -1}},
    {Color::kBlue, 56, {0, -1, -1, 1, -1, 0}},
    {Color::kYellow, 0, {2, 2, 0, 0, -2, 0}},
    {Color::kYellow, 1, {-2, 0, 2, 2, 0, 0}},
    {Color::kYellow, 2, {0, 0, -2, 0, 2, 2}},
    {Color::kYellow, 3, {0, 2, 0, 2, 0, -2}},
    {Color::kYellow, 4, {0, -2, 0, 2, 0, 2}},
    {Color::kYellow, 5, {0, 2, 0, -2, 0, 2}},
    {Color::kYellow, 6, {2, 0, 2, 2, 0, 0}},
    {Color::kYellow, 7, {0, 0, 2, 0, 2, 2}},
    {Color::kYellow, 8, {2, 2, 0, 0, 2, 0}},
    {Color::kYellow, 9, {0, 2, 0, 2, 0, 2}},
    {Color::kYellow, 16, {-2, 0, -2, -2, 0, 0}},
    {Color::kYellow, 17, {0, 0, 2, 0, -2, -2}},
    {Color::kYellow, 19, {0, -2, 0, -2, 0, -2}},
    {Color::kYellow, 21, {2, 0, -2, -2, 0, 0}},
    {Color::kYellow, 22, {0, 0, -2, 0, -2, -2}},
    {Color::kYellow, 24, {0, 2, 0, -2, 0, -2}},
    {Color::kYellow, 30, {-2, -2, 0, 0, -2, 0}},
    {Color::kYellow, 38, {-2, -2, 0, 0, 2, 0}},
    {Color::kYellow, 39, {0, -2, 0, -2, 0, 2}},
    {Color::kYellow, 54, {0, -2, 0, 2, 0, -2}},
    {Color::kRed, 0, {0, 2, 2, 0, 0, 0}},
    {Color::kRed, 1, {0, 0, 0, 2, 2, 0}},
    {Color::kRed, 2, {2, 0, 0, 0, 0, 2}},
    {Color::kRed, 15, {0, 2, -2, 0, 0, 0}},
    {Color::kRed, 16, {0, 0, 0, -2, -2, 0}},
    {Color::kRed, 17, {2, 0, 0, 0, 0, -2}},
    {Color::kRed, 30, {0, -2, -2, 0, 0, 0}},
    {Color::kRed, 31, {0, 0, 0, -2, 2, 0}},
    {Color::kRed, 32, {-2, 0, 0, 0, 0, 2}},
    {Color::kRed, 45, {0, -2, 2, 0, 0, 0}},
    {Color::kRed, 46, {0, 0, 0, 2, -2, 0}},
    {Color::kRed, 47, {-2, 0, 0, 0, 0, -2}},
};

std::vector<Hole> build_holes() {
  std::vector<Hole> out;
  out.reserve(kHoleCount);
  for (int i = 0; i < kHoleCount; ++i) {
    const HoleRow& r = kRows[i];
    GVec3 twice{{r.twice_normal[0], r.twice_normal[1]}, {r.twice_normal[2], r.twice_normal[3]},
                {r.twice_normal[4], r.twice_normal[5]}};
    GVec3 axis = twice;
    if (r.color != Color::kBlue) {  // yellow and red normals are integral already
      axis = {{twice.x.a / 2, twice.x.b / 2}, {twice.y.a / 2, twice.y.b / 2}, {twice.z.a / 2, twice.z.b / 2}};
    }
    Hole h{i, r.color, axis, axis.to_double().normalized(), -1, r.vzome_index};
    out.push_back(h);
  }
  for (auto& h : out) {
    for (const auto& g : out)
      if (g.axis == -h.axis) h.opposite = g.index;
    if (h.opposite < 0) throw std::logic_error("hole table not closed under negation");
  }
  return out;
}

const std::vector<Hole>& hole_table() {
  static const std::vector<Hole> table = build_holes();
  return table;
}

}  // namespace

const char* color_name(Color c) {
  switch (c) {
    case Color::kBlue: return "blue";
    case Color::kYellow: return "yellow";
    case Color::kRed: return "red";
  }
  return "?";
}

std::optional<Color> parse_color(std::string_view name) {
  if (name == "blue" || name == "b" || name == "B") return Color::kBlue;
  if (name == "yellow" || name == "y" || name == "Y") return Color::kYellow;
  if (name == "red" || name == "r" || name == "R") return Color::kRed;
  return std::nullopt;
}

std::span<const Hole> holes() { return hole_table(); }

const Hole& hole(int index) { return hole_table().at(static_cast<std::size_t>(index)); }

std::optional<int> hole_along(const GVec3& v) {
  if (v.is_zero()) return std::nullopt;
  // Parallel and same sense: v × axis = 0 and v · axis > 0, all exact.
  for (const Hole& h : hole_table()) {
    const GVec3& a = h.axis;
    const Golden cx = v.y * a.z - v.z * a.y, cy = v.z * a.x - v.x * a.z, cz = v.x * a.y - v.y * a.x;
    if (cx.is_zero() && cy.is_zero() && cz.is_zero() && v.dot(a).sign() > 0) return h.index;
  }
  return std::nullopt;
}

}  // namespace zomefab
