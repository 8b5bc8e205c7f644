// Multi-label graph cut (paper §4's partition solver): alpha-expansion (Boykov, Veksler, Zabih
// 2001) with Potts smoothness and optional label costs (Delong, Osokin, Isack, Boykov 2012), each
// expansion move solved exactly by Boykov-Kolmogorov max-flow (libmaxflow 3).
//
// Energy of a labeling f:
//   E(f) = sum_p D_p(f_p) + sum_{(p,q)} w_pq [f_p != f_q] + sum_{l used by f} h_l
// D_p is sparse: node p may only take the labels listed in data[p] (a label not listed is
// forbidden, i.e. infinite cost).
//
// Guarantees: the energy never increases (every move's real energy change is recomputed exactly in
// double and a move is only kept if it lowers the energy); with two labels and no label costs the
// result is a global optimum; in general, without label costs and with data costs >= 0, the result
// is within E_data(f*) + 2 E_smooth(f*) <= 2 E(f*) of the optimum f* (the Potts expansion bound).
// Deterministic: labels are tried in the order 0..k-1 every cycle (or in an order drawn from
// LabelingOptions::label_order_seed); ties keep the current label.
#pragma once
#include <array>
#include <utility>
#include <vector>

#include "zomefab/status.hpp"

namespace zomefab {

struct LabelingProblem {
  int nodes = 0, labels = 0;
  // Per node, the labels it may take and their costs (finite, any sign). At least one label per
  // node; each label at most once per node; labels in 0..labels-1.
  std::vector<std::vector<std::pair<int, double>>> data;
  // Potts smoothness: weight (finite, >= 0) paid when the two nodes' labels differ. Self-loops
  // are allowed and cost nothing; parallel edges add up.
  std::vector<std::array<int, 2>> edges;
  std::vector<double> edge_weight;  // same size as edges
  // Optional (empty = none): h_l (finite, >= 0) paid once if any node takes label l.
  std::vector<double> label_cost;
};

struct LabelingResult {
  std::vector<int> label;  // per node
  double energy = 0, data_energy = 0, smooth_energy = 0, label_energy = 0;
  int iterations = 0;   // full cycles over the labels run (the last one lowered nothing, unless
                        // max_cycles stopped the solver first)
  int moves = 0;        // expansion moves that changed the labeling
  int expansions = 0;   // expansion moves solved by max-flow (a label whose move cannot have
                        // changed since its last one, or with no node to move, is skipped)
  int labels_used = 0;  // distinct labels in `label`
  // Energy of the initial labeling, then after every cycle: never increasing.
  std::vector<double> cycle_energy;
};

struct LabelingOptions {
  int max_cycles = 10;  // >= 0; 0 returns the initial labeling
  // Per node (empty = each node's cheapest data label, lowest label index on ties). Every label
  // must be allowed for its node.
  std::vector<int> initial;
  // Capacities of the max-flow graph: 0 = double (exact); > 0 = int64 capacities, costs
  // multiplied by this scale and rounded (the moves are then optimal up to the rounding; the
  // energy is still evaluated in double and never increases).
  double integer_scale = 0;
  // 0: labels expanded in the order 0..k-1 every cycle. Otherwise each cycle visits them in an
  // order shuffled by a 64-bit Mersenne Twister seeded with this (Fisher-Yates, the same on
  // every platform): restarts with other orders reach other local optima, which is how
  // bench/graph_cut_real.py looks for a lower energy than the build's one run finds.
  unsigned long long label_order_seed = 0;
};

// Minimizes E by alpha-expansion. Errors (kInvalidArgument): sizes that disagree, a node with no
// allowed label, a label index out of range or repeated within a node, an edge endpoint out of
// range, a negative or non-finite weight, cost or label cost, a bad initial labeling or options.
Result<LabelingResult> alpha_expansion(const LabelingProblem& problem, const LabelingOptions& options = {});

// E(f) for a valid problem; +infinity if `label` has the wrong size or gives a node a label it
// may not take. For tests and callers that compare labelings.
double labeling_energy(const LabelingProblem& problem, const std::vector<int>& label);

}  // namespace zomefab
