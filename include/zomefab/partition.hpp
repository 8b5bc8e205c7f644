// Surface partition (paper §4): every triangle of the model gets a label, a frame ball whose
// free hole can take a peg into the piece, by a multi-label graph cut (alpha-expansion on
// Boykov-Kolmogorov max-flow) over the triangle adjacency graph.
#pragma once
#include <vector>

#include "zomefab/coverage.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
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
};

struct SurfacePartition {
  std::vector<int> triangle_label;  // index into labels
  std::vector<PegLanding> labels;   // one landing per label: the ball and hole a piece hangs on
  int pieces = 0;                   // labels used
  double energy = 0, seam_length_mm = 0;
};

// `mesh` closed and outward (model mm), `landings` from peg_landings(frame, ...). Error if there
// are no landings.
Result<SurfacePartition> partition_surface(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                           const PartitionOptions& options = {});

}  // namespace zomefab
