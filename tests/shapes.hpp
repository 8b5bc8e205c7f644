// Small generated shapes with exactly known properties, shared by the tests.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/picture.hpp"

namespace zomefab::test {

// An axis-aligned box [lo, hi], outward, 12 triangles.
inline TriangleMesh make_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// An icosphere (icosahedron subdivided `levels` times, picture.hpp's sphere_mesh), scaled to
// semi-axes (rx, ry, rz) about c.
inline TriangleMesh make_ellipsoid(const Eigen::Vector3d& c, const Eigen::Vector3d& radii, int levels = 3) {
  TriangleMesh m = sphere_mesh(Eigen::Vector3d::Zero(), 1.0, levels);
  for (auto& p : m.vertices) p = c + radii.cwiseProduct(p);
  return m;
}

inline TriangleMesh make_cube(double side) { return make_box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(side)); }

// `b`'s vertices and triangles added to `a` (a second component; nothing is welded).
inline void append_mesh(TriangleMesh& a, const TriangleMesh& b) {
  const int base = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back({base + t[0], base + t[1], base + t[2]});
}

// Two outward boxes in one mesh that overlap, no two faces in one plane: each component is
// closed, manifold and consistently wound, but the surfaces cross along a closed loop.
inline TriangleMesh make_overlapping_boxes() {
  TriangleMesh m = make_box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(2));
  append_mesh(m, make_box(Eigen::Vector3d(1, 0.5, 0.75), Eigen::Vector3d(3, 2.5, 2.75)));
  return m;
}

// An icosphere of radius 10 (1280 triangles) with one vertex pulled through the far side, 5
// beyond it: a spike through the opposite wall, which CGAL's repair removes.
inline TriangleMesh make_spiked_sphere() {
  TriangleMesh m = make_ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10), 3);
  m.vertices[0] *= -1.5;
  return m;
}

// The unit cube with its corner (1, 1, 1) pushed through the bottom face (z = 0): one closed,
// manifold, consistently wound component whose surface passes through itself.
inline TriangleMesh make_pierced_cube() {
  TriangleMesh m = make_cube(1);
  m.vertices[7] = {0.6, 0.7, -0.5};
  return m;
}

// A frame of one Zome cube with edge `part` (B0 by default), placed with its first ball at `at` mm.
inline Frame make_cube_frame(const std::string& part = "B0", const Eigen::Vector3d& at = Eigen::Vector3d::Zero()) {
  Frame f;
  f.transform.translation = at;
  const auto p = *find_part(part);
  const GVec3 ex = strut_vector(0, p), ey = strut_vector(1, p), ez = strut_vector(2, p);
  for (int c = 0; c < 8; ++c) {
    GVec3 v{};
    if (c & 1) v = v + ex;
    if (c & 2) v = v + ey;
    if (c & 4) v = v + ez;
    f.add_ball(v);
  }
  for (int c = 0; c < 8; ++c)
    for (int axis = 0; axis < 3; ++axis)
      if (((c >> axis) & 1) == 0) f.add_strut(c, c | (1 << axis));
  return f;
}

// A box whose faces are n × n grids (welded, closed): vertices close enough for the sweep's
// vertex rays to meet the frame's balls and struts.
inline TriangleMesh make_fine_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n) {
  TriangleMesh m;
  std::map<std::array<long long, 3>, int> index;
  const auto vertex = [&](const Eigen::Vector3d& p) {
    const std::array<long long, 3> k{std::llround(p.x() * 1e6), std::llround(p.y() * 1e6), std::llround(p.z() * 1e6)};
    const auto it = index.find(k);
    if (it != index.end()) return it->second;
    m.vertices.push_back(p);
    return index[k] = static_cast<int>(m.vertices.size() - 1);
  };
  const Eigen::Vector3d size = hi - lo;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto at = [&](int i, int j) {
        Eigen::Vector3d p = lo;
        p[axis] += side * size[axis];
        p[u] += size[u] * i / n;
        p[v] += size[v] * j / n;
        return vertex(p);
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
          if (side == 1) m.triangles.push_back({a, b, c}), m.triangles.push_back({a, c, d});
          else m.triangles.push_back({a, c, b}), m.triangles.push_back({a, d, c});
        }
    }
  return m;
}

// The boundary of a union of grid cells: cell (i, j, k) spans [xs[i], xs[i+1]] x ... and is
// solid where solid(i, j, k); every axis is first refined to steps of at most `step`, so the
// faces are squares that meet without T-junctions. Closed and outward when no two solid cells
// meet only along an edge or at a corner. `solid` is asked for the refined cell's centre.
template <class Solid>
TriangleMesh make_cells(std::array<std::vector<double>, 3> axes, double step, Solid solid) {
  for (auto& a : axes) {
    std::vector<double> fine;
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
      const int n = std::max(1, static_cast<int>(std::ceil((a[i + 1] - a[i]) / step - 1e-9)));
      for (int k = 0; k < n; ++k) fine.push_back(a[i] + (a[i + 1] - a[i]) * k / n);
    }
    fine.push_back(a.back());
    a = std::move(fine);
  }
  const std::array<int, 3> n{static_cast<int>(axes[0].size()) - 1, static_cast<int>(axes[1].size()) - 1, static_cast<int>(axes[2].size()) - 1};
  const auto inside = [&](std::array<int, 3> c) {
    for (int d = 0; d < 3; ++d)
      if (c[d] < 0 || c[d] >= n[d]) return false;
    return solid(Eigen::Vector3d((axes[0][c[0]] + axes[0][c[0] + 1]) / 2, (axes[1][c[1]] + axes[1][c[1] + 1]) / 2,
                                 (axes[2][c[2]] + axes[2][c[2] + 1]) / 2));
  };
  TriangleMesh m;
  std::map<std::array<int, 3>, int> index;
  const auto vertex = [&](std::array<int, 3> g) {
    const auto [it, fresh] = index.emplace(g, static_cast<int>(m.vertices.size()));
    if (fresh) m.vertices.emplace_back(axes[0][g[0]], axes[1][g[1]], axes[2][g[2]]);
    return it->second;
  };
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const std::array<int, 3> c{i, j, k};
        if (!inside(c)) continue;
        for (int d = 0; d < 3; ++d)
          for (int side = 0; side < 2; ++side) {
            std::array<int, 3> o = c;
            o[d] += side ? 1 : -1;
            if (inside(o)) continue;
            const int u = (d + 1) % 3, v = (d + 2) % 3;
            std::array<int, 3> g = c;
            g[d] += side;
            std::array<int, 3> g1 = g, g2 = g, g3 = g;
            g1[u] += 1, g2[u] += 1, g2[v] += 1, g3[v] += 1;
            const int a = vertex(g), b = vertex(g1), e = vertex(g2), f = vertex(g3);
            // (u, v, d) is right-handed: counter-clockwise seen from +d is outward on the + side.
            if (side) {
              m.triangles.push_back({a, b, e});
              m.triangles.push_back({a, e, f});
            } else {
              m.triangles.push_back({a, e, b});
              m.triangles.push_back({a, f, e});
            }
          }
      }
  return m;
}

}  // namespace zomefab::test
