// Alpha-expansion speed on a surface-like graph (issue 4's target: ~100k triangles, ~100 labels,
// under 5 s on this machine). The graph is the dual of a triangulated torus: a 316 x 316 brick
// wall, every node with exactly 3 neighbours (99,856 nodes, 149,784 edges), node positions
// jittered. 100 labels are random points on the torus; each node may take its 8 nearest labels
// at cost log(1 + d) (d = distance in node spacings) plus noise in [0, 0.5); Potts weight
// 0.5 x edge length. Arguments: 0 = double capacities, 1 = int64 capacities (scale 1e6),
// 2 = double with a label cost of 200 per label, 3 = double with 4x the Potts weights (longer
// boundaries to straighten, harder cuts).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "zomefab/graph_cut.hpp"

using namespace zomefab;

namespace {

const LabelingProblem& surface_problem() {
  static const LabelingProblem pb = [] {
    const int N = 316;
    const double Lx = N, Ly = N * std::sqrt(3.0) / 2.0;
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> jitter(-0.25, 0.25), u(0.0, 1.0);
    std::vector<double> px(N * N), py(N * N);
    auto id = [&](int i, int j) { return ((j + N) % N) * N + (i + N) % N; };
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        px[id(i, j)] = i + 0.5 * (j % 2) + jitter(rng);
        py[id(i, j)] = j * std::sqrt(3.0) / 2.0 + jitter(rng);
      }
    auto wrap = [](double d, double L) {
      d = std::fmod(std::abs(d), L);
      return std::min(d, L - d);
    };
    auto dist = [&](double ax, double ay, double bx, double by) { return std::hypot(wrap(ax - bx, Lx), wrap(ay - by, Ly)); };

    LabelingProblem p;
    p.nodes = N * N;
    p.labels = 100;
    // Brick wall: left and right neighbours, and up (i + j even) or down (odd): 3 per node.
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        const int a = id(i, j);
        const int r = id(i + 1, j);
        p.edges.push_back({a, r});
        p.edge_weight.push_back(0.5 * dist(px[a], py[a], px[r], py[r]));
        if ((i + j) % 2 == 0) {
          const int up = id(i, j + 1);
          p.edges.push_back({a, up});
          p.edge_weight.push_back(0.5 * dist(px[a], py[a], px[up], py[up]));
        }
      }
    std::vector<double> lx(p.labels), ly(p.labels);
    for (int l = 0; l < p.labels; ++l) lx[l] = u(rng) * Lx, ly[l] = u(rng) * Ly;
    p.data.resize(p.nodes);
    std::vector<std::pair<double, int>> d(p.labels);
    for (int v = 0; v < p.nodes; ++v) {
      for (int l = 0; l < p.labels; ++l) d[l] = {dist(px[v], py[v], lx[l], ly[l]), l};
      std::partial_sort(d.begin(), d.begin() + 8, d.end());
      for (int t = 0; t < 8; ++t) p.data[v].push_back({d[t].second, std::log1p(d[t].first) + 0.5 * u(rng)});
    }
    return p;
  }();
  return pb;
}

void BM_AlphaExpansion(benchmark::State& state) {
  LabelingProblem pb = surface_problem();
  LabelingOptions opt;
  opt.max_cycles = 20;
  if (state.range(0) == 1) opt.integer_scale = 1e6;
  if (state.range(0) == 2) pb.label_cost.assign(pb.labels, 200.0);
  if (state.range(0) == 3)
    for (double& w : pb.edge_weight) w *= 4;
  LabelingResult last;
  for (auto _ : state) {
    auto r = alpha_expansion(pb, opt);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    last = std::move(*r);
    benchmark::DoNotOptimize(last.energy);
  }
  state.counters["nodes"] = pb.nodes;
  state.counters["edges"] = static_cast<double>(pb.edges.size());
  state.counters["cycles"] = last.iterations;
  state.counters["moves"] = last.moves;
  state.counters["E0"] = last.cycle_energy.front();
  state.counters["E"] = last.energy;
  state.counters["labels_used"] = last.labels_used;
}
BENCHMARK(BM_AlphaExpansion)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

// ---- The partition's graph cut on real problems ------------------------------------------------
// Problems dumped by real builds (ZOMEFAB_DEBUG_GRAPH_CUT; bench/graph_cut_real.py makes one per
// shared model into a folder and names it in ZOMEFAB_GRAPH_CUT_DUMPS), each DIR/NAME.zflabel:
//   BM_RealGraphCut/NAME          the build's own call: its start, its options (10 cycles at most);
//   BM_RealGraphCutNoLabelCost/NAME  the same without the label costs (what they cost in time);
//   BM_RealGraphCutLonger/NAME    a longer search for a lower energy: the build's start run to
//                                 convergence, then ZOMEFAB_GRAPH_CUT_RESTARTS (8) restarts in
//                                 shuffled label orders from it and from the cheapest labels; the
//                                 best energy found stands in for the optimum (gap: how far above
//                                 it the build's run ends).
// Without the variable nothing is registered (CI and a plain run skip them).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "zomefab/labeling_file.hpp"

