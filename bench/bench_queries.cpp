// The order search's per-solid costs (assembly_plan.cpp): the ray tree every new solid gets
// (SurfaceRaycaster), a sweep's rays against it, and the content name each solid is known by
// (mesh_content_name). The horse at 400 mm (96,966 triangles) is about a 400 mm piece's size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

#include "connect/fuse_cache.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/surface_query.hpp"

using namespace zomefab;

namespace {

const TriangleMesh& horse() {
  static const TriangleMesh m = [] {
    auto p = prepare_model(ZOMEFAB_SHARED_DIR "/meshes/horse.ply", ScaleRequest{400.0, std::nullopt, Axis::kY});
    if (!p) throw std::runtime_error(p.error().message);
    return p->mesh;
  }();
  return m;
}

void BM_RaycasterBuild(benchmark::State& state) {
  const TriangleMesh& m = horse();
  for (auto _ : state) {
    SurfaceRaycaster rays(m);
    benchmark::DoNotOptimize(rays);
  }
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}
BENCHMARK(BM_RaycasterBuild)->Unit(benchmark::kMillisecond);

// Rays from random points in the box, random directions; a hit or a miss each.
void BM_RaycasterFirstHit(benchmark::State& state) {
  const TriangleMesh& m = horse();
  const SurfaceRaycaster rays(m);
  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> queries(4096);
  for (auto& [o, d] : queries) {
    o = box.min() + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(box.sizes());
    d = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
  }
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto& [o, d] = queries[i++ & 4095];
    hits += rays.first_hit(o, d).has_value();
  }
  benchmark::DoNotOptimize(hits);
}
BENCHMARK(BM_RaycasterFirstHit);

void BM_MeshContentName(benchmark::State& state) {
  const TriangleMesh& m = horse();
  std::uint64_t h = 0;
  for (auto _ : state) benchmark::DoNotOptimize(h ^= mesh_content_name(m));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(m.vertices.size() * sizeof(Eigen::Vector3d) + m.triangles.size() * sizeof(std::array<int, 3>)));
}
BENCHMARK(BM_MeshContentName)->Unit(benchmark::kMicrosecond);

// What mesh_content_name was before XXH3 (the same bytes, FNV-1a a byte at a time): the ratio.
void BM_MeshContentNameFnv1a(benchmark::State& state) {
  const TriangleMesh& m = horse();
  const auto fnv = [](const TriangleMesh& mesh) {
    std::uint64_t h = 1469598103934665603ull;
    const auto mix = [&h](const void* data, std::size_t bytes) {
      const auto* c = static_cast<const unsigned char*>(data);
      for (std::size_t i = 0; i < bytes; ++i) h = (h ^ c[i]) * 1099511628211ull;
    };
    for (const auto& v : mesh.vertices) mix(v.data(), 3 * sizeof(double));
    for (const auto& t : mesh.triangles) mix(t.data(), 3 * sizeof(int));
    return h;
  };
  std::uint64_t h = 0;
  for (auto _ : state) benchmark::DoNotOptimize(h ^= fnv(m));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(m.vertices.size() * sizeof(Eigen::Vector3d) + m.triangles.size() * sizeof(std::array<int, 3>)));
}
BENCHMARK(BM_MeshContentNameFnv1a)->Unit(benchmark::kMicrosecond);

}  // namespace
