// A colour preview of the frame in model millimetres: balls as small spheres, struts as
// hexagonal prisms from ball surface to ball surface. ASCII PLY with per-vertex colours.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/preview.hpp"

namespace zomefab {

namespace {

using Rgb = std::array<int, 3>;

struct ColouredMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Rgb> colours;
  std::vector<std::array<int, 3>> faces;
};

// Unit icosahedron subdivided once (42 vertices, 80 triangles), wound outward.
const TriangleMesh& unit_sphere() {
  static const TriangleMesh sphere = [] {
    const double t = kPhi;
    std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v) p.normalize();
    const std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    std::map<std::pair<int, int>, int> midpoints;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = midpoints.find(key); it != midpoints.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      const int i = static_cast<int>(v.size()) - 1;
      midpoints[key] = i;
      return i;
    };
    TriangleMesh m;
    for (const auto& tri : f) {
      const int a = mid(tri[0], tri[1]), b = mid(tri[1], tri[2]), c = mid(tri[2], tri[0]);
      m.triangles.push_back({tri[0], a, c});
      m.triangles.push_back({tri[1], b, a});
      m.triangles.push_back({tri[2], c, b});
      m.triangles.push_back({a, b, c});
    }
    m.vertices = std::move(v);
    return m;
  }();
  return sphere;
}

void add_ball(ColouredMesh& out, const Eigen::Vector3d& centre, double radius) {
  const TriangleMesh& s = unit_sphere();
  const int base = static_cast<int>(out.vertices.size());
  for (const auto& p : s.vertices) {
    out.vertices.push_back(centre + radius * p);
    out.colours.push_back({230, 230, 230});
  }
  for (const auto& t : s.triangles) out.faces.push_back({base + t[0], base + t[1], base + t[2]});
}

// A closed hexagonal prism from p to q, wound outward.
void add_prism(ColouredMesh& out, const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius, Rgb colour) {
  const Eigen::Vector3d axis = (q - p).normalized();
  const Eigen::Vector3d helper = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = axis.cross(helper).normalized();
  const Eigen::Vector3d w = axis.cross(u);  // (u, w, axis) right-handed
  constexpr int kSides = 6;
  const int base = static_cast<int>(out.vertices.size());
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < kSides; ++k) {
      const double a = 2 * M_PI * k / kSides;
      out.vertices.push_back((end == 0 ? p : q) + radius * (std::cos(a) * u + std::sin(a) * w));
      out.colours.push_back(colour);
    }
  for (int k = 0; k < kSides; ++k) {
    const int k1 = (k + 1) % kSides;
    const int a0 = base + k, a1 = base + k1, b0 = base + kSides + k, b1 = base + kSides + k1;
    out.faces.push_back({a0, a1, b1});
    out.faces.push_back({a0, b1, b0});
  }
  for (int k = 1; k + 1 < kSides; ++k) {
    out.faces.push_back({base, base + k + 1, base + k});                            // start cap, facing -axis
    out.faces.push_back({base + kSides, base + kSides + k, base + kSides + k + 1});  // end cap, facing +axis
  }
}

Rgb strut_colour(Color c) {
  switch (c) {
    case Color::kBlue: return {30, 90, 200};
    case Color::kYellow: return {240, 200, 20};
    case Color::kRed: return {200, 30, 30};
  }
  return {128, 128, 128};
}

}  // namespace

std::string preview_ply(const Frame& frame) {
  ColouredMesh mesh;
  const double r = frame.geometry.ball_radius;
  for (std::size_t i = 0; i < frame.balls.size(); ++i) add_ball(mesh, frame.ball_mm(static_cast<int>(i)), r);
  for (const Strut& s : frame.struts) {
    if (s.ball_a < 0 || s.ball_b < 0 || s.ball_a >= static_cast<int>(frame.balls.size()) ||
        s.ball_b >= static_cast<int>(frame.balls.size()))
      continue;
    const Eigen::Vector3d a = frame.ball_mm(s.ball_a), b = frame.ball_mm(s.ball_b);
    const double len = (b - a).norm();
    if (!(len > 2 * r)) continue;  // balls touch or overlap: nothing visible between them
    const Eigen::Vector3d d = (b - a) / len;
    add_prism(mesh, a + r * d, b - r * d, frame.geometry.strut_radius(s.color), strut_colour(s.color));
  }

  std::string out;
  out.reserve(mesh.vertices.size() * 40 + mesh.faces.size() * 20 + 400);
  out += "ply\nformat ascii 1.0\n";
  out += fmt::format("comment zomefab preview: {} balls, {} struts, model millimetres\n", frame.balls.size(),
                     frame.struts.size());
  out += fmt::format("element vertex {}\n", mesh.vertices.size());
  out += "property float x\nproperty float y\nproperty float z\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += fmt::format("element face {}\n", mesh.faces.size());
  out += "property list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    const auto& c = mesh.colours[i];
    out += fmt::format("{:.4f} {:.4f} {:.4f} {} {} {}\n", v.x(), v.y(), v.z(), c[0], c[1], c[2]);
  }
  for (const auto& f : mesh.faces) out += fmt::format("3 {} {} {}\n", f[0], f[1], f[2]);
  return out;
}

}  // namespace zomefab
