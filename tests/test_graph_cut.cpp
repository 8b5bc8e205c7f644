// Alpha-expansion graph cut (paper §4's partition solver) on small synthetic problems whose
// optimum is known: by brute force over all labelings, or by construction.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <string>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <set>

#include "zomefab/graph_cut.hpp"

using namespace zomefab;

namespace {

struct Optimum {
  double energy = std::numeric_limits<double>::infinity();
  std::vector<int> label;
};

// Every labeling that gives each node one of its allowed labels.
Optimum brute_force(const LabelingProblem& pb) {
  Optimum best;
  std::vector<int> label(pb.nodes, 0);
  std::function<void(int)> rec = [&](int p) {
    if (p == pb.nodes) {
      double e = labeling_energy(pb, label);
      if (e < best.energy) best = {e, label};
      return;
    }
    for (auto [l, c] : pb.data[p]) {
      label[p] = l;
      rec(p + 1);
    }
  };
  rec(0);
  return best;
}

double data_part(const LabelingProblem& pb, const std::vector<int>& label) {
  double e = 0;
  for (int p = 0; p < pb.nodes; ++p)
    for (auto [l, c] : pb.data[p])
      if (l == label[p]) e += c;
  return e;
}

double smooth_part(const LabelingProblem& pb, const std::vector<int>& label) {
  double e = 0;
  for (size_t i = 0; i < pb.edges.size(); ++i)
    if (label[pb.edges[i][0]] != label[pb.edges[i][1]]) e += pb.edge_weight[i];
  return e;
}

// A random problem: each node allows a random non-empty subset of the labels (all of them when
// `dense`), costs uniform in [cmin, cmax), edges with probability `density`.
LabelingProblem random_problem(std::mt19937& rng, int n, int k, double density, bool dense, double cmin = 0.0,
                               double cmax = 10.0, double wmax = 6.0) {
  LabelingProblem pb;
  pb.nodes = n;
  pb.labels = k;
  pb.data.resize(n);
  std::uniform_real_distribution<double> cost(cmin, cmax), weight(0.0, wmax), u(0.0, 1.0);
  for (int p = 0; p < n; ++p) {
    for (int l = 0; l < k; ++l)
      if (dense || u(rng) < 0.6) pb.data[p].push_back({l, cost(rng)});
    if (pb.data[p].empty()) pb.data[p].push_back({static_cast<int>(rng() % k), cost(rng)});
    std::shuffle(pb.data[p].begin(), pb.data[p].end(), rng);
  }
  for (int p = 0; p < n; ++p)
    for (int q = p + 1; q < n; ++q)
      if (u(rng) < density) {
        pb.edges.push_back({p, q});
        pb.edge_weight.push_back(weight(rng));
      }
  return pb;
}

void expect_consistent(const LabelingProblem& pb, const LabelingResult& r) {
  ASSERT_EQ(static_cast<int>(r.label.size()), pb.nodes);
  for (int p = 0; p < pb.nodes; ++p) {
    bool allowed = false;
    for (auto [l, c] : pb.data[p]) allowed |= l == r.label[p];
    EXPECT_TRUE(allowed) << "node " << p << " got label " << r.label[p];
  }
  EXPECT_NEAR(r.energy, labeling_energy(pb, r.label), 1e-9);
  EXPECT_NEAR(r.energy, r.data_energy + r.smooth_energy + r.label_energy, 1e-9);
  ASSERT_GE(r.cycle_energy.size(), 1u);
  for (size_t i = 1; i < r.cycle_energy.size(); ++i) EXPECT_LE(r.cycle_energy[i], r.cycle_energy[i - 1]);
  EXPECT_LE(r.energy, r.cycle_energy.front() + 1e-9);
  EXPECT_NEAR(r.energy, r.cycle_energy.back(), 1e-9);
  std::set<int> used(r.label.begin(), r.label.end());
  EXPECT_EQ(r.labels_used, static_cast<int>(used.size()));
}

}  // namespace

