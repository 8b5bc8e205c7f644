// Printers and how a piece sits on one: build volumes, and the print orientation of a piece
// that fits the volume with the least support (overhang area) and height.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct Printer {
  std::string name;
  Eigen::Vector3d build_mm;  // x, y (bed), z (height)
};

// Known printers (slicers.md): ultimaker3 215×215×200, prusa-mk4 250×210×220, prusa-mk3s
// 250×210×210, ender3 220×220×250, bambu-x1 256×256×256.
const std::vector<Printer>& printers();
// A known name, "custom:WxDxH" (mm), or a JSON file {"name": "...", "build_mm": [x, y, z]}.
Result<Printer> parse_printer(const std::string& spec);

struct OrientationOptions {
  double overhang_angle_deg = 45;  // faces steeper than this from vertical, facing down, need support
  double height_weight = 0.5;      // mm² of support one mm of height is worth (time per layer)
  // mm² of support area one mm³ of support volume is worth. A slicer fills an overhang's column
  // down to the bed sparsely (PrusaSlicer: lines 2.5 mm apart, ~18 % of the volume) under a dense
  // interface (~0.6 mm): 0.18 / 0.6 = 0.3. Tall columns cost more than their top's area says.
  double support_volume_weight = 0.3;
  double margin_mm = 2.0;          // kept free at the edges of the bed and under the top
  int up_directions = 100;         // candidate "up" directions (plus the 6 axes and face normals)
  int yaw_steps = 36;              // turns about the vertical tried for the footprint
  // The piece's pegs (connect.hpp), all parallel: `peg_up` is the way their tips point (unit,
  // the piece's own frame; zero when it has none). A peg prints best standing up (its section
  // in the printer's XY plane: the most accurate plane, no support): that direction is tried as
  // "up", and an orientation pays peg_tilt_weight mm² × (1 - cos(angle between peg_up and +z)),
  // i.e. that weight lying sideways and twice it upside down.
  Eigen::Vector3d peg_up = Eigen::Vector3d::Zero();
  double peg_tilt_weight = 400.0;
};

struct PrintOrientation {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // piece → printer frame
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // ... then onto the bed at (margin, margin, 0)
  Eigen::Vector3d extent_mm = Eigen::Vector3d::Zero();     // size in the printer frame
  double support_area_mm2 = 0;  // downward-facing area steeper than the overhang angle, off the bed
  double support_volume_mm3 = 0;  // under that area, down to the bed (support_volume)
  bool fits = false;
  Eigen::Vector3d to_printer(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

// Downward-facing area needing support if `up` is the printer's +z (faces within 0.1 mm of the
// lowest point lie on the bed and need none).
double support_area(const TriangleMesh& piece, const Eigen::Vector3d& up, double overhang_angle_deg = 45);

// The column under that area down to the bed: each such triangle's area projected on the bed
// times its centroid's height above the lowest point (what support material would fill if
// nothing of the piece were below it).
double support_volume(const TriangleMesh& piece, const Eigen::Vector3d& up, double overhang_angle_deg = 45);

// The orientation that fits the printer (if any does) with the lowest support + weight·height;
// if none fits, the one that comes closest (fits = false).
PrintOrientation best_print_orientation(const TriangleMesh& piece, const Printer& printer,
                                        const OrientationOptions& options = {});

// The mesh moved into the printer frame.
TriangleMesh transformed(const TriangleMesh& mesh, const PrintOrientation& orientation);

}  // namespace zomefab
