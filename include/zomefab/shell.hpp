// The printed shell: the model's surface (outer, exact) and an inner surface offset inward by the
// shell thickness, from an OpenVDB signed-distance band (meshToVolume, values repaired as in
// vdb_distance.cpp) meshed at isovalue -thickness (volumeToMesh). No OpenVDB in this header;
// src/shell/offset_shell.cpp is its only translation unit.
//
// Where the model is thinner than twice the thickness the iso-surface has no part: the shell is
// solid there. The inner surface is smooth (no voxel staircase), closed and manifold (checked;
// an error otherwise). Triangles facing the model's surface are counted (flipped_triangles): 0 on
// smooth shapes, a few per million at creases of the offset on the shared models.
#pragma once
#include <cstddef>

#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct ShellOptions {
  double thickness_mm = 2.5;  // > 0
  double voxel_mm = 0.5;      // > 0 and at most thickness / 2 (so that no near-surface sign slip reaches the iso-surface)
  double adaptivity = 0.0;    // volumeToMesh's, 0..1 (0: uniform, smooth)
  // Refuse when the estimated stored voxels (surface area / voxel^2 x band layers) exceed this;
  // the message gives a voxel size that fits. Measured peak: about 55 bytes a stored voxel
  // (band, index grid, mesher, inner mesh), so the default keeps the process under ~4 GB.
  double max_voxels = 7e7;
};

struct Shell {
  TriangleMesh outer;  // the model surface (outward), unchanged: exact
  // The inner surface, oriented so that outer + inner bound the shell solid: its triangles face
  // INTO the hollow (reversed w.r.t. an outward closed surface, so its signed volume is < 0).
  // Empty where (or if everywhere) the model is thinner than 2 x thickness.
  TriangleMesh inner;
  double outer_volume_mm3 = 0;
  double inner_volume_mm3 = 0;  // of the hollow (>= 0)
  double shell_volume_mm3 = 0;  // outer - inner
  // max over inner vertices of | exact unsigned distance to the outer surface - thickness |
  // (CGAL, zomefab::SurfaceDistance).
  double inner_offset_error_mm = 0;
  // Inner triangles whose normal points toward the outer surface (closest point at the
  // centroid); 0 expected.
  std::size_t flipped_triangles = 0;
  std::size_t inner_components = 0;
  std::size_t dropped_degenerate = 0;  // quads/triangles with a repeated vertex, dropped
  std::size_t stored_voxels = 0;       // of the distance band
  int repair_sweeps = 0;
};

// Errors (values): thickness or voxel not finite or <= 0, voxel > thickness / 2, adaptivity
// outside [0, 1], an empty mesh or non-finite coordinates, too many voxels (the message gives a
// voxel size that fits), OpenVDB failure or out of memory, an inner surface that is not closed
// and manifold.
Result<Shell> make_shell(const TriangleMesh& outer_mm, const ShellOptions& options = {});

}  // namespace zomefab