TEST(GraphCutTwoLabels, ExactAgainstBruteForce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 14;
    const double density = 0.1 + 0.1 * (trial % 5);
    auto pb = random_problem(rng, n, 2, density, trial % 3 != 0, -5.0, 10.0);
    auto r = alpha_expansion(pb);
    ASSERT_TRUE(r) << r.error().message;
    expect_consistent(pb, *r);
    auto best = brute_force(pb);
    EXPECT_NEAR(r->energy, best.energy, 1e-9) << "trial " << trial << " n " << n;
  }
}

TEST(GraphCutTwoLabels, ExactWithLabelCosts) {
  // With two labels the label-cost terms are submodular too: still exact.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> h(0.0, 30.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    auto pb = random_problem(rng, n, 2, 0.3, true);
    pb.label_cost = {h(rng), h(rng)};
    auto r = alpha_expansion(pb);
    ASSERT_TRUE(r) << r.error().message;
    expect_consistent(pb, *r);
    EXPECT_NEAR(r->energy, brute_force(pb).energy, 1e-9) << "trial " << trial;
  }
}

TEST(GraphCutTwoLabels, IntegerCapacitiesMatch) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    auto pb = random_problem(rng, 2 + trial % 12, 2, 0.4, true);
    LabelingOptions opt;
    opt.integer_scale = 1e6;
    auto r = alpha_expansion(pb, opt);
    ASSERT_TRUE(r) << r.error().message;
    expect_consistent(pb, *r);
    EXPECT_NEAR(r->energy, brute_force(pb).energy, 1e-4) << "trial " << trial;
  }
}

TEST(GraphCutBoundary, ChainCutsAtTheBoundary) {
  // 30 nodes in a chain; the first 15 prefer label 0, the rest label 1, except two noisy nodes
  // that prefer the other side by 1.5 < 2w: the optimum is the clean step at 15.
  LabelingProblem pb;
  pb.nodes = 30;
  pb.labels = 3;
  pb.data.resize(30);
  for (int p = 0; p < 30; ++p) {
    int own = p < 15 ? 0 : 1;
    double own_cost = (p == 5 || p == 22) ? 1.5 : 0.0;
    pb.data[p] = {{own, own_cost}, {1 - own, (p == 5 || p == 22) ? 0.0 : 1.0}, {2, 2.0}};
    if (p + 1 < 30) {
      pb.edges.push_back({p, p + 1});
      pb.edge_weight.push_back(1.0);
    }
  }
  auto r = alpha_expansion(pb);
  ASSERT_TRUE(r) << r.error().message;
  expect_consistent(pb, *r);
  for (int p = 0; p < 30; ++p) EXPECT_EQ(r->label[p], p < 15 ? 0 : 1) << "node " << p;
  EXPECT_DOUBLE_EQ(r->energy, 1.0 + 1.5 + 1.5);
  EXPECT_EQ(r->labels_used, 2);
}

TEST(GraphCutBoundary, GridCutsAtTheBoundary) {
  // 24 x 20 grid; columns < 12 prefer label 0, the others label 1; label 2 is dearer everywhere.
  // Isolated noisy nodes (at least 3 apart, off the boundary) prefer the wrong label by 1.5,
  // less than the 4w a lone flip costs: the cut is the straight line between columns 11 and 12.
  const int W = 24, H = 20;
  LabelingProblem pb;
  pb.nodes = W * H;
  pb.labels = 3;
  pb.data.resize(pb.nodes);
  auto id = [&](int x, int y) { return y * W + x; };
  int noisy = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int own = x < W / 2 ? 0 : 1;
      const bool noise = x % 4 == 1 && y % 3 == 1 && x != W / 2 - 1 && x != W / 2;
      noisy += noise;
      pb.data[id(x, y)] = {{own, noise ? 1.5 : 0.0}, {1 - own, noise ? 0.0 : 1.0}, {2, 2.0}};
      if (x + 1 < W) {
        pb.edges.push_back({id(x, y), id(x + 1, y)});
        pb.edge_weight.push_back(1.0);
      }
      if (y + 1 < H) {
        pb.edges.push_back({id(x, y), id(x, y + 1)});
        pb.edge_weight.push_back(1.0);
      }
    }
  ASSERT_GT(noisy, 20);
  auto r = alpha_expansion(pb);
  ASSERT_TRUE(r) << r.error().message;
  expect_consistent(pb, *r);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) EXPECT_EQ(r->label[id(x, y)], x < W / 2 ? 0 : 1) << x << "," << y;
  EXPECT_DOUBLE_EQ(r->smooth_energy, H * 1.0);
  EXPECT_DOUBLE_EQ(r->data_energy, 1.5 * noisy);
}

