#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "mesh/convex_hull_2d.hpp"
#include "mesh/convex_hull_3d.hpp"
#include "zomefab/printer.hpp"

namespace zomefab {

const std::vector<Printer>& printers() {
  static const std::vector<Printer> p = {
      {"ultimaker3", {215, 215, 200}}, {"prusa-mk4", {250, 210, 220}}, {"prusa-mk3s", {250, 210, 210}},
      {"ender3", {220, 220, 250}},     {"bambu-x1", {256, 256, 256}},
  };
  return p;
}

Result<Printer> parse_printer(const std::string& spec) {
  for (const Printer& p : printers())
    if (p.name == spec) return p;
  const auto bad_size = [&] {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("printer '{}': give a known name ({}), custom:WxDxH in mm, or a JSON profile file", spec, [] {
                        std::string n;
                        for (const Printer& p : printers()) n += (n.empty() ? "" : ", ") + p.name;
                        return n;
                      }()));
  };
  if (spec.rfind("custom:", 0) == 0) {
    double v[3];
    char x1 = 0, x2 = 0;
    char tail = 0;
    if (std::sscanf(spec.c_str() + 7, "%lf%c%lf%c%lf%c", &v[0], &x1, &v[1], &x2, &v[2], &tail) != 5 || x1 != 'x' || x2 != 'x')
      return bad_size();
    if (!(v[0] > 0 && v[1] > 0 && v[2] > 0 && v[0] < 1e4 && v[1] < 1e4 && v[2] < 1e4))
      return make_error(ErrorCode::kInvalidArgument, fmt::format("printer '{}': sizes must be positive mm below 10 m", spec));
    return Printer{"custom", {v[0], v[1], v[2]}};
  }
  std::ifstream in(spec);
  if (!in) return bad_size();
  try {
    const auto j = nlohmann::json::parse(in);
    const auto& b = j.at("build_mm");
    Printer p{j.value("name", std::string("custom")), {b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>()}};
    // The bounds custom:WxDxH has: a profile's 1e300 mm bed passed as a printer that fits anything.
    if (!(p.build_mm.minCoeff() > 0 && p.build_mm.maxCoeff() < 1e4))
      return make_error(ErrorCode::kInvalidArgument, fmt::format("printer file {}: sizes must be positive mm below 10 m", spec));
    return p;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kFormat, fmt::format("printer file {}: expected {{\"name\": ..., \"build_mm\": [x, y, z]}} ({})", spec, e.what()));
  }
}

namespace {

Eigen::Vector3d tri_normal_area(const TriangleMesh& m, const std::array<int, 3>& t, double& area) {
  const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
  const Eigen::Vector3d n = (m.vertices[static_cast<std::size_t>(t[1])] - a).cross(m.vertices[static_cast<std::size_t>(t[2])] - a);
  area = 0.5 * n.norm();
  return area > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
}

}  // namespace

namespace {

// Support area and volume under `up` in one pass (support_area and support_volume).
std::pair<double, double> support_figures(const TriangleMesh& piece, const Eigen::Vector3d& up_in, double overhang_angle_deg) {
  const Eigen::Vector3d up = up_in.normalized();
  double lo = std::numeric_limits<double>::infinity();
  for (const auto& v : piece.vertices) lo = std::min(lo, v.dot(up));
  const double limit = std::sin(overhang_angle_deg * std::numbers::pi / 180);
  double area = 0, volume = 0;
  for (const auto& t : piece.triangles) {
    double a = 0;
    const Eigen::Vector3d n = tri_normal_area(piece, t, a);
    const double down = -n.dot(up);
    if (down <= limit) continue;
    double h = 0;
    bool on_bed = true;
    for (int c : t) {
      const double z = piece.vertices[static_cast<std::size_t>(c)].dot(up) - lo;
      h += z;
      on_bed = on_bed && z <= 0.1;
    }
    if (!on_bed) area += a;
    volume += a * down * h / 3;
  }
  return {area, volume};
}

}  // namespace

double support_area(const TriangleMesh& piece, const Eigen::Vector3d& up, double overhang_angle_deg) {
  return support_figures(piece, up, overhang_angle_deg).first;
}

