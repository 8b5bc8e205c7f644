// The stroke font: each glyph is a few polylines on a grid of stroke centrelines, x 0..4 (a digit;
// '.' and '-' are narrower), y 0..6; every polyline segment becomes a box.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>

#include "zomefab/label_text.hpp"

namespace zomefab {

namespace {

struct GridPoint {
  int x, y;
};
using Polyline = std::vector<GridPoint>;

struct Glyph {
  int columns = 4;              // width in grid steps (the centreline box), a digit 4
  std::vector<Polyline> lines;  // a polyline of one point is a dot
};

constexpr int kColumns = 4, kRows = 6;
constexpr double kWidthOfHeight = 0.6;  // a digit's outer width / height
constexpr double kGapOfHeight = 0.2;    // between glyphs

Glyph glyph(char c) {
  using P = GridPoint;
  const Polyline box{P{0, 0}, P{0, 6}, P{4, 6}, P{4, 0}, P{0, 0}};
  // The top half of P, B and R: a bowl with bevelled right corners.
  const Polyline bowl{P{0, 6}, P{3, 6}, P{4, 5}, P{4, 4}, P{3, 3}, P{0, 3}};
  switch (c) {
    case '0': return {4, {box}};
    case '1': return {4, {{P{2, 0}, P{2, 6}}, {P{1, 5}, P{2, 6}}, {P{1, 0}, P{3, 0}}}};
    case '2': return {4, {{P{0, 6}, P{4, 6}, P{4, 3}, P{0, 3}, P{0, 0}, P{4, 0}}}};
    case '3': return {4, {{P{0, 6}, P{4, 6}, P{4, 0}, P{0, 0}}, {P{1, 3}, P{4, 3}}}};
    case '4': return {4, {{P{0, 6}, P{0, 3}, P{4, 3}}, {P{4, 6}, P{4, 0}}}};
    case '5': return {4, {{P{4, 6}, P{0, 6}, P{0, 3}, P{4, 3}, P{4, 0}, P{0, 0}}}};
    case '6': return {4, {{P{4, 6}, P{0, 6}, P{0, 0}, P{4, 0}, P{4, 3}, P{0, 3}}}};
    case '7': return {4, {{P{0, 6}, P{4, 6}, P{4, 0}}}};
    case '8': return {4, {box, {P{0, 3}, P{4, 3}}}};
    case '9': return {4, {{P{4, 3}, P{0, 3}, P{0, 6}, P{4, 6}, P{4, 0}, P{0, 0}}}};
    case '.': return {0, {{P{0, 0}}}};
    case '-': return {3, {{P{0, 3}, P{3, 3}}}};
    case ' ': return {2, {}};
    case 'A': return {4, {{P{0, 0}, P{0, 6}, P{4, 6}, P{4, 0}}, {P{0, 3}, P{4, 3}}}};
    case 'B':
      return {4, {{P{0, 0}, P{0, 6}, P{3, 6}, P{4, 5}, P{4, 4}, P{3, 3}, P{4, 2}, P{4, 1}, P{3, 0}, P{0, 0}}, {P{0, 3}, P{3, 3}}}};
    case 'C': return {4, {{P{4, 6}, P{0, 6}, P{0, 0}, P{4, 0}}}};
    case 'D': return {4, {{P{0, 0}, P{0, 6}, P{3, 6}, P{4, 5}, P{4, 1}, P{3, 0}, P{0, 0}}}};
    case 'E': return {4, {{P{4, 6}, P{0, 6}, P{0, 0}, P{4, 0}}, {P{0, 3}, P{3, 3}}}};
    case 'F': return {4, {{P{4, 6}, P{0, 6}, P{0, 0}}, {P{0, 3}, P{3, 3}}}};
    case 'G': return {4, {{P{4, 6}, P{0, 6}, P{0, 0}, P{4, 0}, P{4, 3}, P{2, 3}}}};
    case 'H': return {4, {{P{0, 0}, P{0, 6}}, {P{4, 0}, P{4, 6}}, {P{0, 3}, P{4, 3}}}};
    case 'I': return {4, {{P{2, 0}, P{2, 6}}, {P{1, 6}, P{3, 6}}, {P{1, 0}, P{3, 0}}}};
    case 'J': return {4, {{P{4, 6}, P{4, 0}, P{0, 0}, P{0, 2}}}};
    case 'K': return {4, {{P{0, 0}, P{0, 6}}, {P{0, 3}, P{4, 6}}, {P{0, 3}, P{4, 0}}}};
    case 'L': return {4, {{P{0, 6}, P{0, 0}, P{4, 0}}}};
    case 'M': return {4, {{P{0, 0}, P{0, 6}, P{2, 3}, P{4, 6}, P{4, 0}}}};
    case 'N': return {4, {{P{0, 0}, P{0, 6}, P{4, 0}, P{4, 6}}}};
    case 'O': return {4, {{P{1, 0}, P{0, 1}, P{0, 5}, P{1, 6}, P{3, 6}, P{4, 5}, P{4, 1}, P{3, 0}, P{1, 0}}}};
    case 'P': return {4, {{P{0, 0}, P{0, 6}}, bowl}};
    case 'Q': return {4, {box, {P{2, 2}, P{4, 0}}}};
    case 'R': return {4, {{P{0, 0}, P{0, 6}}, bowl, {P{2, 3}, P{4, 0}}}};
    case 'S': return {4, {{P{4, 6}, P{1, 6}, P{0, 5}, P{0, 4}, P{1, 3}, P{3, 3}, P{4, 2}, P{4, 1}, P{3, 0}, P{0, 0}}}};
    case 'T': return {4, {{P{0, 6}, P{4, 6}}, {P{2, 6}, P{2, 0}}}};
    case 'U': return {4, {{P{0, 6}, P{0, 0}, P{4, 0}, P{4, 6}}}};
    case 'V': return {4, {{P{0, 6}, P{2, 0}, P{4, 6}}}};
    case 'W': return {4, {{P{0, 6}, P{0, 0}, P{2, 3}, P{4, 0}, P{4, 6}}}};
    case 'X': return {4, {{P{0, 0}, P{4, 6}}, {P{0, 6}, P{4, 0}}}};
    case 'Y': return {4, {{P{0, 6}, P{2, 3}}, {P{4, 6}, P{2, 3}}, {P{2, 3}, P{2, 0}}}};
    case 'Z': return {4, {{P{0, 6}, P{4, 6}, P{0, 0}, P{4, 0}}}};
    default: return {-1, {}};  // no glyph
  }
}

Glyph glyph_for(char c) { return glyph(static_cast<char>(std::toupper(static_cast<unsigned char>(c)))); }

int segment_count(const Glyph& g) {
  int n = 0;
  for (const auto& line : g.lines) n += line.size() == 1 ? 1 : static_cast<int>(line.size()) - 1;
  return n;
}

// Grid steps in mm: the centreline box is inset by half a stroke so the outer edges of a digit
// fall on 0 and 0.6 × height, 0 and height.
struct Metrics {
  double width, step_x, step_y;
};
Metrics metrics(double height) {
  const double w = label_stroke_width(height);
  return {w, (kWidthOfHeight * height - w) / kColumns, (height - w) / kRows};
}

double glyph_outer_width(const Glyph& g, const Metrics& m) {
  return (g.columns < 0 ? kColumns : g.columns) * m.step_x + m.width;
}

StrokeQuad stroke_quad(const Eigen::Vector2d& p, const Eigen::Vector2d& q, double w) {
  const double h = w / 2;
  const Eigen::Vector2d d = q - p;
  if (d.norm() < 1e-12) return {Eigen::Vector2d(p.x() - h, p.y() - h), {p.x() + h, p.y() - h}, {p.x() + h, p.y() + h}, {p.x() - h, p.y() + h}};
  const Eigen::Vector2d u = d.normalized();
  const Eigen::Vector2d n(-u.y(), u.x());  // left of the direction: counter-clockwise below
  const bool axis_aligned = std::abs(d.x()) < 1e-12 || std::abs(d.y()) < 1e-12;
  const Eigen::Vector2d a = axis_aligned ? Eigen::Vector2d(p - h * u) : p;
  const Eigen::Vector2d b = axis_aligned ? Eigen::Vector2d(q + h * u) : q;
  return {a - h * n, b - h * n, b + h * n, a + h * n};
}

}  // namespace

double label_stroke_width(double height_mm) { return std::max(0.8, 0.15 * height_mm); }

bool has_glyph(char c) { return glyph_for(c).columns >= 0; }

int glyph_stroke_count(char c) { return has_glyph(c) ? segment_count(glyph_for(c)) : 0; }

std::vector<std::vector<StrokeQuad>> text_glyph_strokes(std::string_view text, double height_mm) {
  const Metrics m = metrics(height_mm);
  std::vector<std::vector<StrokeQuad>> out;
  double x0 = 0;
  for (char c : text) {
    const Glyph g = glyph_for(c);
    const auto at = [&](const GridPoint& p) {
      return Eigen::Vector2d(x0 + m.width / 2 + p.x * m.step_x, m.width / 2 + p.y * m.step_y);
    };
    std::vector<StrokeQuad> strokes;
    for (const auto& line : g.lines) {
      if (line.size() == 1) strokes.push_back(stroke_quad(at(line[0]), at(line[0]), m.width));
      for (std::size_t i = 0; i + 1 < line.size(); ++i) strokes.push_back(stroke_quad(at(line[i]), at(line[i + 1]), m.width));
    }
    out.push_back(std::move(strokes));
    x0 += glyph_outer_width(g, m) + kGapOfHeight * height_mm;
  }
  return out;
}

std::vector<StrokeQuad> text_strokes(std::string_view text, double height_mm) {
  std::vector<StrokeQuad> out;
  for (const auto& glyph_strokes : text_glyph_strokes(text, height_mm)) out.insert(out.end(), glyph_strokes.begin(), glyph_strokes.end());
  return out;
}

double text_width(std::string_view text, double height_mm) {
  if (text.empty()) return 0;
  const Metrics m = metrics(height_mm);
  double x = 0;
  for (char c : text) x += glyph_outer_width(glyph_for(c), m) + kGapOfHeight * height_mm;
  return x - kGapOfHeight * height_mm;
}

TriangleMesh stroke_box(const StrokeQuad& q, double depth_mm) {
  TriangleMesh mesh;
  for (double z : {0.0, depth_mm})
    for (const auto& p : q) mesh.vertices.emplace_back(p.x(), p.y(), z);
  // Bottom (-z), top (+z), four sides; the quad is counter-clockwise seen from +z.
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    mesh.triangles.push_back({i, j, j + 4});
    mesh.triangles.push_back({i, j + 4, i + 4});
  }
  return mesh;
}

TriangleMesh text_mesh(std::string_view text, double height_mm, double depth_mm) {
  TriangleMesh mesh;
  for (const StrokeQuad& q : text_strokes(text, height_mm)) {
    const TriangleMesh box = stroke_box(q, depth_mm);
    const int base = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), box.vertices.begin(), box.vertices.end());
    for (auto t : box.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return mesh;
}

}  // namespace zomefab
