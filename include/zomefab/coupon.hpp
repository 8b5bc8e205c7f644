// `zomefab coupon`: a calibration print that tells a user which peg clearance fits their printer
// and their Zome balls. A plate with, for each hole colour (a row) and each clearance (a column),
// a peg standing up with its nub on top, the clearance in hundredths of a millimetre embossed in
// front of it ("15" = 0.15 mm) and the colour's letter (B, Y, R) at the start of its row.
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/peg.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct CouponOptions {
  std::vector<double> clearances_mm = {0.05, 0.10, 0.15, 0.20, 0.25, 0.30};  // columns, in this order
  PegShapeOptions peg;                 // every peg but its clearance (set per column)
  double plate_thickness_mm = 2.0;
  double pitch_mm = 20;                // between peg axes: 18.8 mm balls fit on neighbouring pegs at once
  double margin_mm = 4;                // plate edge to the nearest label or boss
  double shaft_mm = 1.0;               // straight shaft between the boss and the shoulder
  double sink_mm = 1.0;                // the root goes this far into the plate (overlap, not touch)
  double clearance_label_mm = 6;       // glyph height of "15"
  double row_letter_mm = 8;            // glyph height of "B", "Y", "R"
  double emboss_mm = 0.8;              // labels stand this far above the plate
};

// "0.05,0.10,0.15": one to eight clearances in mm, each from 0 to 0.35 in steps of 0.01 (the
// label prints hundredths), no repeats. Errors name the offending item.
Result<std::vector<double>> parse_clearance_list(std::string_view text);

// Where one peg of the coupon is (plate coordinates, mm: x to the right, y away from the reader,
// z up from the plate's underside).
struct CouponPeg {
  Color color = Color::kBlue;
  double clearance_mm = 0;
  std::string label;                   // "15"
  Eigen::Vector2d axis_mm;             // the peg's axis
  double tip_z_mm = 0, shoulder_z_mm = 0;
  std::vector<Eigen::Vector2d> nub;    // the nub's section, plate x, y relative to the axis
};

struct CouponResult {
  TriangleMesh mesh;                   // the print, plate coordinates
  bool one_solid = false;              // joined by mesh_union into one closed, outward, 2-manifold solid
  std::vector<CouponPeg> pegs;         // rows blue, yellow, red; columns in the clearances' order
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();
  nlohmann::json layout;               // coupon.json
  std::vector<std::pair<std::string, std::string>> files;  // coupon.stl, coupon.json
};

Result<CouponResult> run_coupon_job(const CouponOptions& options);

}  // namespace zomefab
