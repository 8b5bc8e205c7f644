// Thin walls and gaps of the model (thin_features.hpp).
#include "shell/thin_features.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>

#include "zomefab/surface_query.hpp"

namespace zomefab::detail {

ThinFeatures thin_feature_shift(const TriangleMesh& m, double min_feature) {
  ThinFeatures out;
  const SurfaceRaycaster rays(m);
  // Per triangle and corner: the largest shift out (wall) and in (gap) at the centroid and at a
  // point near the corner (a quarter of the way to the centroid: knife edges thin toward them).
  struct Shifts {
    std::array<double, 3> wall{}, gap{};
    double area = 0;
  };
  std::vector<Shifts> shifts(m.triangles.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.triangles.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const auto& tr = m.triangles[f];
      const std::array<Eigen::Vector3d, 3> v = {m.vertices[static_cast<std::size_t>(tr[0])], m.vertices[static_cast<std::size_t>(tr[1])],
                                                m.vertices[static_cast<std::size_t>(tr[2])]};
      const Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
      if (!(n.norm() > 0)) continue;
      Shifts& sh = shifts[f];
      sh.area = n.norm() / 2;
      const Eigen::Vector3d out_dir = n.normalized(), centroid = (v[0] + v[1] + v[2]) / 3;
      constexpr double kStart = 1e-4;  // mm off the triangle's own plane
      const auto shift_at = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& dir) {
        const auto hit = rays.first_hit(p + kStart * dir, dir);
        return hit && hit->t + kStart < min_feature ? (min_feature - hit->t - kStart) / 2 : 0.0;
      };
      const double wall_c = shift_at(centroid, -out_dir), gap_c = shift_at(centroid, out_dir);
      for (std::size_t k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = 0.75 * v[k] + 0.25 * centroid;
        sh.wall[k] = std::max(wall_c, shift_at(p, -out_dir));
        sh.gap[k] = std::max(gap_c, shift_at(p, out_dir));
      }
    }
  });
  std::vector<double> out_shift(m.vertices.size(), 0.0), in_shift(m.vertices.size(), 0.0);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const Shifts& sh = shifts[f];
    if (std::max({sh.wall[0], sh.wall[1], sh.wall[2]}) > 0) ++out.wall_triangles, out.wall_area_mm2 += sh.area;
    if (std::max({sh.gap[0], sh.gap[1], sh.gap[2]}) > 0) ++out.gap_triangles, out.gap_area_mm2 += sh.area;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto vk = static_cast<std::size_t>(m.triangles[f][k]);
      out_shift[vk] = std::max(out_shift[vk], sh.wall[k]);
      in_shift[vk] = std::max(in_shift[vk], sh.gap[k]);
    }
  }
  out.vertex_shift_mm.resize(m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) out.vertex_shift_mm[v] = out_shift[v] - in_shift[v];
  return out;
}

}  // namespace zomefab::detail