namespace {

struct RealProblem {
  std::string name;
  LabelingFile file;
};

LabelingResult solve_or_die(const LabelingProblem& pb, const LabelingOptions& o) {
  auto r = alpha_expansion(pb, o);
  if (!r) throw std::runtime_error(r.error().message);
  return std::move(*r);
}

void real_graph_cut(benchmark::State& state, const RealProblem* rp, bool label_costs) {
  LabelingOptions o;
  o.initial = rp->file.initial;
  LabelingProblem without;
  if (!label_costs) without = rp->file.problem, without.label_cost.clear();
  const LabelingProblem& pb = label_costs ? rp->file.problem : without;
  LabelingResult last;
  for (auto _ : state) {
    last = solve_or_die(pb, o);
    benchmark::DoNotOptimize(last.energy);
  }
  state.counters["nodes"] = pb.nodes;
  state.counters["edges"] = static_cast<double>(pb.edges.size());
  state.counters["labels"] = pb.labels;
  state.counters["cycles"] = last.iterations;
  state.counters["expansions"] = last.expansions;
  state.counters["moves"] = last.moves;
  // 1 when the last cycle changed nothing (the run ended at a local optimum, not at max_cycles).
  state.counters["converged"] = last.cycle_energy.size() >= 2 && last.cycle_energy.back() == last.cycle_energy[last.cycle_energy.size() - 2];
  state.counters["E0"] = last.cycle_energy.front();
  state.counters["E"] = last.energy;
  state.counters["labels_used"] = last.labels_used;
}
void BM_RealGraphCut(benchmark::State& state, const RealProblem* rp) { real_graph_cut(state, rp, true); }
void BM_RealGraphCutNoLabelCost(benchmark::State& state, const RealProblem* rp) { real_graph_cut(state, rp, false); }

void BM_RealGraphCutLonger(benchmark::State& state, const RealProblem* rp) {
  const LabelingProblem& pb = rp->file.problem;
  const char* env = std::getenv("ZOMEFAB_GRAPH_CUT_RESTARTS");
  const int restarts = env ? std::max(0, std::atoi(env)) : 8;
  double build = 0, converged = 0, best = 0, best_used = 0;
  int runs = 0, best_run = 0;
  for (auto _ : state) {
    LabelingOptions o;
    o.initial = rp->file.initial;
    build = solve_or_die(pb, o).energy;
    o.max_cycles = 1000;
    const LabelingResult c = solve_or_die(pb, o);
    converged = best = c.energy, best_used = c.labels_used, runs = 1, best_run = 0;
    for (int i = 1; i <= 2 * restarts; ++i) {
      LabelingOptions r;
      r.max_cycles = 1000;
      r.label_order_seed = static_cast<unsigned long long>(i);
      if (i <= restarts) r.initial = rp->file.initial;  // then the cheapest labels, the solver's own start
      const LabelingResult x = solve_or_die(pb, r);
      ++runs;
      if (x.energy < best) best = x.energy, best_used = x.labels_used, best_run = i;
    }
  }
  state.counters["runs"] = runs;
  state.counters["E_build"] = build;
  state.counters["E_converged"] = converged;
  state.counters["E_best"] = best;
  state.counters["best_run"] = best_run;  // 0: the build's order to convergence; 1..R its start; R+1..2R the cheapest labels
  state.counters["labels_used_best"] = best_used;
  state.counters["gap"] = best != 0 ? build / best - 1 : 0;
}

const bool real_problems_registered = [] {
  const char* dir = std::getenv("ZOMEFAB_GRAPH_CUT_DUMPS");
  if (!dir) return false;
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".zflabel") files.push_back(e.path());
  if (ec) std::cerr << "ZOMEFAB_GRAPH_CUT_DUMPS: " << dir << ": " << ec.message() << "\n";
  std::sort(files.begin(), files.end());
  static std::vector<RealProblem> problems;  // registered by address: sized before any is taken
  problems.reserve(files.size());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    auto parsed = parse_labeling_file(bytes.str());
    if (!parsed) {
      std::cerr << f.string() << ": " << parsed.error().message << "\n";
      continue;
    }
    problems.push_back({f.stem().string(), std::move(*parsed)});
  }
  for (const RealProblem& p : problems) {
    benchmark::RegisterBenchmark(("BM_RealGraphCut/" + p.name).c_str(), BM_RealGraphCut, &p)->Unit(benchmark::kMillisecond)->Iterations(3);
    benchmark::RegisterBenchmark(("BM_RealGraphCutNoLabelCost/" + p.name).c_str(), BM_RealGraphCutNoLabelCost, &p)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
    benchmark::RegisterBenchmark(("BM_RealGraphCutLonger/" + p.name).c_str(), BM_RealGraphCutLonger, &p)->Unit(benchmark::kSecond)->Iterations(1);
  }
  return true;
}();

}  // namespace
