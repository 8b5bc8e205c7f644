// A sampled signed-distance volume of the model (OpenVDB) that answers with guaranteed bounds:
// the fast path of FreeRegion's queries, which fall back to the exact CGAL distance only when the
// bounds cannot decide. No OpenVDB in this header (pimpl); src/mesh/vdb_distance.cpp is the only
// OpenVDB translation unit.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>

#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct DistanceFieldOptions {
  double voxel_mm = 1.0;              // edge of a voxel
  double exterior_band_voxels = 3.0;  // stored band outside the surface (the inside is always filled)
  // Refuse to build when the voxels of the padded bounding box exceed this (memory guard: the
  // build peaks at 10-14 bytes per stored voxel, i.e. per inside voxel; see docs/design.md).
  double max_voxels = 4e8;
};

// Signed distance to a closed, outward triangle mesh (millimetres, positive INSIDE, as
// SurfaceDistance), sampled at voxel centres: the whole inside, however deep, plus a thin band
// outside. bounds(p) brackets the true signed distance at every point of space.
//
// Queries are const and thread-safe (each call uses its own unregistered OpenVDB accessor; the
// volume is never modified after build()). Movable, not copyable.
class DistanceField {
 public:
  static constexpr double kDefaultVoxelMm = 1.0;

  // Errors (as values): voxel size not finite or <= 0, band not finite or < 1 voxel, a mesh with
  // no triangles or non-finite coordinates, a padded bounding box of more than
  // options.max_voxels voxels (the message gives the smallest voxel size that would fit).
  static Result<DistanceField> build(const TriangleMesh& mesh, double voxel_mm = kDefaultVoxelMm);
  static Result<DistanceField> build(const TriangleMesh& mesh, const DistanceFieldOptions& options);

  ~DistanceField();
  DistanceField(DistanceField&&) noexcept;
  DistanceField& operator=(DistanceField&&) noexcept;
  DistanceField(const DistanceField&) = delete;
  DistanceField& operator=(const DistanceField&) = delete;

  double voxel_mm() const;

  // lower <= signed_distance(p) <= upper for every point p (signed_distance as SurfaceDistance:
  // exact, positive inside). From the 8 voxel centres c_i around p, with stored values s_i and
  // the 1-Lipschitz property: lower = max_i(s_i - |p - c_i|) - margin, upper = min_i(s_i +
  // |p - c_i|) + margin, where margin = value_margin_mm() covers the error of the stored values.
  // This is never looser than trilinear interpolation +- sqrt(3)/2 voxel (a max is at least the
  // weighted mean) and is usually much tighter: upper - lower <= sqrt(3) voxel + 2 margin where
  // the 8 values are stored (inside, and within the exterior band). Farther outside the
  // bounds are looser (upper <= -band, lower from the bounding box) but always negative: such
  // points are never judged inside.
  struct Bounds {
    double lower, upper;
  };
  Bounds bounds(const Eigen::Vector3d& p) const;

  // Trilinear interpolation of the stored values: an estimate, not a bound (within
  // sqrt(3)/2 voxel + margin of the truth where all 8 values are stored).
  double estimate(const Eigen::Vector3d& p) const;

  // The allowance for the error of OpenVDB's stored values (see vdb_distance.cpp for the
  // measurements behind it), in millimetres.
  double value_margin_mm() const;

  // Diagnostics: the voxel centre nearest p and its stored signed distance (positive inside;
  // stored = false where OpenVDB keeps no value: beyond the exterior band).
  struct Voxel {
    Eigen::Vector3d centre;
    double value;
    bool stored;
  };
  Voxel nearest_voxel(const Eigen::Vector3d& p) const;

  std::size_t stored_voxels() const;  // active voxels
  std::size_t memory_bytes() const;   // of the volume as kept (not the build's peak)
  const Eigen::AlignedBox3d& mesh_box() const;

 private:
  struct Impl;
  explicit DistanceField(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace zomefab
