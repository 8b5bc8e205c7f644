// A piece that fits the printer bare but not with its pegs is printed without them (build_job).
#pragma once

#include <cstddef>

#include "zomefab/connect.hpp"
#include "zomefab/pieces_io.hpp"
#include "zomefab/printer.hpp"

namespace zomefab {

// When `p` (its pegs fused into p.assembled, p.print its best orientation) does not fit the
// printer but the cut piece `bare` (engraved with `label` where that still gives one solid)
// does, its pegs are dropped: p.assembled, volume, pegs volume and print become the bare
// piece's, p.connectors keeps its direction (a smaller solid meets nothing the pegged one did not,
// so the order found with the pegs still holds) and says why in its problem, and `label.placed`
// is cleared if the number could not be engraved again. `orientation`: the orientation search's options
// (its peg_up is ignored). Returns whether the pegs were dropped; `crossings` gets the crossing pairs the
// bare solid's repair found, `crossings_left` those it could not remove (when dropped).
// A peg runs up to ConnectOptions::max_length_mm out of the shell while the partition leaves
// room for the shell's thickness only, so a piece near the printer's size can meet this.
bool drop_pegs_to_fit(PrintedPiece& p, const TriangleMesh& bare, LabelPlacement& label, const LabelOptions& label_options, const Printer& printer,
                      const OrientationOptions& orientation, std::size_t& crossings, std::size_t& crossings_left);

}  // namespace zomefab
