// The printed peg as a loft of convex polygon rings, and how each hole is turned about its axis.
//
// Every ring is the hole's outline offset inward (the nub, its chamfered tip) or scaled about the
// axis (the shaft, the boss), so corresponding edges of neighbouring rings are parallel and every
// side quad is planar: the solid is a stack of prisms and prismatoids whose volume is known in
// closed form (the tests check it to 1e-9).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "zomefab/golden.hpp"
#include "zomefab/peg.hpp"

namespace zomefab {

namespace {

// Sizes from zome-system.md ("Holes and nubs in more detail").
constexpr double kBlueLong = 3.38, kBlueShort = 2.09;
constexpr double kYellowSide = 3.38;
constexpr double kRedSide = 2.09;
constexpr double kPi = 3.14159265358979323846;

std::vector<Eigen::Vector2d> regular_polygon(int n, double side) {
  const double circumradius = side / (2 * std::sin(kPi / n));
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;  // a corner on +x, counter-clockwise
    out.emplace_back(circumradius * std::cos(a), circumradius * std::sin(a));
  }
  return out;
}

std::vector<Eigen::Vector2d> scaled(std::vector<Eigen::Vector2d> ring, double s) {
  for (auto& p : ring) p *= s;
  return ring;
}

// The colour whose axes the hole's corners (or the blue rectangle's long side) point at.
Color pointing_color(Color c) { return c == Color::kRed ? Color::kYellow : Color::kRed; }

// Unit vector along the projection of `v` onto the plane perpendicular to unit `axis`.
Eigen::Vector3d projected(const Eigen::Vector3d& v, const Eigen::Vector3d& axis) {
  return (v - v.dot(axis) * axis).normalized();
}

HoleFrame compute_hole_frame(int index) {
  const Hole& h = hole(index);
  // The pair's lower index chooses; its opposite takes -ref, so the two pegs of an antipodal pair
  // are point reflections of each other (the ball has central symmetry).
  if (h.opposite < h.index) {
    const HoleFrame o = compute_hole_frame(h.opposite);
    return {-o.axis, -o.ref};
  }
  // Nearest axes of the pointing colour, exactly: all axes of one colour have the same length,
  // so the nearest maximise the exact golden dot product with the hole's axis.
  const Color target = pointing_color(h.color);
  std::optional<Golden> best;
  int chosen = -1;
  for (const Hole& g : holes()) {
    if (g.color != target) continue;
    const Golden d = h.axis.dot(g.axis);
    if (!best || d > *best) {  // strictly greater: the lowest index of the nearest ones wins
      best = d;
      chosen = g.index;
    }
  }
  return {h.unit, projected(hole(chosen).unit, h.unit)};
}

}  // namespace

HoleSection hole_section(Color color) {
  switch (color) {
    case Color::kBlue: return {8.84, 3.4};
    case Color::kYellow: return {8.86, 3.4};
    case Color::kRed: return {8.95, 3.4};
  }
  return {8.84, 3.4};
}

std::vector<Eigen::Vector2d> hole_outline(Color color) {
  switch (color) {
    case Color::kBlue: {
      const double x = kBlueLong / 2, y = kBlueShort / 2;
      return {{x, -y}, {x, y}, {-x, y}, {-x, -y}};  // counter-clockwise, long side along x
    }
    case Color::kYellow: return regular_polygon(3, kYellowSide);
    case Color::kRed: return regular_polygon(5, kRedSide);
  }
  return {};
}

std::vector<Eigen::Vector2d> offset_inward(const std::vector<Eigen::Vector2d>& ring, double distance) {
  // Each edge moves `distance` along its inward normal; a new corner is where two moved
  // neighbouring edges meet: corner + distance·(n1 + n2)/(1 + n1·n2) for unit inward normals.
  const std::size_t n = ring.size();
  std::vector<Eigen::Vector2d> out(n);
  const auto inward = [&](std::size_t i) {  // of the edge i -> i+1 of a counter-clockwise ring
    const Eigen::Vector2d e = (ring[(i + 1) % n] - ring[i]).normalized();
    return Eigen::Vector2d(-e.y(), e.x());
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d n1 = inward((i + n - 1) % n), n2 = inward(i);
    out[i] = ring[i] + distance * (n1 + n2) / (1 + n1.dot(n2));
  }
  return out;
}