TEST(GraphCutMultiLabel, WithinPottsBoundOfBruteForce) {
  std::mt19937 rng(42);
  int optimal = 0, trials = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int k = 3 + trial % 3;
    const int n = k == 3 ? 8 : (k == 4 ? 7 : 6);
    auto pb = random_problem(rng, n, k, 0.5, trial % 2 == 0);
    auto r = alpha_expansion(pb);
    ASSERT_TRUE(r) << r.error().message;
    expect_consistent(pb, *r);
    auto best = brute_force(pb);
    const double bound = data_part(pb, best.label) + 2.0 * smooth_part(pb, best.label);
    EXPECT_GE(r->energy, best.energy - 1e-9);
    EXPECT_LE(r->energy, bound + 1e-9) << "trial " << trial;
    EXPECT_LE(r->energy, 2.0 * best.energy + 1e-9);
    optimal += r->energy <= best.energy + 1e-9;
    ++trials;
    // From a random feasible start: never above the start's energy, same bound.
    LabelingOptions opt;
    for (int p = 0; p < n; ++p) opt.initial.push_back(pb.data[p][rng() % pb.data[p].size()].first);
    auto r2 = alpha_expansion(pb, opt);
    ASSERT_TRUE(r2) << r2.error().message;
    expect_consistent(pb, *r2);
    EXPECT_LE(r2->energy, labeling_energy(pb, opt.initial) + 1e-9);
    EXPECT_NEAR(r2->cycle_energy.front(), labeling_energy(pb, opt.initial), 1e-9);
    EXPECT_LE(r2->energy, bound + 1e-9);
  }
  // Alpha-expansion finds the optimum of most small problems.
  EXPECT_GT(optimal, trials * 8 / 10);
}

TEST(GraphCutMultiLabel, LocalOptimumUnderEveryExpansion) {
  // After convergence no single expansion move (checked by brute force over the subsets of
  // nodes that may switch to alpha) lowers the energy.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    auto pb = random_problem(rng, 8, 4, 0.4, trial % 2 == 0);
    if (trial % 3 == 0) pb.label_cost = {3.0, 8.0, 1.0, 15.0};
    auto r = alpha_expansion(pb, {.max_cycles = 100});
    ASSERT_TRUE(r) << r.error().message;
    for (int a = 0; a < pb.labels; ++a) {
      std::vector<int> cand;
      for (int p = 0; p < pb.nodes; ++p)
        if (r->label[p] != a)
          for (auto [l, c] : pb.data[p]) cand.push_back(l == a ? p : -1);
      cand.erase(std::remove(cand.begin(), cand.end(), -1), cand.end());
      for (unsigned mask = 1; mask < (1u << cand.size()); ++mask) {
        auto f = r->label;
        for (size_t i = 0; i < cand.size(); ++i)
          if (mask >> i & 1) f[cand[i]] = a;
        EXPECT_GE(labeling_energy(pb, f), r->energy - 1e-9) << "trial " << trial << " alpha " << a;
      }
    }
  }
}

