#include "zomefab/surface_samples.hpp"

#include <algorithm>
#include <cmath>

#include "frame/work_frame.hpp"

namespace zomefab {

double surface_area(const TriangleMesh& mesh) {
  double a = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& p = mesh.vertices[static_cast<std::size_t>(t[0])];
    a += 0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - p).cross(mesh.vertices[static_cast<std::size_t>(t[2])] - p).norm();
  }
  return a;
}

SurfaceSamples sample_surface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed) {
  SurfaceSamples out;
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& p = mesh.vertices[static_cast<std::size_t>(t[0])];
    out.area += 0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - p).cross(mesh.vertices[static_cast<std::size_t>(t[2])] - p).norm();
    cumulative.push_back(out.area);
  }
  if (mesh.triangles.empty() || out.area <= 0 || count == 0) return out;
  detail::Rng rng(seed);
  out.points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    // Stratified by area: sample i falls in the i-th slice of the cumulative area.
    const double target = (static_cast<double>(i) + rng.uniform()) / static_cast<double>(count) * out.area;
    const std::size_t t = std::min<std::size_t>(
        static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin()),
        mesh.triangles.size() - 1);
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    out.points.push_back(a + u * (b - a) + v * (c - a));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    out.normals.push_back(n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ());
    out.triangles.push_back(static_cast<int>(t));
  }
  return out;
}

}  // namespace zomefab
