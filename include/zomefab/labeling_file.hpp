// A labeling problem as a file: the partition's graph cut dumped from a real build
// (ZOMEFAB_DEBUG_GRAPH_CUT=PATH, docs/design.md "Diagnostics") so that bench/graph_cut_real.py can
// time the solver on it and look for a lower energy by longer runs. Pure functions on bytes; the
// caller reads and writes the file.
//
// Format (all little-endian): the 8 bytes "ZFLABEL1"; int32 nodes, labels; per node an int32
// count then (int32 label, float64 cost) pairs; int32 edges, then (int32 a, int32 b, float64
// weight) per edge; int32 label costs (0 or labels) then float64 each; int32 initial labels (0 or
// nodes) then int32 each. Costs keep every bit, so a problem read back is the one dumped.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "zomefab/graph_cut.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct LabelingFile {
  LabelingProblem problem;
  std::vector<int> initial;  // the labeling the build started from (empty: none given)
};

std::string labeling_file_bytes(const LabelingProblem& problem, const std::vector<int>& initial);

// kFormat if the bytes are not such a file (wrong magic, truncated, sizes out of range, trailing
// bytes); the problem itself is checked by alpha_expansion, not here.
Result<LabelingFile> parse_labeling_file(std::string_view bytes);

}  // namespace zomefab