TEST(GraphCutSparse, AllowedLabelsRespected) {
  // A star: the centre may only take label 2, its strongly tied leaves prefer 0 but allow 2.
  // Cheapest is everyone on 2, never the forbidden 0 on the centre.
  LabelingProblem pb;
  pb.nodes = 6;
  pb.labels = 3;
  pb.data = {{{2, 5.0}}, {{0, 0.0}, {2, 1.0}}, {{0, 0.0}, {2, 1.0}}, {{0, 0.0}, {1, 0.5}, {2, 1.0}},
             {{0, 0.0}, {2, 1.0}}, {{1, 0.0}, {0, 3.0}}};
  for (int q = 1; q <= 4; ++q) {
    pb.edges.push_back({0, q});
    pb.edge_weight.push_back(10.0);
  }
  pb.edges.push_back({4, 5});
  pb.edge_weight.push_back(0.1);
  auto r = alpha_expansion(pb);
  ASSERT_TRUE(r) << r.error().message;
  expect_consistent(pb, *r);
  EXPECT_EQ(r->label, (std::vector<int>{2, 2, 2, 2, 2, 1}));
  EXPECT_NEAR(r->energy, brute_force(pb).energy, 1e-12);
  // And on random sparse problems the allowed sets hold (expect_consistent checks them).
  std::mt19937 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    auto q = random_problem(rng, 40, 10, 0.1, false);
    auto s = alpha_expansion(q);
    ASSERT_TRUE(s) << s.error().message;
    expect_consistent(q, *s);
  }
}

TEST(GraphCutLabelCost, HighLabelCostUsesFewerLabels) {
  // A 12 x 12 grid, 12 labels, random cheap data costs and weak smoothness: many labels are
  // used; with a label cost of 50 each, few.
  const int W = 12;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> cost(0.0, 1.0);
  LabelingProblem pb;
  pb.nodes = W * W;
  pb.labels = 12;
  pb.data.resize(pb.nodes);
  for (int p = 0; p < pb.nodes; ++p)
    for (int l = 0; l < pb.labels; ++l)
      if (l == 0 || rng() % 2) pb.data[p].push_back({l, cost(rng)});
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      if (x + 1 < W) pb.edges.push_back({y * W + x, y * W + x + 1}), pb.edge_weight.push_back(0.05);
      if (y + 1 < W) pb.edges.push_back({y * W + x, (y + 1) * W + x}), pb.edge_weight.push_back(0.05);
    }
  auto free_labels = alpha_expansion(pb);
  ASSERT_TRUE(free_labels);
  expect_consistent(pb, *free_labels);
  EXPECT_GE(free_labels->labels_used, 10);

  int previous = free_labels->labels_used;
  for (double h : {1.0, 5.0, 50.0}) {
    LabelingProblem costly = pb;
    costly.label_cost.assign(pb.labels, h);
    auto r = alpha_expansion(costly);
    ASSERT_TRUE(r) << r.error().message;
    expect_consistent(costly, *r);
    EXPECT_LE(r->labels_used, previous) << "h " << h;
    EXPECT_NEAR(r->label_energy, h * r->labels_used, 1e-9);
    // Better than the same labeling solved without label costs, priced with them.
    EXPECT_LE(r->energy, labeling_energy(costly, free_labels->label) + 1e-9);
    previous = r->labels_used;
  }
  EXPECT_LE(previous, 2);  // label 0 is allowed everywhere: one label costs at most 144 + 50

  // A label cost on one label only: that label is dropped when its saving is below its cost.
  LabelingProblem one = pb;
  one.label_cost.assign(pb.labels, 0.0);
  one.label_cost[3] = 1000.0;
  auto r = alpha_expansion(one);
  ASSERT_TRUE(r);
  EXPECT_EQ(std::count(r->label.begin(), r->label.end(), 3), 0);
}

