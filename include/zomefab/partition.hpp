// Surface partition (paper §4): every triangle of the model gets a label, a frame ball whose
// free hole can take a peg into the piece, by a multi-label graph cut (alpha-expansion on
// Boykov-Kolmogorov max-flow) over the triangle adjacency graph; then pieces are split, merged
// and re-labelled until each one meets the hard constraints (see partition_surface).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/coverage.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/graph_cut.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/printer.hpp"
#include "zomefab/progress.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct PartitionOptions {
  int candidates_per_triangle = 8;  // nearest labels a triangle may take
  double data_weight = 1.0;         // ω of Eq. 7
  // Seam cost per mm of edge: lowest across creases and concave edges, where seams show least.
  // weight = edge length × (crease_floor + (1 + cos dihedral)/2); flat edges cost 1 + floor.
  double smooth_weight = 2.0;
  double crease_floor = 0.05;
  double label_cost = 2000.0;       // per piece used: fewer pieces
  // The expansions start from a spread of landings at least this far apart (farthest-point
  // order), each triangle on its nearest: label costs alone cannot remove labels from a start
  // that uses them all (see docs/design.md). 0: start from every triangle's cheapest label.
  double start_spacing_mm = 120.0;

  // Hard constraints on every piece (a label's triangles):
  // The printer: the piece's surface patch must fit best_print_orientation in the build volume
  // less 2 × solid_growth_mm on each axis, because the printed solid is the patch grown inward
  // by up to the shell thickness. Empty: no fit constraint.
  std::optional<Printer> printer;
  double solid_growth_mm = 2.5;
  OrientationOptions orientation;
  // Smallest piece kept when it can be merged into a neighbour (that then still fits). 1500 mm²
  // is a disc of about 22 mm radius, a little less than the 25 mm landing radius a peg is
  // counted to hold (coverage.hpp): a smaller piece wastes a peg and a seam, is fiddly to print
  // and to glue, and one peg holds its neighbour just as well.
  double min_piece_area_mm2 = 1500.0;
  // A piece must slide on along one push: some direction that its normals (but 1 % of its
  // area) are all within this angle of, so a patch wrapping around a limb from one side is split
  // (0 = off). 95°: sides parallel to the push (a sock over a leg) pass, with 5° of slack.
  double max_normal_spread_deg = 95.0;
  // With that constraint on, and the frame inside given: a piece must also pass the frame along
  // some direction (the 27 the normals are tested against, or one of `frame_directions`, e.g.
  // the 62 holes'). `passes_frame(points, out)`: whether points of the piece's inner face moved
  // out along the unit direction `out` miss every frame part (called from several threads).
  // A patch wrapped round a few balls passes the normal test and no push takes it off (bunny at
  // 400 mm had one). Empty: not tested.
  std::function<bool(const std::vector<Eigen::Vector3d>& inner_points, const Eigen::Vector3d& out)> passes_frame;
  // Told each part as it goes ("partition: graph cut", "partition: pieces that fit" by round, ...). Empty: silent.
  ProgressFn progress;
  std::vector<Eigen::Vector3d> frame_directions;
  // Rounds of connectivity repair, splitting and merging; 0 = the graph cut alone (its
  // violations of the constraints listed as problems).
  int max_rounds = 40;
  // After the rounds: join neighbouring pieces while the union meets every constraint (fewer,
  // larger pieces; see partition_surface). Off by default: the larger pieces can block each
  // other in the assembly order (spot at 300 mm: 19 pieces become 7, two of them interlock and
  // are glued into one without a peg; docs/results.md).
  bool join_pieces = false;
  // Told the first graph cut's problem and its start just before it runs (the build dumps it
  // when ZOMEFAB_DEBUG_GRAPH_CUT names a file; bench/graph_cut_real.py). Empty: not told.
  std::function<void(const LabelingProblem& problem, const LabelingOptions& options)> on_graph_cut;
};

// One piece (label) of a partition.
struct PartitionPiece {
  int triangles = 0;
  double area_mm2 = 0;
  int landing_triangle = -1;  // the triangle its landing hits; the piece holds it
  bool connected = false;     // one edge-connected patch
  // The patch's best orientation in the shrunk build volume (options.printer less 2 × solid
  // growth); identity with fits = true when there is no printer.
  PrintOrientation orientation;
  bool fits = false;
};

struct SurfacePartition {
  std::vector<int> triangle_label;  // index into labels
  std::vector<PegLanding> labels;   // one landing per label: the ball and hole a piece hangs on
                                    // (`triangle` set to the landing triangle used)
  std::vector<PartitionPiece> piece_info;  // per label
  int pieces = 0;                   // labels used
  // Of the final labeling: data (Eq. 7 as weighted above) + seams + label costs.
  double energy = 0, seam_length_mm = 0;
  double support_area_mm2 = 0;      // sum over the pieces' orientations (0 without a printer)
  int rounds = 0;                   // constraint rounds run
  int joins = 0;                    // neighbouring pieces joined after the rounds
  // Pieces that could not be made to meet a constraint, each with the reason (one line each).
  std::vector<std::string> problems;
};

// `mesh` closed and outward (model mm), `landings` from peg_landings(frame, ...). After the graph
// cut, repeats until nothing changes (at most max_rounds): (a) each label keeps only the
// connected component holding its landing triangle; other components go to a landing whose
// triangle they hold, else into the neighbour with the longest shared seam; (b) a piece that
// does not fit the printer is cut in two between two of the landings it holds (a two-label graph
// cut; of the cuts tried the one whose halves fit best with the least support), or, holding one
// landing, re-labelled with its neighbours' labels; (c) a piece below the minimum area is
// merged into the neighbour that still fits with the least added support. Then, with
// join_pieces, (d) neighbouring pieces are joined, smallest first along the longest seam, while
// the union still fits, slides on along one push and passes the frame. Deterministic.
// Error if there are no landings or the shrunk printer has no room.
Result<SurfacePartition> partition_surface(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                           const PartitionOptions& options = {});

// Landings for the separate parts of `mesh` that hold none of `landings` (by triangle): a
// part too small to hold a frame of its own (each part that holds a cube has one). Each
// such part gets landings at triangle centroids chosen farthest-first until every triangle lies
// within `spacing_mm` of one (at least one per part), with ball = hole = -1 and reach 0: the
// partition cuts the part into pieces that fit the printer like any other, and they have no peg
// (glued to their neighbours). `landings` must name their triangles of `mesh`. Deterministic.
std::vector<PegLanding> loose_part_landings(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                            double spacing_mm);

}  // namespace zomefab