double polygon_area(const std::vector<Eigen::Vector2d>& ring) {
  double twice = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& p = ring[i];
    const auto& q = ring[(i + 1) % ring.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return twice / 2;
}

HoleFrame hole_frame(int hole_index) {
  static const std::vector<HoleFrame> table = [] {
    std::vector<HoleFrame> t;
    for (int i = 0; i < kHoleCount; ++i) t.push_back(compute_hole_frame(i));
    return t;
  }();
  return table.at(static_cast<std::size_t>(hole_index));
}

std::vector<Eigen::Vector2d> nub_outline(Color color, double clearance_mm) {
  return offset_inward(hole_outline(color), clearance_mm);
}

std::vector<Eigen::Vector2d> shaft_outline(Color color, const PegShapeOptions& options) {
  return scaled(hole_outline(color), kPhi * options.shaft_scale);
}

Status check_peg_options(Color color, double root_mm, const PegShapeOptions& o) {
  const auto bad = [](const std::string& m) { return make_error(ErrorCode::kInvalidArgument, m); };
  if (!(o.clearance_mm >= 0) || !(o.chamfer_mm >= 0) || !(o.nub_length_mm > 0) || !(o.ball_gap_mm >= 0) ||
      !(o.shaft_scale > 0) || !(o.boss_scale >= 1) || !(o.boss_length_mm > 0))
    return bad("peg: clearance, chamfer and ball gap must be >= 0, nub length, shaft scale and boss length > 0, boss scale >= 1");
  if (!(o.chamfer_mm < o.nub_length_mm)) return bad("peg: the chamfer must be shorter than the nub");
  // The tip (offset by clearance + chamfer) must keep a positive size: the smallest inradius-like
  // distance of the outline is its nearest edge from the centre.
  const auto outline = hole_outline(color);
  double nearest_edge = 1e300;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d e = (outline[(i + 1) % outline.size()] - outline[i]).normalized();
    nearest_edge = std::min(nearest_edge, std::abs(e.x() * outline[i].y() - e.y() * outline[i].x()));
  }
  if (!(o.clearance_mm + o.chamfer_mm < 0.8 * nearest_edge))
    return bad("peg: clearance + chamfer leave almost nothing of the " + std::string(color_name(color)) + " nub");
  const double shaft_start = hole_section(color).mouth_mm + o.ball_gap_mm;
  if (!(root_mm > shaft_start + o.boss_length_mm))
    return bad("peg: the root must lie beyond the mouth + ball gap + boss length");
  return {};
}

TriangleMesh peg_mesh_local(Color color, double root_mm, const PegShapeOptions& o) {
  if (Status st = check_peg_options(color, root_mm, o); !st) throw std::invalid_argument(st.error().message);
  const HoleSection section = hole_section(color);
  const double tip = section.mouth_mm - o.nub_length_mm;
  const double shaft_start = section.mouth_mm + o.ball_gap_mm;
  const auto nub = nub_outline(color, o.clearance_mm);
  const auto shaft = shaft_outline(color, o);

  struct Ring {
    std::vector<Eigen::Vector2d> outline;
    double z;
  };
  std::vector<Ring> rings;
  if (o.chamfer_mm > 0) rings.push_back({offset_inward(hole_outline(color), o.clearance_mm + o.chamfer_mm), tip});
  rings.push_back({nub, tip + o.chamfer_mm});
  rings.push_back({nub, shaft_start});
  rings.push_back({shaft, shaft_start});  // the shoulder: a flat annulus facing the ball
  rings.push_back({shaft, root_mm - o.boss_length_mm});
  rings.push_back({scaled(shaft, o.boss_scale), root_mm});

  TriangleMesh mesh;
  const int n = static_cast<int>(nub.size());
  for (const Ring& r : rings)
    for (const auto& p : r.outline) mesh.vertices.emplace_back(p.x(), p.y(), r.z);
  const auto at = [n](int ring, int i) { return ring * n + (i % n); };
  const int last = static_cast<int>(rings.size()) - 1;
  // Caps, fanned from corner 0: the tip faces -z, the root +z.
  for (int i = 1; i + 1 < n; ++i) {
    mesh.triangles.push_back({at(0, 0), at(0, i + 1), at(0, i)});
    mesh.triangles.push_back({at(last, 0), at(last, i), at(last, i + 1)});
  }
  // Sides: rings counter-clockwise seen from +z, so (a_i, a_i+1, b_i+1) faces outward.
  for (int r = 0; r < last; ++r)
    for (int i = 0; i < n; ++i) {
      mesh.triangles.push_back({at(r, i), at(r, i + 1), at(r + 1, i + 1)});
      mesh.triangles.push_back({at(r, i), at(r + 1, i + 1), at(r + 1, i)});
    }
  return mesh;
}

Eigen::Matrix3d hole_rotation(int hole_index) {
  const HoleFrame f = hole_frame(hole_index);
  Eigen::Matrix3d m;
  m.col(0) = f.ref;
  m.col(1) = f.axis.cross(f.ref);
  m.col(2) = f.axis;
  return m;
}

TriangleMesh peg_mesh(const Frame& frame, int ball, int hole_index, double root_mm, const PegShapeOptions& options) {
  TriangleMesh mesh = peg_mesh_local(hole(hole_index).color, root_mm, options);
  const Eigen::Matrix3d r = frame.transform.rotation * hole_rotation(hole_index);
  const Eigen::Vector3d centre = frame.ball_mm(ball);
  for (auto& v : mesh.vertices) v = r * v + centre;
  return mesh;
}

double peg_shaft_radius(Color color, const PegShapeOptions& options) {
  double r = 0;
  for (const auto& p : shaft_outline(color, options)) r = std::max(r, p.norm());
  return r;
}

double peg_boss_radius(Color color, const PegShapeOptions& options) {
  return options.boss_scale * peg_shaft_radius(color, options);
}

}  // namespace zomefab
