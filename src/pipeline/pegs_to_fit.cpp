#include "pipeline/pegs_to_fit.hpp"

#include <fmt/format.h>

#include "zomefab/mesh.hpp"
#include "zomefab/mesh_order.hpp"

namespace zomefab {

bool drop_pegs_to_fit(PrintedPiece& p, const TriangleMesh& bare_cut, LabelPlacement& label, const LabelOptions& label_options, const Printer& printer,
                      const OrientationOptions& orientation, std::size_t& crossings, std::size_t& crossings_left) {
  if (p.print.fits || p.connectors.pegs.empty()) return false;
  TriangleMesh bare = bare_cut;
  bool engraved_again = false;
  if (label.placed) {
    auto engraved = engrave_label(bare, label, label_options);
    if (engraved && analyze_mesh(*engraved).components == 1) bare = std::move(*engraved), engraved_again = true;
  }
  std::size_t left = 0;
  const std::size_t found = repair_crossings(bare, &left);
  OrientationOptions without = orientation;
  without.peg_up = Eigen::Vector3d::Zero();  // without pegs nothing asks for a side to face up
  const PrintOrientation print = best_print_orientation(bare, printer, without);
  if (!print.fits) return false;
  const double cut_volume = p.volume_mm3 - p.pegs_volume_mm3;
  p.connectors.problem = fmt::format("pegs dropped: with them it is {:.1f} x {:.1f} x {:.1f} mm and does not fit {}", p.print.extent_mm.x(),
                                     p.print.extent_mm.y(), p.print.extent_mm.z(), printer.name);
  p.connectors.pegs.clear();
  p.assembled = numbered_by_triangles(std::move(bare));
  p.volume_mm3 = analyze_mesh(p.assembled).signed_volume;
  p.pegs_volume_mm3 = p.volume_mm3 - cut_volume;
  p.print = print;
  if (label.placed && !engraved_again) label.placed = false;
  crossings = found, crossings_left = left;
  return true;
}

}  // namespace zomefab
