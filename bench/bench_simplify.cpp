// The report's view meshes (simplify.hpp, simplified_for_view): a piece of about 80k triangles
// (an ellipsoid, subdivided 6 times: 81,920) brought down to the report's 6,000, and the
// model's 40,000. Compare the rows as ratios in one run.
#include <benchmark/benchmark.h>

#include "../tests/shapes.hpp"
#include "zomefab/simplify.hpp"

namespace {

void BM_SimplifyForView(benchmark::State& state) {
  using namespace zomefab;
  const TriangleMesh piece = test::make_ellipsoid({0, 0, 0}, {80, 60, 40}, 6);
  const auto target = static_cast<std::size_t>(state.range(0));
  std::size_t left = 0;
  for (auto _ : state) {
    TriangleMesh view = simplified_for_view(piece, target);
    left = view.triangles.size();
    benchmark::DoNotOptimize(view);
  }
  state.counters["from"] = static_cast<double>(piece.triangles.size());
  state.counters["to"] = static_cast<double>(left);
}
BENCHMARK(BM_SimplifyForView)->Arg(6000)->Arg(40000)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
