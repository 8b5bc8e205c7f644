// The optimizer's proposal rate on real models (issue 3's target: >= 100,000 proposals per
// second on a ~50k-triangle model). One run of the paper's schedule (T 1 → 0.001, x0.99 every 100
// proposals: 68,800 proposals) per iteration.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "zomefab/cube_lattice.hpp"
#include "zomefab/distance_field.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/optimize.hpp"
#include "zomefab/surface_samples.hpp"

using namespace zomefab;

namespace {

struct Scene {
  PreparedModel model;
  std::unique_ptr<SurfaceDistance> surface;
  std::optional<DistanceField> field;
  SurfaceSamples samples;
  Frame initial;
};

Scene& scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Scene>> cache;
  auto& s = cache[name];
  if (!s) {
    s = std::make_unique<Scene>();
    auto m = prepare_model(std::string(ZOMEFAB_SHARED_DIR "/meshes/") + name, ScaleRequest{400.0, std::nullopt, Axis::kY});
    if (!m) throw std::runtime_error(m.error().message);
    s->model = std::move(*m);
    s->surface = std::make_unique<SurfaceDistance>(s->model.mesh);
    auto f = DistanceField::build(s->model.mesh, 1.0);
    if (f) s->field = std::move(*f);
    s->samples = sample_surface(s->model.mesh, 4000, 1);
    auto init = cube_lattice_frame(s->model.mesh, *s->surface, CubeLatticeOptions{});
    if (!init) throw std::runtime_error(init.error().message);
    s->initial = init->frame;
  }
  return *s;
}

void BM_Anneal(benchmark::State& state, const char* name, bool fast) {
  Scene& s = scene(name);
  FreeRegion region(*s.surface, FreeRegionSpec{});
  if (fast && s.field) region = FreeRegion(*s.surface, FreeRegionSpec{}, &*s.field);
  std::int64_t proposals = 0;
  std::size_t parts = 0;
  for (auto _ : state) {
    AnnealOptions opt;
    opt.cooling_every = 100;
    auto r = anneal_frame(s.initial, region, s.samples, opt);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    proposals += r->proposals;
    parts = r->frame.balls.size() + r->frame.struts.size();
  }
  state.counters["proposals_per_s"] = benchmark::Counter(static_cast<double>(proposals), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(s.model.mesh.triangles.size());
  state.counters["parts"] = static_cast<double>(parts);
}
BENCHMARK_CAPTURE(BM_Anneal, spot_exact, "spot.obj", false)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_Anneal, spot_field, "spot.obj", true)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_Anneal, kitten_exact, "kitten.obj", false)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_Anneal, kitten_field, "kitten.obj", true)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_Anneal, nefertiti_exact, "nefertiti.obj", false)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_Anneal, nefertiti_field, "nefertiti.obj", true)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
