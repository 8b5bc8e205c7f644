// The rasterizer and PNG writer (picture.hpp). A few hundred thousand triangles at 800 px take a
// fraction of a second: scanline over each triangle's box with barycentric tests and a z-buffer.
#include "zomefab/picture.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <Eigen/Geometry>

namespace zomefab {

std::array<std::uint8_t, 3> piece_colour(int i) {
  const double h = std::fmod(0.13 + 0.618033988749895 * i, 1.0) * 6.0;
  const double s = 0.55, v = 0.92;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  const auto byte = [](double x) { return static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround(x * 255)), 0, 255)); };
  return {byte(r), byte(g), byte(b)};
}

Picture draw_meshes(const std::vector<DrawnMesh>& meshes, const Eigen::Vector3d& direction, const Eigen::Vector3d& up_in, int width,
                    int height) {
  Picture pic;
  pic.width = width;
  pic.height = height;
  pic.rgb.assign(static_cast<std::size_t>(width) * height * 3, 238);
  const Eigen::Vector3d d = direction.normalized();
  Eigen::Vector3d up = (up_in - up_in.dot(d) * d);
  if (up.norm() < 1e-9) up = d.unitOrthogonal();
  up.normalize();
  const Eigen::Vector3d right = d.cross(up).normalized();
  // The box of everything in view coordinates.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& m : meshes)
    for (const auto& v : m.mesh->vertices) {
      const Eigen::Vector3d p = v + m.offset;
      x0 = std::min(x0, p.dot(right)), x1 = std::max(x1, p.dot(right));
      y0 = std::min(y0, p.dot(up)), y1 = std::max(y1, p.dot(up));
    }
  if (!(x1 > x0) || !(y1 > y0)) return pic;
  const double margin = 0.06;
  const double scale = std::min(width * (1 - 2 * margin) / (x1 - x0), height * (1 - 2 * margin) / (y1 - y0));
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  std::vector<float> depth(static_cast<std::size_t>(width) * height, std::numeric_limits<float>::infinity());
  const Eigen::Vector3d light = (-d + 0.6 * up).normalized();
  for (const auto& m : meshes) {
    const auto& mesh = *m.mesh;
    std::vector<Eigen::Vector3d> s(mesh.vertices.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Eigen::Vector3d p = mesh.vertices[i] + m.offset;
      s[i] = Eigen::Vector3d(width / 2.0 + (p.dot(right) - cx) * scale, height / 2.0 - (p.dot(up) - cy) * scale, p.dot(d));
    }
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d &a = s[t[0]], &b = s[t[1]], &c = s[t[2]];
      const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      if (n.norm() == 0) continue;
      const Eigen::Vector3d nn = n.normalized();
      // Two-sided: a face seen from behind is lit as its other side.
      const double facing = std::abs(nn.dot(light));
      const double shade = 0.35 + 0.65 * facing;
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      if (std::abs(area) < 1e-12) continue;
      const int px0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
      const int px1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
      const int py0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
      const int py1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
      for (int y = py0; y <= py1; ++y)
        for (int x = px0; x <= px1; ++x) {
          const double qx = x + 0.5, qy = y + 0.5;
          const double w0 = ((b.x() - qx) * (c.y() - qy) - (b.y() - qy) * (c.x() - qx)) / area;
          const double w1 = ((c.x() - qx) * (a.y() - qy) - (c.y() - qy) * (a.x() - qx)) / area;
          const double w2 = 1 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const float z = static_cast<float>(w0 * a.z() + w1 * b.z() + w2 * c.z());
          const std::size_t k = static_cast<std::size_t>(y) * width + x;
          if (z >= depth[k]) continue;
          depth[k] = z;
          for (int ch = 0; ch < 3; ++ch) pic.rgb[k * 3 + ch] = static_cast<std::uint8_t>(std::clamp(m.colour[ch] * shade, 0.0, 255.0));
        }
    }
  }
  return pic;
}

namespace {

void put_u32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<char>((v >> s) & 0xff));
}

void chunk(std::string& out, const char* type, const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  std::string body(type, 4);
  body += data;
  out += body;
  put_u32(out, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

}  // namespace

std::string png_bytes(const Picture& p) {
  std::string raw;
  raw.reserve(static_cast<std::size_t>(p.height) * (p.width * 3 + 1));
  for (int y = 0; y < p.height; ++y) {
    raw.push_back(0);  // filter: none
    raw.append(reinterpret_cast<const char*>(p.rgb.data()) + static_cast<std::size_t>(y) * p.width * 3, static_cast<std::size_t>(p.width) * 3);
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()), 9) != Z_OK)
    return {};
  packed.resize(size);
  std::string out("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(p.width));
  put_u32(ihdr, static_cast<std::uint32_t>(p.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, no filter, no interlace
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", packed);
  chunk(out, "IEND", "");
  return out;
}

TriangleMesh sphere_mesh(const Eigen::Vector3d& centre, double radius, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  TriangleMesh m;
  for (const auto& p : v) m.vertices.push_back(centre + radius * p);
  m.triangles = f;
  return m;
}

TriangleMesh cylinder_mesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, int sides) {
  TriangleMesh m;
  const Eigen::Vector3d axis = (b - a).normalized();
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  for (int i = 0; i < sides; ++i) {
    const double ang = 2 * std::numbers::pi * i / sides;
    const Eigen::Vector3d r = radius * (std::cos(ang) * u + std::sin(ang) * w);
    m.vertices.push_back(a + r);
    m.vertices.push_back(b + r);
  }
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    m.triangles.push_back({2 * i, 2 * j, 2 * i + 1});
    m.triangles.push_back({2 * i + 1, 2 * j, 2 * j + 1});
  }
  return m;  // open at the ends: the balls cover them
}

}  // namespace zomefab
