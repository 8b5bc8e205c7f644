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