TEST(GraphCutLabelCost, SmallProblemsNeverWorseThanStart) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> h(0.0, 20.0);
  int optimal = 0;
  for (int trial = 0; trial < 150; ++trial) {
    auto pb = random_problem(rng, 7, 4, 0.4, trial % 2 == 0);
    pb.label_cost = {h(rng), h(rng), h(rng), h(rng)};
    auto r = alpha_expansion(pb);
    ASSERT_TRUE(r) << r.error().message;
    expect_consistent(pb, *r);
    auto best = brute_force(pb);
    EXPECT_GE(r->energy, best.energy - 1e-9);
    optimal += r->energy <= best.energy + 1e-9;
  }
  EXPECT_GT(optimal, 100);
}

TEST(GraphCutLabelCost, UnusedLabelTakenOnlyWhenItPaysItsCost) {
  // A chain of 6: nodes 0-2 allow {0, 2, 3}, nodes 3-5 allow {1, 2, 3}; 0 and 1 are free where
  // allowed, 2 costs 0.3 and 3 costs 0.35 per node; a Potts weight of 2. The start (0,0,0,1,1,1)
  // pays one boundary: 2 + h0 + h1 = 3. Labels 2 and 3 are unused at the start: all-2 costs
  // 1.8 + h2, all-3 2.1 + h3 = 2.6; the expansion on 2 must take it when h2 = 0.2 and leave it
  // when h2 = 1.5 (then 3 wins).
  LabelingProblem pb;
  pb.nodes = 6;
  pb.labels = 4;
  for (int p = 0; p < 6; ++p) pb.data.push_back({{p < 3 ? 0 : 1, 0.0}, {2, 0.3}, {3, 0.35}});
  for (int p = 0; p + 1 < 6; ++p) pb.edges.push_back({p, p + 1}), pb.edge_weight.push_back(2.0);
  for (double h2 : {0.2, 1.5}) {
    pb.label_cost = {0.5, 0.5, h2, 0.5};
    auto r = alpha_expansion(pb);
    ASSERT_TRUE(r) << r.error().message;
    expect_consistent(pb, *r);
    const int want = h2 < 1 ? 2 : 3;
    EXPECT_EQ(r->label, std::vector<int>(6, want)) << "h2 " << h2;
    EXPECT_NEAR(r->energy, h2 < 1 ? 1.8 + h2 : 2.6, 1e-12);
    EXPECT_NEAR(r->energy, brute_force(pb).energy, 1e-12);
    EXPECT_NEAR(r->cycle_energy.front(), 3.0, 1e-12);
  }
}

TEST(GraphCutLabelCost, KeptMovesOnlyReexpandNearbyLabels) {
  // A 40 x 40 grid, 100 labels at random points, each allowed within 6 cells of its point, label
  // cost 3. From the converged labeling with one node changed, the first cycle expands every
  // label and puts the labeling back; the second cycle must only expand the labels the fix may
  // have changed (the labels near the node), not all of them again.
  const int W = 40, K = 100;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> cx(K), cy(K);
  for (int l = 0; l < K; ++l) cx[l] = u(rng) * W, cy[l] = u(rng) * W;
  LabelingProblem pb;
  pb.nodes = W * W;
  pb.labels = K;
  pb.data.resize(pb.nodes);
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      for (int l = 0; l < K; ++l) {
        const double d = std::hypot(x - cx[l], y - cy[l]);
        if (d < 6) pb.data[y * W + x].push_back({l, std::log1p(d) + 0.5 * u(rng)});
      }
      if (pb.data[y * W + x].empty()) pb.data[y * W + x].push_back({0, 10.0});
    }
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      if (x + 1 < W) pb.edges.push_back({y * W + x, y * W + x + 1}), pb.edge_weight.push_back(0.5);
      if (y + 1 < W) pb.edges.push_back({y * W + x, (y + 1) * W + x}), pb.edge_weight.push_back(0.5);
    }
  pb.label_cost.assign(K, 3.0);
  auto r = alpha_expansion(pb);
  ASSERT_TRUE(r) << r.error().message;
  expect_consistent(pb, *r);
  ASSERT_GE(r->iterations, 2);
  EXPECT_LT(r->expansions, K * r->iterations);

  int total = 0, restarts = 0;
  for (int t = 0; t < 6; ++t) {
    const int p = (5 + 6 * t) * W + 5 + 6 * t;
    LabelingOptions opt;
    opt.initial = r->label;
    int other = -1;
    for (auto [l, c] : pb.data[p])
      if (l != r->label[p] && (other < 0 || l < other)) other = l;
    if (other < 0) continue;
    opt.initial[p] = other;
    auto s = alpha_expansion(pb, opt);
    ASSERT_TRUE(s) << s.error().message;
    expect_consistent(pb, *s);
    EXPECT_EQ(s->label, r->label) << "node " << p;
    EXPECT_EQ(s->energy, r->energy) << "node " << p;
    EXPECT_GE(s->iterations, 2);
    total += s->expansions;
    ++restarts;
  }
  ASSERT_EQ(restarts, 6);
  // 650 with the rule; re-expanding every label after each kept move ran 954.
  EXPECT_LE(total, restarts * K + K);
}

