// Benchmarks of the hot paths. Run: ./build/bench/zomefab_bench (figures go to docs/benchmarks.md
// with the machine they came from; compare as ratios within one run on these noisy machines).
#include <benchmark/benchmark.h>

#include <random>

#include "zomefab/collision.hpp"
#include "zomefab/cube_lattice.hpp"
#include "zomefab/distance_field.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/slicer.hpp"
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

// The mesh check every cut piece and every fused piece goes through (mesh_check.cpp): the
// horse's 96,966 triangles, about a 400 mm piece's size.
void BM_AnalyzeMesh(benchmark::State& state) {
  const PreparedModel& m = model("horse.ply");
  std::size_t edges = 0;
  for (auto _ : state) {
    const MeshReport r = analyze_mesh(m.mesh);
    edges += r.open_edges + r.components;
    benchmark::DoNotOptimize(edges);
  }
  state.counters["triangles"] = static_cast<double>(m.mesh.triangles.size());
}
BENCHMARK(BM_AnalyzeMesh)->Unit(benchmark::kMillisecond);

// Reading a slice's figures (slicer.hpp): G-code shaped like PrusaSlicer's, 1,000,000 moves
// (a solid 300 mm part's G-code is ~68 MB, about 2.5 million lines), a tenth of them support.
void BM_ReadGcodeFigures(benchmark::State& state) {
  std::string gcode;
  gcode.reserve(40'000'000);
  for (int i = 0; i < 1'000'000; ++i) {
    if (i % 1000 == 0) gcode += i % 10'000 == 0 ? ";TYPE:Support material\n" : ";TYPE:Perimeter\n";
    gcode += "G1 X" + std::to_string(100 + i % 97) + ".123 Y" + std::to_string(50 + i % 89) + ".456 E.04321\n";
  }
  gcode += "; filament used [mm] = 12007.58\n; filament used [g] = 35.81\n; estimated printing time (normal mode) = 2h 57m 2s\n";
  for (auto _ : state) {
    auto f = read_gcode_figures(gcode, 1.75, 1.24);
    benchmark::DoNotOptimize(f);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(gcode.size()));
}
BENCHMARK(BM_ReadGcodeFigures)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// ---- The distance field (fast path of FreeRegion) ------------------------------------------
namespace {

// nefertiti at 400 mm: the exact distance, the 1 mm field, and random queries inside the model.
struct FieldFixture {
  const PreparedModel& m = model("nefertiti.obj");
  SurfaceDistance surface{m.mesh};
  DistanceField field = [this] {
    auto f = DistanceField::build(m.mesh, 1.0);
    if (!f) throw std::runtime_error(f.error().message);
    return std::move(*f);
  }();
  std::vector<Eigen::Vector3d> points;                                 // uniform in the bounding box
  std::vector<Eigen::Vector3d> inside;                                 // uniform inside the model
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> b0_struts;  // B0-long, starting inside
  FieldFixture() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> g(0, 1);
    const Eigen::AlignedBox3d& box = field.mesh_box();
    auto in_box = [&] { return Eigen::Vector3d(box.min() + (box.sizes().array() * Eigen::Array3d(u(rng), u(rng), u(rng))).matrix()); };
    while (points.size() < 4096) points.push_back(in_box());
    while (inside.size() < 4096) {
      const Eigen::Vector3d p = in_box();
      if (surface.inside(p)) inside.push_back(p);
    }
    for (const auto& a : inside) b0_struts.emplace_back(a, a + 46.3 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  }
};
const FieldFixture& fixture() {
  static const FieldFixture f;
  return f;
}

void BM_FieldBounds(benchmark::State& state) {
  const FieldFixture& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.field.bounds(f.points[i++ & 4095]));
  state.counters["voxels"] = static_cast<double>(f.field.stored_voxels());
}
BENCHMARK(BM_FieldBounds);

void sphere_bench(benchmark::State& state, bool fast) {
  const FieldFixture& f = fixture();
  const FreeRegion region(f.surface, FreeRegionSpec{}, fast ? &f.field : nullptr);
  const double r = PartGeometry{}.ball_radius;
  std::size_t i = 0, yes = 0, n = 0;
  for (auto _ : state) {
    const bool h = region.holds_sphere(f.inside[i++ & 4095], r);
    benchmark::DoNotOptimize(h);
    yes += h, ++n;
  }
  state.counters["held"] = static_cast<double>(yes) / static_cast<double>(std::max<std::size_t>(n, 1));
}
void BM_FreeRegionSphereExact(benchmark::State& state) { sphere_bench(state, false); }
void BM_FreeRegionSphereFast(benchmark::State& state) { sphere_bench(state, true); }
BENCHMARK(BM_FreeRegionSphereExact);
BENCHMARK(BM_FreeRegionSphereFast);

void capsule_bench(benchmark::State& state, bool fast) {
  const FieldFixture& f = fixture();
  const FreeRegion region(f.surface, FreeRegionSpec{}, fast ? &f.field : nullptr);
  const double r = PartGeometry{}.blue_radius;
  std::size_t i = 0, yes = 0, n = 0;
  for (auto _ : state) {
    const auto& [a, b] = f.b0_struts[i++ & 4095];
    const bool h = region.holds_capsule(a, b, r);
    benchmark::DoNotOptimize(h);
    yes += h, ++n;
  }
  state.counters["held"] = static_cast<double>(yes) / static_cast<double>(std::max<std::size_t>(n, 1));
}
void BM_FreeRegionCapsuleExact(benchmark::State& state) { capsule_bench(state, false); }
void BM_FreeRegionCapsuleFast(benchmark::State& state) { capsule_bench(state, true); }
BENCHMARK(BM_FreeRegionCapsuleExact);
BENCHMARK(BM_FreeRegionCapsuleFast);

void BM_FieldBuild(benchmark::State& state) {
  const PreparedModel& m = model("nefertiti.obj");
  std::size_t voxels = 0, bytes = 0;
  for (auto _ : state) {
    auto f = DistanceField::build(m.mesh, 1.0);
    if (!f) {
      state.SkipWithError(f.error().message.c_str());
      break;
    }
    voxels = f->stored_voxels();
    bytes = f->memory_bytes();
  }
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_FieldBuild)->Unit(benchmark::kSecond)->Iterations(2);

}  // namespace
