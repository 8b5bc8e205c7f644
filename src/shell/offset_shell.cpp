// The shell's inner surface: the model's exact signed-distance band (shell/shell_band.hpp)
// meshed at -thickness. One of the two shell translation units with OpenVDB.
//
// Quads of volumeToMesh are split along the diagonal that agrees with the field's gradient; the
// mesh is reversed so that its signed volume is negative (faces into the hollow). Checked:
// closed and manifold (analyze_mesh); measured: max | d(vertex, outer) - t | with CGAL's exact
// distance, and triangles whose normal points toward the outer surface.
#include <algorithm>
#include <cmath>
#include <new>
#include <string>
#include <vector>

#include "shell/shell_band.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/shell.hpp"

namespace zomefab {

using detail::fmt_mm;
using detail::signed_volume;

Result<Shell> make_shell(const TriangleMesh& outer_mm, const ShellOptions& options) {
  const double t = options.thickness_mm, h = options.voxel_mm;
  if (!std::isfinite(t) || t <= 0)
    return make_error(ErrorCode::kInvalidArgument, "shell: the thickness must be a positive number of millimetres (got " + fmt_mm(t) + ")");
  if (!std::isfinite(h) || h <= 0)
    return make_error(ErrorCode::kInvalidArgument, "shell: the voxel size must be a positive number of millimetres (got " + fmt_mm(h) + ")");
  if (h > t / 2)
    return make_error(ErrorCode::kInvalidArgument, "shell: the voxel size (" + fmt_mm(h) + " mm) must be at most half the thickness (" + fmt_mm(t / 2) + " mm)");
  if (!std::isfinite(options.adaptivity) || options.adaptivity < 0 || options.adaptivity > 1)
    return make_error(ErrorCode::kInvalidArgument, "shell: the adaptivity must be in [0, 1] (got " + fmt_mm(options.adaptivity) + ")");
  if (outer_mm.triangles.empty()) return make_error(ErrorCode::kInvalidMesh, "shell: the mesh has no triangles");
  Eigen::AlignedBox3d box;
  for (const auto& v : outer_mm.vertices) {
    if (!v.allFinite()) return make_error(ErrorCode::kInvalidMesh, "shell: the mesh has a non-finite coordinate");
    box.extend(v);
  }
  double area = 0;
  for (const auto& tri : outer_mm.triangles) {
    for (int i : tri)
      if (i < 0 || static_cast<std::size_t>(i) >= outer_mm.vertices.size())
        return make_error(ErrorCode::kInvalidMesh, "shell: a triangle refers to a missing vertex");
    const Eigen::Vector3d& a = outer_mm.vertices[static_cast<std::size_t>(tri[0])];
    area += 0.5 * (outer_mm.vertices[static_cast<std::size_t>(tri[1])] - a).cross(outer_mm.vertices[static_cast<std::size_t>(tri[2])] - a).norm();
  }
  // Memory guard on the stored band (not the bounding box: only a band is stored).
  const auto estimate = [&](double size) { return area / (size * size) * detail::band_layers(t, size); };
  if (!(estimate(h) <= options.max_voxels)) {
    double ok = h * std::sqrt(estimate(h) / options.max_voxels);
    while (estimate(ok) > options.max_voxels) ok *= 1.01;
    std::string advice = ok <= t / 2 ? "use voxels of at least " + fmt_mm(std::ceil(ok * 100) / 100) + " mm"
                                     : "no voxel size of at most half the thickness fits; raise the limit or scale the model down";
    return make_error(ErrorCode::kInvalidArgument, "shell: about " + fmt_mm(estimate(h)) + " voxels of " + fmt_mm(h) +
                                                       " mm exceed the limit of " + fmt_mm(options.max_voxels) + "; " + advice);
  }

  Shell shell;
  shell.outer = outer_mm;
  shell.outer_volume_mm3 = signed_volume(outer_mm);
  const double in_band = std::ceil(t / h) + 3, ex_band = 2;
  TriangleMesh& inner = shell.inner;
  try {
    detail::DistanceBand band = detail::make_distance_band(outer_mm, h, in_band, ex_band);
    if (!band.dist) return make_error(ErrorCode::kInvalidMesh, "shell: the mesh gave an empty volume (not closed at " + fmt_mm(h) + " mm voxels?)");
    band.closest = nullptr;
    shell.repair_sweeps = band.repair_sweeps;
    shell.stored_voxels = static_cast<std::size_t>(band.dist->tree().activeVoxelCount());
    // Normals toward increasing distance (out of the hollow), then reversed: into the hollow.
    inner = detail::mesh_level_set(*band.dist, -t, options.adaptivity, &shell.dropped_degenerate);
    for (auto& tr : inner.triangles) std::swap(tr[1], tr[2]);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInvalidArgument, "shell: out of memory; use larger voxels than " + fmt_mm(h) + " mm");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInternal, std::string("shell: OpenVDB failed: ") + e.what());
  }

  if (!inner.triangles.empty()) {
    const MeshReport report = analyze_mesh(inner);
    if (!report.closed() || !report.manifold() || !report.consistently_oriented())
      return make_error(ErrorCode::kInternal, "shell: the inner surface at " + fmt_mm(h) + " mm voxels is not a closed consistent manifold (" +
                                                     std::to_string(report.open_edges) + " open edges, " +
                                                     std::to_string(report.nonmanifold_edges) + " non-manifold edges, " +
                                                     std::to_string(report.nonmanifold_vertices) + " non-manifold vertices, " +
                                                     std::to_string(report.misoriented_edges) + " misoriented edges)");
    shell.inner_components = report.components;
    shell.inner_volume_mm3 = -signed_volume(inner);

    // Measured offset error and flipped triangles, against the exact surface.
    const SurfaceDistance exact(outer_mm);
    (void)exact.unsigned_distance(inner.vertices.front());  // builds any lazy search structure once
    tbb::combinable<double> worst([] { return 0.0; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, inner.vertices.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      double& w = worst.local();
      for (std::size_t i = r.begin(); i != r.end(); ++i) w = std::max(w, std::abs(exact.unsigned_distance(inner.vertices[i]) - t));
    });
    shell.inner_offset_error_mm = worst.combine([](double a, double b) { return std::max(a, b); });
    tbb::combinable<std::size_t> flipped([] { return std::size_t{0}; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, inner.triangles.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      std::size_t& f = flipped.local();
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const auto& tr = inner.triangles[i];
        const Eigen::Vector3d& a = inner.vertices[static_cast<std::size_t>(tr[0])];
        const Eigen::Vector3d& b = inner.vertices[static_cast<std::size_t>(tr[1])];
        const Eigen::Vector3d& c = inner.vertices[static_cast<std::size_t>(tr[2])];
        const Eigen::Vector3d centroid = (a + b + c) / 3, n = (b - a).cross(c - a);
        // Facing the hollow: away from the outer surface.
        if ((exact.closest_point(centroid) - centroid).dot(n) > 0) ++f;
      }
    });
    shell.flipped_triangles = flipped.combine([](std::size_t a, std::size_t b) { return a + b; });
  }
  shell.shell_volume_mm3 = shell.outer_volume_mm3 - shell.inner_volume_mm3;
  return shell;
}

}  // namespace zomefab
