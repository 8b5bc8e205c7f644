// The exact union of a piece with its pegs (boolean.hpp, mesh_union) as the piece grows: a plate
// over two balls, its two pegs placed by place_pegs, plates of about 12k, 50k and 200k triangles
// (issue 9 asks for the cost on a 200k-triangle piece). Compare the rows as ratios in one run.
#include <benchmark/benchmark.h>

#include "../tests/shapes.hpp"
#include "zomefab/boolean.hpp"
#include "zomefab/connect.hpp"

namespace {

void BM_FusePegs(benchmark::State& state) {
  using namespace zomefab;
  Frame frame;
  frame.add_ball(GVec3{});
  frame.add_ball(strut_vector(0, *find_part("B0")));
  (void)frame.add_strut(0, 1);
  const TriangleMesh plate = test::make_fine_box({-60, -60, 30}, {110, 60, 32.5}, static_cast<int>(state.range(0)));
  const auto pegs = place_pegs(frame, {plate});
  if (!pegs || pegs->front().pegs.size() != 2) {
    state.SkipWithError("the plate did not get two pegs");
    return;
  }
  std::vector<TriangleMesh> parts{plate};
  for (TriangleMesh& m : peg_solids(frame, pegs->front(), ConnectOptions{}.shape)) parts.push_back(std::move(m));
  for (auto _ : state) {
    auto fused = mesh_union(parts);
    if (!fused) state.SkipWithError("union failed");
    benchmark::DoNotOptimize(fused);
  }
  state.counters["triangles"] = static_cast<double>(plate.triangles.size());
}
// 12 n² triangles: n = 32 (12k), 64 (49k), 129 (200k).
BENCHMARK(BM_FusePegs)->Arg(32)->Arg(64)->Arg(129)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
