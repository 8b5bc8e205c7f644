// The labeling problem file (the partition's graph cut dumped for bench/graph_cut_real.py): a
// problem read back is the one written, to the bit, and anything else is a clear kFormat error.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "zomefab/labeling_file.hpp"

using namespace zomefab;

namespace {

LabelingProblem small_problem() {
  LabelingProblem p;
  p.nodes = 3;
  p.labels = 4;
  p.data = {{{0, 1.5}, {3, -0.25}}, {{1, 1.0 / 3.0}}, {{2, 7e-300}, {0, 12345.678}, {1, 0.0}}};
  p.edges = {{0, 1}, {1, 2}, {2, 2}};
  p.edge_weight = {0.1, 2.0 / 7.0, 5.0};
  p.label_cost = {2000, 0, 1e-9, 3};
  return p;
}

}  // namespace

TEST(LabelingFile, RoundTripKeepsEveryBit) {
  const LabelingProblem p = small_problem();
  const std::vector<int> initial = {3, 1, 0};
  const auto f = parse_labeling_file(labeling_file_bytes(p, initial));
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->problem.nodes, 3);
  EXPECT_EQ(f->problem.labels, 4);
  EXPECT_EQ(f->problem.data, p.data);  // doubles compared exactly
  EXPECT_EQ(f->problem.edges, p.edges);
  EXPECT_EQ(f->problem.edge_weight, p.edge_weight);
  EXPECT_EQ(f->problem.label_cost, p.label_cost);
  EXPECT_EQ(f->initial, initial);
  // The same energy for the same labeling: the solver sees the problem that was dumped.
  EXPECT_EQ(labeling_energy(f->problem, initial), labeling_energy(p, initial));
}

TEST(LabelingFile, NoLabelCostsAndNoStartAreKeptEmpty) {
  LabelingProblem p = small_problem();
  p.label_cost.clear();
  const auto f = parse_labeling_file(labeling_file_bytes(p, {}));
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_TRUE(f->problem.label_cost.empty());
  EXPECT_TRUE(f->initial.empty());
  EXPECT_EQ(f->problem.data, p.data);
}

TEST(LabelingFile, AnythingElseIsAFormatError) {
  const std::string good = labeling_file_bytes(small_problem(), {3, 1, 0});
  // Every truncation of a good file is refused (none reads as a smaller problem).
  for (std::size_t n = 0; n < good.size(); ++n) {
    const auto f = parse_labeling_file(std::string_view(good).substr(0, n));
    ASSERT_FALSE(f) << "accepted the first " << n << " of " << good.size() << " bytes";
    EXPECT_EQ(f.error().code, ErrorCode::kFormat);
  }
  EXPECT_FALSE(parse_labeling_file(good + "x"));
  EXPECT_FALSE(parse_labeling_file("solid cube\nfacet normal 0 0 1\n"));
  std::string bad_count = good;
  bad_count[8] = '\xff';  // nodes = a negative count
  bad_count[9] = bad_count[10] = bad_count[11] = '\xff';
  const auto f = parse_labeling_file(bad_count);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("not a labeling problem file"), std::string::npos);
  // A node count far beyond the bytes there is refused before anything is allocated for it.
  std::string huge = good;
  huge[8] = '\x00', huge[9] = huge[10] = '\x00', huge[11] = '\x7f';
  EXPECT_FALSE(parse_labeling_file(huge));
}
