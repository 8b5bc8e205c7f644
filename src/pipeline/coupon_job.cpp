// `zomefab coupon`: pegs of every colour and a range of clearances on one small plate.
//
// Layout (plate coordinates, mm): the colour letters in a column at the left; the pegs on a
// square grid of `pitch` (blue row at the back, red at the front, so the rows read B, Y, R from
// the top of the plate as seen by the reader); each clearance label centred in front of its peg.
// The pegs stand with their axis along +z and the nub on top: printed upright, their section is
// in the printer's most accurate plane and needs no support (zome-system.md).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <set>

#include "mesh/cgal_cleanup.hpp"
#include "zomefab/boolean.hpp"
#include "zomefab/coupon.hpp"
#include "zomefab/io.hpp"
#include "zomefab/label_text.hpp"
#include "zomefab/printer.hpp"

namespace zomefab {

namespace {

constexpr Color kRows[] = {Color::kBlue, Color::kYellow, Color::kRed};
constexpr int kMaxClearances = 8;
constexpr double kMaxClearanceMm = 0.35;  // 0.4 + the 0.4 mm chamfer leave no yellow tip

char row_letter(Color c) { return c == Color::kBlue ? 'B' : c == Color::kYellow ? 'Y' : 'R'; }

TriangleMesh translated(TriangleMesh m, const Eigen::Vector3d& by) {
  for (auto& v : m.vertices) v += by;
  return m;
}

// An axis-aligned box, closed and outward.
TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  // Each face's corners counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

// Vertices sorted by coordinates, each triangle started at its lowest vertex, triangles sorted:
// corefinement's output order follows its memory addresses (two runs in one process differed),
// the file must not.
TriangleMesh canonical_order(const TriangleMesh& m) {
  std::vector<int> order(m.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  const auto key = [&](int i) {
    const auto& v = m.vertices[static_cast<std::size_t>(i)];
    return std::array<double, 3>{v.x(), v.y(), v.z()};
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> new_index(order.size());
  TriangleMesh out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    new_index[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
    out.vertices.push_back(m.vertices[static_cast<std::size_t>(order[k])]);
  }
  for (const auto& t : m.triangles) {
    std::array<int, 3> r{new_index[static_cast<std::size_t>(t[0])], new_index[static_cast<std::size_t>(t[1])],
                         new_index[static_cast<std::size_t>(t[2])]};
    while (r[0] > r[1] || r[0] > r[2]) r = {r[1], r[2], r[0]};  // keeps the winding
    out.triangles.push_back(r);
  }
  std::sort(out.triangles.begin(), out.triangles.end());
  return out;
}

std::string clearance_label(double c) { return fmt::format("{:02d}", static_cast<int>(std::lround(c * 100))); }

nlohmann::json xy(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

Status check_options(const CouponOptions& o) {
  const auto bad = [](const std::string& m) { return make_error(ErrorCode::kInvalidArgument, m); };
  if (o.clearances_mm.empty() || o.clearances_mm.size() > kMaxClearances)
    return bad(fmt::format("the coupon takes 1 to {} clearances", kMaxClearances));
  if (!(o.plate_thickness_mm > 0) || !(o.pitch_mm > 0) || !(o.margin_mm >= 0) || !(o.shaft_mm >= 0) ||
      !(o.sink_mm > 0 && o.sink_mm < o.plate_thickness_mm) || !(o.emboss_mm > 0))
    return bad("coupon: plate, pitch and emboss must be > 0, the sink between 0 and the plate's thickness");
  for (double c : o.clearances_mm)
    for (Color color : kRows) {
      PegShapeOptions p = o.peg;
      p.clearance_mm = c;
      const double root = hole_section(color).mouth_mm + p.ball_gap_mm + o.shaft_mm + p.boss_length_mm + o.sink_mm;
      if (Status st = check_peg_options(color, root, p); !st) return st;
    }
  return {};
}

}  // namespace

Result<std::vector<double>> parse_clearance_list(std::string_view text) {
  const auto bad = [](const std::string& m) { return make_error(ErrorCode::kInvalidArgument, "--clearances: " + m); };
  std::vector<double> out;
  std::set<long> hundredths;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = text.find(',', pos);
    const std::string item(text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
    double v = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v))
      return bad(fmt::format("'{}' is not a number (give millimetres, e.g. 0.05,0.10,0.15)", item));
    if (v < 0 || v > kMaxClearanceMm + 1e-12)
      return bad(fmt::format("{} mm is outside 0 to {:.2f} mm (per side; 0.10 is what the ZomeFab authors used)", item, kMaxClearanceMm));
    const long h = std::lround(v * 100);
    if (std::abs(v * 100 - static_cast<double>(h)) > 1e-6)
      return bad(fmt::format("{} mm is not a whole hundredth of a millimetre (the label prints hundredths)", item));
    if (!hundredths.insert(h).second) return bad(fmt::format("{} mm is given twice", item));
    out.push_back(static_cast<double>(h) / 100);
    if (out.size() > kMaxClearances) return bad(fmt::format("at most {} clearances fit on the coupon", kMaxClearances));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  return out;
}

Result<CouponResult> run_coupon_job(const CouponOptions& o) {
  if (Status st = check_options(o); !st) return st.error();
  CouponResult out;
  const std::size_t columns = o.clearances_mm.size();
  const double plate_top = o.plate_thickness_mm;
  const double letter_width = text_width("B", o.row_letter_mm);
  double boss_radius = 0;
  for (Color c : kRows) boss_radius = std::max(boss_radius, peg_boss_radius(c, o.peg));
  // The clearance label sits `gap` in front of the widest boss; a row is one pitch deep.
  const double gap = 1.0;
  const double label_top_below_axis = boss_radius + gap;
  // The letters stay outside a ball's footprint on the first peg (half a pitch from its axis).
  const double first_axis_x = o.margin_mm + letter_width + o.pitch_mm / 2;
  const double front_axis_y = o.margin_mm + label_top_below_axis + o.clearance_label_mm;
  const double width = first_axis_x + o.pitch_mm * static_cast<double>(columns - 1) + boss_radius + o.margin_mm;
  const double depth = front_axis_y + o.pitch_mm * 2 + boss_radius + o.margin_mm;

  const double label_z = plate_top - o.sink_mm / 2;  // labels sunk a little into the plate
  const double label_depth = o.emboss_mm + o.sink_mm / 2;
  // The union's operands: the plate, the pegs, and every stroke box on its own (the strokes of a
  // glyph overlap each other, and mesh_union wants operands that do not intersect themselves).
  TriangleMesh plate = box_mesh({0, 0, 0}, {width, depth, plate_top});
  std::vector<TriangleMesh> pegs_solids;
  std::vector<std::vector<TriangleMesh>> glyphs;  // per glyph, its stroke boxes
  const auto add_label = [&](const std::string& text, double height, const Eigen::Vector3d& at) {
    for (const auto& strokes : text_glyph_strokes(text, height)) {
      std::vector<TriangleMesh> boxes;
      // Stroke k's top 0.01·k mm higher: overlapping strokes of one glyph with coplanar tops made
      // corefinement's rounded output intersect itself for the next union.
      for (const auto& q : strokes) boxes.push_back(translated(stroke_box(q, label_depth + 0.01 * static_cast<double>(boxes.size())), at));
      if (!boxes.empty()) glyphs.push_back(std::move(boxes));
    }
  };

  nlohmann::json rows = nlohmann::json::array(), pegs = nlohmann::json::array();
  for (std::size_t r = 0; r < 3; ++r) {
    const Color color = kRows[r];
    const double axis_y = front_axis_y + o.pitch_mm * static_cast<double>(2 - r);
    const std::string letter(1, row_letter(color));
    add_label(letter, o.row_letter_mm, {o.margin_mm, axis_y - o.row_letter_mm / 2, label_z});
    rows.push_back({{"color", color_name(color)}, {"letter", letter}, {"axis_y_mm", axis_y}});
    for (std::size_t k = 0; k < columns; ++k) {
      PegShapeOptions p = o.peg;
      p.clearance_mm = o.clearances_mm[k];
      const HoleSection section = hole_section(color);
      const double root = section.mouth_mm + p.ball_gap_mm + o.shaft_mm + p.boss_length_mm + o.sink_mm;
      const Eigen::Vector2d axis(first_axis_x + o.pitch_mm * static_cast<double>(k), axis_y);
      // Upside down (a half turn about x: x stays, y and z change sign), the root in the plate.
      const double top = plate_top - o.sink_mm + root;
      TriangleMesh peg = peg_mesh_local(color, root, p);
      for (auto& v : peg.vertices) v = Eigen::Vector3d(axis.x() + v.x(), axis.y() - v.y(), top - v.z());
      pegs_solids.push_back(std::move(peg));

      CouponPeg cp;
      cp.color = color;
      cp.clearance_mm = p.clearance_mm;
      cp.label = clearance_label(p.clearance_mm);
      cp.axis_mm = axis;
      cp.tip_z_mm = top - (section.mouth_mm - p.nub_length_mm);
      cp.shoulder_z_mm = top - (section.mouth_mm + p.ball_gap_mm);
      for (const auto& q : nub_outline(color, p.clearance_mm)) cp.nub.emplace_back(q.x(), -q.y());
      const double label_width = text_width(cp.label, o.clearance_label_mm);
      add_label(cp.label, o.clearance_label_mm, {axis.x() - label_width / 2, axis.y() - label_top_below_axis - o.clearance_label_mm, label_z});

      // The nub's size in the terms a caliper measures: blue long × short side, yellow and red
      // the side (red also its circumradius).
      nlohmann::json size;
      const auto& nub = cp.nub;
      if (color == Color::kBlue) size = {(nub[0] - nub[3]).norm(), (nub[1] - nub[0]).norm()};
      else size = {(nub[1] - nub[0]).norm()};
      pegs.push_back({{"color", color_name(color)},
                      {"clearance_mm", cp.clearance_mm},
                      {"label", cp.label},
                      {"row", r},
                      {"column", k},
                      {"axis_mm", xy(cp.axis_mm)},
                      {"tip_z_mm", cp.tip_z_mm},
                      {"shoulder_z_mm", cp.shoulder_z_mm},
                      {"nub_size_mm", size},
                      {"nub_circumradius_mm", nub[0].norm()}});
      out.pegs.push_back(std::move(cp));
    }
  }

  // Operands ordered so that mesh_union's batches (runs of operands with disjoint boxes) are
  // long: the pegs, then stroke k of every glyph for k = 0, 1, ... (glyphs are apart, pegs and
  // labels too): about ten corefinements instead of one per stroke.
  std::vector<TriangleMesh> operands{plate};
  for (auto& p : pegs_solids) operands.push_back(std::move(p));
  for (std::size_t k = 0;; ++k) {
    bool any = false;
    for (auto& g : glyphs)
      if (k < g.size()) {
        operands.push_back(std::move(g[k]));
        any = true;
      }
    if (!any) break;
  }
  const std::size_t operand_count = operands.size();
  auto united = mesh_union(operands);
  if (!united) return make_error(ErrorCode::kInvalidFrame, "coupon: joining the plate, pegs and labels failed: " + united.error().message);
  out.mesh = std::move(*united);
  out.one_solid = true;
  // The STL holds float32 coordinates: round first, so that what is checked is what is written.
  // Rounding can make a needle's corners coincide; CGAL collapses such triangles.
  // An edge collapse may put a vertex between two floats, hence rounds until nothing moves.
  const auto round_to_float = [](TriangleMesh& m) {
    bool moved = false;
    for (auto& v : m.vertices)
      for (int i = 0; i < 3; ++i) {
        // Through a volatile: Eigen 3.4's v.cast<float>().cast<double>() built with GCC 12 -O2/-O3 has
        // the round trip for z only and keeps x and y (seen in the assembly; -O1 rounds all three).
        volatile float f = static_cast<float>(v[i]);
        const double r = f;
        moved = moved || r != v[i];
        v[i] = r;
      }
    return moved;
  };
  for (int round = 0; round_to_float(out.mesh); ++round)
    if (round == 4 || !remove_degenerate_triangles(out.mesh))
      return make_error(ErrorCode::kInvalidFrame, "coupon: the joined solid has zero-area triangles CGAL could not remove");
  out.mesh = canonical_order(out.mesh);
  MeshReport report = analyze_mesh(out.mesh);
  check_self_intersections(out.mesh, report);
  if (!report.closed() || !report.manifold() || !report.consistently_oriented() || !report.outward() || report.components != 1 ||
      report.degenerate_triangles != 0 || !report.self_intersections_checked || report.self_intersecting_pairs != 0)
    return make_error(ErrorCode::kInvalidFrame,
                      fmt::format("coupon: the joined solid is not one closed outward manifold without degenerate or crossing triangles "
                                  "({} components, {} open edges, {} non-manifold edges, {} degenerate, {} crossing pairs)",
                                  report.components, report.open_edges, report.nonmanifold_edges, report.degenerate_triangles,
                                  report.self_intersecting_pairs));
  out.size_mm = report.bbox.sizes();

  // Small enough for every known printer, with the orientation code's 2 mm margin at the edges.
  for (const Printer& pr : printers())
    if (out.size_mm.x() + 4 > pr.build_mm.x() || out.size_mm.y() + 4 > pr.build_mm.y())
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("the coupon ({:.0f} x {:.0f} mm) does not fit the {}'s bed: give fewer clearances",
                                    out.size_mm.x(), out.size_mm.y(), pr.name));

  nlohmann::json clearances = nlohmann::json::array();
  for (double c : o.clearances_mm) clearances.push_back(c);
  out.layout = {
      {"format", "zomefab-coupon"},
      {"version", 1},
      {"clearances_mm", clearances},
      {"coordinates", "mm; x to the right, y away from the reader, z up from the plate's underside"},
      {"plate_mm", {width, depth, o.plate_thickness_mm}},
      {"size_mm", {out.size_mm.x(), out.size_mm.y(), out.size_mm.z()}},
      {"pitch_mm", o.pitch_mm},
      {"rows", rows},
      {"pegs", pegs},
      {"peg",
       {{"nub_length_mm", o.peg.nub_length_mm},
        {"chamfer_mm", o.peg.chamfer_mm},
        {"ball_gap_mm", o.peg.ball_gap_mm},
        {"shaft_scale", o.peg.shaft_scale},
        {"boss_scale", o.peg.boss_scale},
        {"boss_length_mm", o.peg.boss_length_mm},
        {"shaft_mm", o.shaft_mm}}},
      {"labels", {{"clearance_height_mm", o.clearance_label_mm}, {"letter_height_mm", o.row_letter_mm}, {"emboss_mm", o.emboss_mm}}},
      {"stl",
       {{"file", "coupon.stl"},
        {"triangles", out.mesh.triangles.size()},
        {"one_solid", out.one_solid},
        {"solids_joined", operand_count},
        {"volume_mm3", report.signed_volume}}},
  };
  out.files.emplace_back("coupon.stl", stl_binary(out.mesh, "zomefab coupon"));
  out.files.emplace_back("coupon.json", out.layout.dump(2) + "\n");
  return out;
}

}  // namespace zomefab
