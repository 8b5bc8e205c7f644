// A picture per piece for assembly.md (assembly_io.hpp, piece_view_svg): the frame seen from
// where the piece comes in, the balls its pegs go into ringed and numbered, the piece's outline
// over them. Balls of a kit are identical; this is how a user finds the right ones.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "mesh/convex_hull_2d.hpp"
#include "zomefab/assembly_io.hpp"

namespace zomefab {

namespace {

const char* strut_colour(Color c) {
  switch (c) {
    case Color::kBlue: return "#1f5fbf";
    case Color::kYellow: return "#e0b000";
    case Color::kRed: return "#c0282d";
  }
  return "#808080";
}

}  // namespace

std::string piece_view_svg(const AssemblyDoc& doc, int index) {
  const Frame& f = *doc.frame;
  const PrintedPiece& p = (*doc.pieces)[static_cast<std::size_t>(index)];
  const TriangleMesh& mesh = p.assembled;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) centre += v;
  if (!mesh.vertices.empty()) centre /= static_cast<double>(mesh.vertices.size());
  // The camera is on the piece's side of the frame, looking the way the piece moves (-direction);
  // a piece without a direction is seen from the frame's centre outwards.
  Eigen::Vector3d d = p.connectors.direction;
  if (d.norm() < 0.5) {
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (int b = 0; b < static_cast<int>(f.balls.size()); ++b) mid += f.ball_mm(b);
    if (!f.balls.empty()) mid /= static_cast<double>(f.balls.size());
    d = (centre - mid).norm() > 1e-9 ? Eigen::Vector3d((centre - mid).normalized()) : Eigen::Vector3d::UnitZ();
  }
  d.normalize();
  Eigen::Vector3d e2 = doc.up - doc.up.dot(d) * d;  // the model's up, as near upright as it gets
  if (e2.norm() < 1e-6) e2 = d.unitOrthogonal();
  e2.normalize();
  const Eigen::Vector3d e1 = e2.cross(d);
  const auto flat = [&](const Eigen::Vector3d& x) { return Eigen::Vector2d(x.dot(e1), -x.dot(e2)); };

  // The piece's outline, and the view's box: the piece and its pegs' balls, with a margin.
  std::vector<Eigen::Vector2d> pts;
  const std::size_t step = std::max<std::size_t>(1, mesh.vertices.size() / 4000);
  for (std::size_t i = 0; i < mesh.vertices.size(); i += step) pts.push_back(flat(mesh.vertices[i]));
  const std::vector<Eigen::Vector2d> hull = detail::convex_hull_2d(pts);
  Eigen::AlignedBox2d box;
  for (const auto& q : hull) box.extend(q);
  for (const Peg& g : p.connectors.pegs) box.extend(flat(f.ball_mm(g.ball)));
  if (box.isEmpty()) box.extend(Eigen::Vector2d::Zero());
  const double margin = 30;
  box.min().array() -= margin;
  box.max().array() += margin;
  const Eigen::Vector2d size = box.sizes();
  const double width_px = 520, scale = width_px / size.x();

  // Far first: struts and balls by depth along d (the camera is at +d).
  struct Item {
    double depth;
    std::string svg;
  };
  std::vector<Item> items;
  const double ball_r = 9.4 * 0.6;
  for (const Strut& s : f.struts) {
    const Eigen::Vector3d a = f.ball_mm(s.ball_a), b = f.ball_mm(s.ball_b);
    const Eigen::Vector2d pa = flat(a), pb = flat(b);
    items.push_back({0.5 * (a + b).dot(d), fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="{}" stroke-width="3.5"/>)",
                                                         pa.x(), pa.y(), pb.x(), pb.y(), strut_colour(s.color))});
  }
  for (int b = 0; b < static_cast<int>(f.balls.size()); ++b) {
    const Eigen::Vector2d c = flat(f.ball_mm(b));
    items.push_back({f.ball_mm(b).dot(d) + 1e-3,
                     fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="#e8e8e8" stroke="#606060" stroke-width="1"/>)", c.x(), c.y(), ball_r)});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth < b.depth; });

  std::string out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, R"(<svg xmlns="http://www.w3.org/2000/svg" width="{:.0f}" height="{:.0f}" viewBox="{:.1f} {:.1f} {:.1f} {:.1f}">)" "\n",
                 width_px, size.y() * scale, box.min().x(), box.min().y(), size.x(), size.y());
  fmt::format_to(it, "<title>{} seen from where it comes in: the balls its pegs go into are ringed</title>\n", p.name);
  fmt::format_to(it, R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="white"/>)" "\n", box.min().x(), box.min().y(), size.x(),
                 size.y());
  for (const Item& item : items) fmt::format_to(it, "{}\n", item.svg);
  // The piece in front (it is outside the frame), see-through.
  if (hull.size() >= 3) {
    std::string points;
    for (const auto& q : hull) points += fmt::format("{:.1f},{:.1f} ", q.x(), q.y());
    fmt::format_to(it, R"(<polygon points="{}" fill="#ff8c00" fill-opacity="0.12" stroke="#ff8c00" stroke-width="1.5" stroke-dasharray="6 4"/>)" "\n",
                   points);
  }
  int k = 0;
  const double font = std::max(6.0, size.x() / 40);
  for (const Peg& g : p.connectors.pegs) {
    const Eigen::Vector2d c = flat(f.ball_mm(g.ball));
    ++k;
    fmt::format_to(it, R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="none" stroke="#d04000" stroke-width="2.5"/>)" "\n", c.x(), c.y(),
                   ball_r * 1.9);
    fmt::format_to(it, R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{:.1f}" fill="#d04000" font-weight="bold" stroke="white" stroke-width="{:.1f}" paint-order="stroke">{} (ball {})</text>)" "\n",
                   c.x() + ball_r * 2.1, c.y() - ball_r * 1.2, font, font / 4, k, g.ball);
  }
  fmt::format_to(it, R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{:.1f}" fill="#303030" stroke="white" stroke-width="{:.1f}" paint-order="stroke">{}: {}</text>)" "\n",
                 box.min().x() + 4, box.min().y() + font * 1.3, font, font / 4, p.name,
                 p.connectors.pegs.empty() ? "no pegs (glued)" : fmt::format("{} peg(s), seen along its push", p.connectors.pegs.size()));
  fmt::format_to(it, "</svg>\n");
  return out;
}

}  // namespace zomefab
