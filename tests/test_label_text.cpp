// The label font: glyph boxes where they should be, as many strokes as designed, each a closed box.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "zomefab/label_text.hpp"
#include "zomefab/mesh.hpp"

using namespace zomefab;

namespace {

double quad_area(const StrokeQuad& q) {
  double twice = 0;
  for (int i = 0; i < 4; ++i) twice += q[i].x() * q[(i + 1) % 4].y() - q[(i + 1) % 4].x() * q[i].y();
  return twice / 2;
}

// A stroke's width: its quad runs q0 -> q1 along the stroke, q1 -> q2 across it.
double stroke_width(const StrokeQuad& q) { return (q[2] - q[1]).norm(); }

}  // namespace

TEST(LabelText, DigitStrokeCounts) {
  const int expected[10] = {4, 3, 5, 4, 3, 5, 5, 2, 5, 5};
  for (int d = 0; d < 10; ++d) {
    const char c = static_cast<char>('0' + d);
    EXPECT_EQ(glyph_stroke_count(c), expected[d]) << c;
    EXPECT_EQ(text_strokes(std::string(1, c), 8).size(), static_cast<std::size_t>(expected[d])) << c;
  }
  EXPECT_EQ(glyph_stroke_count('.'), 1);
  EXPECT_EQ(glyph_stroke_count('-'), 1);
  EXPECT_EQ(glyph_stroke_count('B'), 10);
  EXPECT_EQ(glyph_stroke_count('Y'), 3);
  EXPECT_EQ(glyph_stroke_count('R'), 7);
  EXPECT_EQ(glyph_stroke_count('P'), 6);
  EXPECT_EQ(glyph_stroke_count(' '), 0);
  EXPECT_EQ(glyph_stroke_count('b'), 10) << "lower case drawn as upper case";
  EXPECT_FALSE(has_glyph('#'));
  EXPECT_EQ(glyph_stroke_count('#'), 0);
  for (char c = 'A'; c <= 'Z'; ++c) EXPECT_TRUE(has_glyph(c)) << c;
}

TEST(LabelText, GlyphsFillTheirBoxExactly) {
  for (double h : {6.0, 8.0, 10.0}) {
    const TriangleMesh m = text_mesh("8", h, 1.0);
    const MeshReport r = analyze_mesh(m);
    EXPECT_NEAR(r.bbox.min().x(), 0, 1e-12);
    EXPECT_NEAR(r.bbox.min().y(), 0, 1e-12);
    EXPECT_NEAR(r.bbox.min().z(), 0, 1e-12);
    EXPECT_NEAR(r.bbox.max().x(), 0.6 * h, 1e-12);
    EXPECT_NEAR(r.bbox.max().y(), h, 1e-12);
    EXPECT_NEAR(r.bbox.max().z(), 1.0, 1e-12);
  }
  // Two digits and a gap of 0.2 × height; a slanted glyph stays inside its box too.
  const MeshReport two = analyze_mesh(text_mesh("15", 8, 0.6));
  EXPECT_NEAR(two.bbox.max().x(), 2 * 0.6 * 8 + 0.2 * 8, 1e-12);
  EXPECT_NEAR(text_width("15", 8), two.bbox.max().x(), 1e-12);
  for (const char* t : {"Y", "V", "X", "K", "M", "W", "R", "1"}) {
    const MeshReport r = analyze_mesh(text_mesh(t, 7, 1));
    EXPECT_GE(r.bbox.min().x(), -1e-12) << t;
    EXPECT_GE(r.bbox.min().y(), -1e-12) << t;
    EXPECT_LE(r.bbox.max().x(), 0.6 * 7 + 1e-12) << t;
    EXPECT_LE(r.bbox.max().y(), 7 + 1e-12) << t;
  }
  EXPECT_EQ(text_width("", 8), 0);
}

TEST(LabelText, EveryStrokeIsAClosedOutwardBox) {
  const std::string text = "0123456789.-BYRP AZ";
  const auto strokes = text_strokes(text, 7);
  const TriangleMesh m = text_mesh(text, 7, 0.8);
  ASSERT_EQ(m.triangles.size(), 12 * strokes.size());
  ASSERT_EQ(m.vertices.size(), 8 * strokes.size());
  double area = 0;
  for (const auto& q : strokes) {
    EXPECT_GT(quad_area(q), 0) << "counter-clockwise";
    area += quad_area(q);
  }
  // Each stroke its own closed component; together outward with the strokes' summed volume.
  for (std::size_t s = 0; s < strokes.size(); ++s) {
    TriangleMesh one;
    one.vertices.assign(m.vertices.begin() + static_cast<long>(8 * s), m.vertices.begin() + static_cast<long>(8 * s + 8));
    for (std::size_t t = 12 * s; t < 12 * s + 12; ++t) {
      auto tri = m.triangles[t];
      for (int& i : tri) i -= static_cast<int>(8 * s);
      one.triangles.push_back(tri);
    }
    const MeshReport r = analyze_mesh(one);
    EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented() && r.outward()) << "stroke " << s;
    EXPECT_EQ(r.degenerate_triangles, 0u);
    EXPECT_NEAR(r.signed_volume, quad_area(strokes[s]) * 0.8, 1e-12);
  }
  const MeshReport all = analyze_mesh(m);
  EXPECT_EQ(all.components, strokes.size());
  EXPECT_TRUE(all.closed());
  EXPECT_NEAR(all.signed_volume, area * 0.8, 1e-9);
}

TEST(LabelText, StrokesArePrintableWithAFourTenthsNozzle) {
  for (double h : {4.0, 6.0, 10.0}) {
    EXPECT_GE(label_stroke_width(h), 0.8);
    for (const auto& q : text_strokes("0123456789.-BYRPAZ", h)) {
      EXPECT_GE(stroke_width(q), 0.8 - 1e-12) << h;
      EXPECT_NEAR((q[3] - q[0]).norm(), stroke_width(q), 1e-12) << "a rectangle";
      EXPECT_NEAR((q[1] - q[0]).dot(q[2] - q[1]), 0, 1e-12) << "a rectangle";
    }
  }
  EXPECT_NEAR(label_stroke_width(6), 0.9, 1e-12);
  // Strokes one grid step apart overlap (never just touch, which left slivers in the union).
  for (double h : {3.0, 5.0, 5.6, 6.0, 8.0, 12.0}) {
    const double w = label_stroke_width(h);
    EXPECT_GT(w - (h - w) / 6, 0.008 * h) << h;
    EXPECT_GT(w - (0.6 * h - w) / 4, 0.008 * h) << h;
  }
  // The gap inside a glyph (between an 8's bars) stays open at 6 mm: 3 grid steps minus a stroke.
  const double w = label_stroke_width(6), step_y = (6 - w) / 6;
  EXPECT_GT(3 * step_y - w, 1.6);
}
