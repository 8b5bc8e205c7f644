// Printed labels: a small stroke font (digits, A-Z, '.', '-', space) whose strokes are boxes, so
// a label is plain geometry with no font library. Glyphs sit on a 4 × 6 grid of stroke
// centrelines; B, D, O, P, R and S have bevelled corners so that they differ from 8, 0 and 5.
#pragma once
#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab {

// Stroke width for glyphs `height_mm` tall: 0.15 × height, but never below 0.8 mm (two lines of a
// 0.4 mm nozzle). At 6 mm: 0.9 mm strokes, 1.65 mm between the bars of an 8. Always wider than
// a grid step (height - width)/6, so strokes one step apart overlap by a margin: at height / 7,
// the step equalled the width, such strokes touched exactly, and their union had slivers.
double label_stroke_width(double height_mm);

// Whether the font has `c` (lower case letters are drawn as upper case).
bool has_glyph(char c);
// Number of strokes (boxes) of a glyph: '1' 3, '8' 5, 'B' 10, ' ' 0; 0 if there is no glyph.
int glyph_stroke_count(char c);

// One stroke as a convex quadrilateral, counter-clockwise, in the text's plane (mm). Horizontal
// and vertical strokes have square ends (extended by half the width) so that they overlap where
// they meet; slanted ones end square to their direction at the grid point, inside the glyph.
// Corners: q0 -> q1 along the stroke on its right side, q1 -> q2 across it (the width).
using StrokeQuad = std::array<Eigen::Vector2d, 4>;

// The strokes of `text` reading along +x from x = 0, glyphs from y = 0 to height_mm. A character
// without a glyph leaves the gap of a digit. Each glyph is 0.6 × height wide (a '.' one stroke
// width, '-' 0.75 of a digit), with 0.2 × height between glyphs.
std::vector<StrokeQuad> text_strokes(std::string_view text, double height_mm);
// The same strokes per character (an empty list for a space or a character without a glyph).
// Strokes of different glyphs are at least 0.2 × height apart; those of one glyph may overlap.
std::vector<std::vector<StrokeQuad>> text_glyph_strokes(std::string_view text, double height_mm);
double text_width(std::string_view text, double height_mm);

// The strokes extruded from z = 0 to depth_mm: one closed, outward box (8 vertices, 12
// triangles) per stroke, in text_strokes' order. NOT one manifold: the boxes of a glyph overlap
// where strokes meet and share no vertices; union them (mesh_union) for one solid. A slicer
// takes the overlapping boxes as they are.
TriangleMesh text_mesh(std::string_view text, double height_mm, double depth_mm);
// One stroke's box: closed, outward, 2-manifold (for mesh_union, which wants each operand so).
TriangleMesh stroke_box(const StrokeQuad& quad, double depth_mm);

}  // namespace zomefab