double support_volume(const TriangleMesh& piece, const Eigen::Vector3d& up, double overhang_angle_deg) {
  return support_figures(piece, up, overhang_angle_deg).second;
}

PrintOrientation best_print_orientation(const TriangleMesh& piece, const Printer& printer, const OrientationOptions& o) {
  // Candidate up directions: the axes, the largest flat faces (lying on the bed), a spread.
  std::vector<Eigen::Vector3d> ups;
  const bool pegs = o.peg_up.norm() > 0.5;
  if (pegs) ups.push_back(o.peg_up.normalized());
  for (int a = 0; a < 3; ++a)
    for (double s : {1.0, -1.0}) ups.push_back(s * Eigen::Vector3d::Unit(a));
  std::vector<std::pair<double, Eigen::Vector3d>> faces;
  for (const auto& t : piece.triangles) {
    double a = 0;
    const Eigen::Vector3d n = tri_normal_area(piece, t, a);
    if (a > 0) faces.emplace_back(a, n);
  }
  std::sort(faces.begin(), faces.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  for (std::size_t i = 0; i < std::min<std::size_t>(faces.size(), 24); ++i) ups.push_back(-faces[i].second);
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < o.up_directions; ++i) {  // Fibonacci sphere
    const double z = 1 - 2 * (i + 0.5) / o.up_directions, r = std::sqrt(1 - z * z);
    ups.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }

  // Footprints and heights are the hull's: its corners stand for all the vertices.
  const std::vector<Eigen::Vector3d> corners = detail::convex_hull_corners(piece.vertices);
  const Eigen::Vector3d room = printer.build_mm - Eigen::Vector3d(2 * o.margin_mm, 2 * o.margin_mm, o.margin_mm);
  PrintOrientation best;
  double best_score = std::numeric_limits<double>::infinity();
  double best_overflow = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& up : ups) {
    const Eigen::Matrix3d R_up = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<Eigen::Vector2d> flat;
    flat.reserve(corners.size());
    double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
    for (const auto& v : corners) {
      const Eigen::Vector3d q = R_up * v;
      flat.emplace_back(q.x(), q.y());
      zmin = std::min(zmin, q.z());
      zmax = std::max(zmax, q.z());
    }
    const double height = zmax - zmin;
    const auto h = detail::convex_hull_2d(std::move(flat));
    const auto [support, column] = support_figures(piece, up, o.overhang_angle_deg);
    const double tilt = pegs ? o.peg_tilt_weight * (1 - up.normalized().dot(o.peg_up.normalized())) : 0.0;
    for (int k = 0; k < o.yaw_steps; ++k) {
      const double yaw = std::numbers::pi * k / o.yaw_steps;  // 0..180°: the swap of x and y is covered
      const double c = std::cos(yaw), s = std::sin(yaw);
      double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
      for (const auto& p : h) {
        const double x = c * p.x() - s * p.y(), y = s * p.x() + c * p.y();
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
      const Eigen::Vector3d ext(x1 - x0, y1 - y0, height);
      const bool fits = ext.x() <= room.x() && ext.y() <= room.y() && ext.z() <= room.z();
      const double overflow = std::max({ext.x() / room.x(), ext.y() / room.y(), ext.z() / room.z()});
      const double score = support + o.support_volume_weight * column + o.height_weight * height + tilt;
      const bool better = fits ? (!best.fits || score < best_score - 1e-9)
                               : (!best.fits && overflow < best_overflow - 1e-12);
      if (!better) continue;
      best.fits = fits;
      best_score = fits ? score : best_score;
      best_overflow = overflow;
      const Eigen::Matrix3d R_yaw = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      best.rotation = R_yaw * R_up;
      best.extent_mm = ext;
      best.support_area_mm2 = support;
      best.support_volume_mm3 = column;
      best.translation = Eigen::Vector3d(o.margin_mm - x0, o.margin_mm - y0, -zmin);
    }
  }
  return best;
}

TriangleMesh transformed(const TriangleMesh& mesh, const PrintOrientation& o) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = o.to_printer(v);
  return out;
}

}  // namespace zomefab