TEST(GraphCutErrors, Rejected) {
  LabelingProblem ok;
  ok.nodes = 2;
  ok.labels = 2;
  ok.data = {{{0, 1.0}, {1, 2.0}}, {{1, 0.0}}};
  ok.edges = {{0, 1}};
  ok.edge_weight = {1.0};
  ASSERT_TRUE(alpha_expansion(ok));

  auto expect_invalid = [](const LabelingProblem& pb, const LabelingOptions& opt = {}) {
    auto r = alpha_expansion(pb, opt);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_FALSE(r.error().message.empty());
  };
  {
    auto pb = ok;
    pb.data[1].clear();
    expect_invalid(pb);  // node without labels
  }
  {
    auto pb = ok;
    pb.data[0].push_back({2, 0.0});
    expect_invalid(pb);  // label out of range
    pb.data[0].back().first = -1;
    expect_invalid(pb);
  }
  {
    auto pb = ok;
    pb.data[0].push_back({0, 3.0});
    expect_invalid(pb);  // label twice
  }
  {
    auto pb = ok;
    pb.edge_weight = {-0.5};
    expect_invalid(pb);  // negative weight
    pb.edge_weight = {std::nan("")};
    expect_invalid(pb);
    pb.edge_weight = {};
    expect_invalid(pb);  // size mismatch
  }
  {
    auto pb = ok;
    pb.edges = {{0, 2}};
    expect_invalid(pb);  // endpoint out of range
  }
  {
    auto pb = ok;
    pb.data[0][0].second = std::numeric_limits<double>::infinity();
    expect_invalid(pb);
  }
  {
    auto pb = ok;
    pb.label_cost = {1.0};
    expect_invalid(pb);  // wrong size
    pb.label_cost = {1.0, -1.0};
    expect_invalid(pb);  // negative label cost
  }
  {
    auto pb = ok;
    pb.nodes = 3;
    expect_invalid(pb);  // data size
  }
  expect_invalid(ok, {.max_cycles = -1});
  expect_invalid(ok, {.initial = {0}});
  expect_invalid(ok, {.initial = {0, 0}});  // node 1 may not take 0
  expect_invalid(ok, {.integer_scale = -1});
  EXPECT_TRUE(std::isinf(labeling_energy(ok, {0, 0})));
  EXPECT_TRUE(std::isinf(labeling_energy(ok, {0})));
  EXPECT_DOUBLE_EQ(labeling_energy(ok, {0, 1}), 1.0 + 0.0 + 1.0);
}

