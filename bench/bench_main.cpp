// Benchmarks of the hot paths. Run: ./build/bench/zomefab_bench (figures go to docs/benchmarks.md
// with the machine they came from; compare as ratios within one run on these noisy machines).
#include <benchmark/benchmark.h>

#include <random>

#include "zomefab/collision.hpp"
#include "zomefab/cube_lattice.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/zome.hpp"

using namespace zomefab;

namespace {

const PreparedModel& model(const char* name) {
  static std::map<std::string, PreparedModel> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    auto m = prepare_model(std::string(ZOMEFAB_SHARED_DIR "/meshes/") + name, ScaleRequest{400.0, std::nullopt, Axis::kY});
    if (!m) throw std::runtime_error(m.error().message);
    it = cache.emplace(name, std::move(*m)).first;
  }
  return it->second;
}

void BM_GoldenSign(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> d(-1000, 1000);
  std::vector<Golden> v(1024);
  for (auto& g : v) g = {d(rng), d(rng)};
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(v[i++ & 1023].sign());
}
BENCHMARK(BM_GoldenSign);

void BM_MatchStrut(benchmark::State& state) {
  std::vector<GVec3> v;
  for (const Hole& h : holes())
    for (const StrutPart& p : catalogue())
      if (p.color == h.color) v.push_back(strut_vector(h.index, p));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(match_strut(v[i++ % v.size()]));
}
BENCHMARK(BM_MatchStrut);

void BM_CollisionQuery(benchmark::State& state) {
  // A 10×10×10 B0 lattice of balls and struts; query random struts inside it.
  Frame f;
  const auto b0 = *find_part("B0");
  const GVec3 ex = strut_vector(0, b0), ey = strut_vector(1, b0), ez = strut_vector(2, b0);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) f.add_ball(Golden{i, 0} * ex + Golden{j, 0} * ey + Golden{k, 0} * ez);
  for (int a = 0; a < 1000; ++a)
    for (int d : {1, 10, 100})
      if (a + d < 1000 && (d != 1 || (a % 10) != 9) && (d != 10 || ((a / 10) % 10) != 9)) f.add_strut(a, a + d);
  const CollisionIndex index = index_frame(f);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 9 * 46.27);
  std::vector<PartShape> q;
  for (int i = 0; i < 1024; ++i) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    q.push_back({a, a + Eigen::Vector3d(40, 10, 5), 3.2, -5, -6});
  }
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(index.is_free(q[i++ & 1023]));
  state.counters["parts"] = static_cast<double>(index.size());
}
BENCHMARK(BM_CollisionQuery);

void BM_SignedDistance(benchmark::State& state) {
  const PreparedModel& m = model("nefertiti.obj");
  const SurfaceDistance surface(m.mesh);
  Eigen::AlignedBox3d box;
  for (const auto& v : m.mesh.vertices) box.extend(v);
  std::mt19937 rng(3);
  std::vector<Eigen::Vector3d> pts(1024);
  for (auto& p : pts) p = box.sample();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(surface.signed_distance(pts[i++ & 1023]));
  state.counters["triangles"] = static_cast<double>(m.mesh.triangles.size());
}
BENCHMARK(BM_SignedDistance);

void BM_CubeLattice(benchmark::State& state, const char* name) {
  const PreparedModel& m = model(name);
  const SurfaceDistance surface(m.mesh);
  int balls = 0;
  for (auto _ : state) {
    auto r = cube_lattice_frame(m.mesh, surface, CubeLatticeOptions{});
    balls = r ? static_cast<int>(r->frame.balls.size()) : 0;
  }
  state.counters["balls"] = balls;
  state.counters["triangles"] = static_cast<double>(m.mesh.triangles.size());
}
BENCHMARK_CAPTURE(BM_CubeLattice, spot, "spot.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CubeLattice, nefertiti, "nefertiti.obj")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
