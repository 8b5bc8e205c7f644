// The paper's initialization (§3.1): fill the model's free region with a lattice of Zome cubes
// whose edges are one blue strut, keeping every cube whose balls and struts all fit, then the
// largest connected part of them in each separate part of the model (a model of two figures
// gets a frame in each: no strut can cross the outside between them).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/distance_field.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/mesh_parts.hpp"
#include "zomefab/progress.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct CubeLatticeOptions {
  std::string cube_part = "B0";  // the cube edge: B0 (46.3 mm), B1 (74.9 mm) or B2 (121.1 mm)
  FreeRegionSpec free_region;
  PartGeometry geometry;
  // Orientations of the frame tried (every ball shares one); the one keeping the most balls
  // wins. The command line tries the model's own axes first and a spread of others only if no
  // cube fits that way (the search over placements proper belongs to the optimizer).
  std::vector<Eigen::Matrix3d> rotations = {Eigen::Matrix3d::Identity()};
  // Translations tried per axis within one cube: offset_steps³ candidates; the one keeping the
  // most balls wins (ties: the first in a fixed order, so the result is deterministic).
  int offset_steps = 4;
  // Exact translations instead of the offset grid: lattice node (i,j,k) at base_origin_mm +
  // R·(mm_per_unit·(offset + i·ex + j·ey + k·ez)), so frames built with different offsets from
  // one base share one exact lattice and can be joined by real struts (segments, §3.1).
  std::optional<Eigen::Vector3d> base_origin_mm;
  std::vector<GVec3> exact_offsets;
  // Keep only cubes whose centre (model mm) passes; and look only inside this box.
  std::function<bool(const Eigen::Vector3d&)> cube_filter;
  std::optional<Eigen::AlignedBox3d> box;
  // A distance field of this same mesh for the fast path of the free-region tests (answers
  // are the same); nullptr: exact queries only.
  const DistanceField* field = nullptr;
  // The model's separate parts, built once by a caller that fills many times; nullptr: built
  // from the mesh on each call.
  const PartLocator* parts = nullptr;
};

struct CubeLatticeResult {
  Frame frame;
  int cubes = 0;            // cubes in the kept (largest connected per model part) parts
  int cubes_discarded = 0;  // valid cubes not connected to it
  int candidates = 0;       // placements (rotation × translation) tried
  int rotation_index = 0;   // which of options.rotations was chosen
  GVec3 exact_offset;       // which of options.exact_offsets was chosen (zero otherwise)
};

// `count` rotations spread evenly over SO(3), deterministic (a Halton sequence through
// Shoemake's uniform quaternion map); the first is the identity.
std::vector<Eigen::Matrix3d> spread_rotations(int count);

// `mesh` in millimetres, outward; `surface` built from it. Error kTooSmall if no cube fits.
Result<CubeLatticeResult> cube_lattice_frame(const TriangleMesh& mesh, const SurfaceDistance& surface,
                                             const CubeLatticeOptions& options, const ProgressFn& progress = {});

// The smallest uniform scale (millimetres per file unit) at which one cube fits, searched up
// from `from_scale` by doubling then bisection to within 2 %, over options.rotations. Error if none up to 1000×.
Result<double> smallest_scale_for_one_cube(const TriangleMesh& unit_mesh, double from_scale,
                                           const CubeLatticeOptions& options);

}  // namespace zomefab