// Out of memory in the max-flow graph is an error value ("out of memory: use a smaller model"),
// not a crash: a child process limits its address space to what it uses plus 48 MB, then cuts a
// chain of 3 million nodes, whose max-flow graph needs more (nodes and arcs: ~300 MB).
TEST(GraphCutErrors, OutOfMemoryIsAnError) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no limit can be set";
#endif
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    LabelingProblem pb;
    pb.nodes = 3'000'000;
    pb.labels = 2;
    pb.data.resize(static_cast<std::size_t>(pb.nodes));
    for (int p = 0; p < pb.nodes; ++p) pb.data[static_cast<std::size_t>(p)] = {{0, p % 2 ? 1.0 : 0.0}, {1, p % 2 ? 0.0 : 1.0}};
    for (int p = 0; p + 1 < pb.nodes; ++p) pb.edges.push_back({p, p + 1}), pb.edge_weight.push_back(0.25);
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const rlim_t used = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE));
    const rlimit limit{used + (48u << 20), used + (48u << 20)};
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(4);
    LabelingOptions opt;
    opt.max_cycles = 1;
    try {
      auto r = alpha_expansion(pb, opt);
      if (r) _exit(1);  // it fitted after all: the test proves nothing
      std::fprintf(stderr, "%s\n", r.error().message.c_str());
      _exit(r.error().message.find("out of memory") != std::string::npos ? 0 : 2);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "escaped: %s\n", e.what());
      _exit(3);  // an exception escaped
    } catch (...) {
      _exit(3);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "the child was killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: it fitted; 2: another error; 3: an exception escaped; 4: no limit";
}

TEST(GraphCutEdgeCases, EmptyAndTrivial) {
  LabelingProblem empty;
  auto r = alpha_expansion(empty);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->label.empty());
  EXPECT_EQ(r->energy, 0.0);

  LabelingProblem loops;  // self-loops and parallel edges
  loops.nodes = 3;
  loops.labels = 2;
  loops.data = {{{0, 0.0}, {1, 1.0}}, {{0, 1.0}, {1, 0.0}}, {{0, 0.4}, {1, 0.0}}};
  loops.edges = {{0, 0}, {1, 2}, {2, 1}, {0, 2}, {0, 2}};
  loops.edge_weight = {5.0, 0.3, 0.3, 0.3, 0.3};
  auto s = alpha_expansion(loops);
  ASSERT_TRUE(s);
  expect_consistent(loops, *s);
  EXPECT_NEAR(s->energy, brute_force(loops).energy, 1e-12);

  auto z = alpha_expansion(loops, {.max_cycles = 0});
  ASSERT_TRUE(z);
  EXPECT_EQ(z->label, (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(z->iterations, 0);
}

TEST(GraphCutLabelOrder, ShuffledOrdersAreLocalOptimaAndRepeatable) {
  // Each seed visits the labels in its own order: the result is still consistent and never
  // worse than the start, the same seed gives the same labeling, and over many problems some
  // seeds reach other local optima than the 0..k-1 order (what bench/graph_cut_real.py's
  // restarts rely on), while none is ever below the brute-force optimum.
  std::mt19937 rng(31);
  int differ = 0;
  for (int trial = 0; trial < 80; ++trial) {
    auto pb = random_problem(rng, 8, 5, 0.5, trial % 2 == 0);
    if (trial % 2) pb.label_cost = {4.0, 9.0, 2.0, 12.0, 6.0};
    const auto base = alpha_expansion(pb, {.max_cycles = 100});
    ASSERT_TRUE(base) << base.error().message;
    const double optimum = brute_force(pb).energy;
    for (unsigned long long seed : {1ull, 2ull, 3ull}) {
      LabelingOptions o;
      o.max_cycles = 100;
      o.label_order_seed = seed;
      const auto a = alpha_expansion(pb, o), b = alpha_expansion(pb, o);
      ASSERT_TRUE(a && b);
      expect_consistent(pb, *a);
      EXPECT_EQ(a->label, b->label);
      EXPECT_GE(a->energy, optimum - 1e-9);
      differ += a->label != base->label;
    }
  }
  EXPECT_GT(differ, 0);
}
