// The order the pieces go on (connect.hpp, assembly_order): piece a must precede piece b when
// b, seated, stands in a's way; a topological order of that relation, or the pieces a cycle
// leaves over.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "connect/sweep_grid.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/coverage.hpp"
#include "zomefab/free_region.hpp"

namespace zomefab {

AssemblyOrder assembly_order(const std::vector<TriangleMesh>& pieces, const std::vector<Eigen::Vector3d>& directions,
                             const Eigen::Vector3d& up, double near_mm) {
  AssemblyOrder out;
  const int n = static_cast<int>(pieces.size());
  std::vector<Eigen::AlignedBox3d> boxes(static_cast<std::size_t>(n));
  std::vector<SurfaceRaycaster> rays;
  rays.reserve(pieces.size());
  for (int i = 0; i < n; ++i) {
    for (const auto& v : pieces[static_cast<std::size_t>(i)].vertices) boxes[static_cast<std::size_t>(i)].extend(v);
    rays.emplace_back(pieces[static_cast<std::size_t>(i)]);
  }
  std::vector<std::unique_ptr<SurfaceDistance>> near(pieces.size());
  if (near_mm > 0)
    tbb::parallel_for(0, n, [&](int i) { near[static_cast<std::size_t>(i)] = std::make_unique<SurfaceDistance>(pieces[static_cast<std::size_t>(i)]); });
  // Ordered pairs (moving i, still j) whose swept box can meet: i's box stretched far along
  // its direction against j's box.
  std::vector<std::pair<int, int>> pairs;
  // A piece without a direction (no pegs) has no motion to check: it is left out of the order.
  const auto moves = [&](int i) { return directions[static_cast<std::size_t>(i)].norm() > 0.5; };
  for (int i = 0; i < n; ++i) {
    if (!moves(i)) continue;
    const Eigen::Vector3d d = directions[static_cast<std::size_t>(i)];
    Eigen::AlignedBox3d swept = boxes[static_cast<std::size_t>(i)];
    swept.extend(boxes[static_cast<std::size_t>(i)].min() + 1e4 * d);
    swept.extend(boxes[static_cast<std::size_t>(i)].max() + 1e4 * d);
    for (int j = 0; j < n; ++j)
      if (j != i && moves(j) && swept.intersects(boxes[static_cast<std::size_t>(j)])) pairs.emplace_back(i, j);
  }
  std::vector<char> blocked(pairs.size(), 0);
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
    const auto [i, j] = pairs[k];
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    blocked[k] = sweep_blocked(pieces[ui], boxes[ui], rays[ui], directions[ui], pieces[uj], boxes[uj], rays[uj], near[ui].get(), near[uj].get(),
                               near_mm)
                     .rays > 0;
  });
  std::vector<std::vector<int>> after(static_cast<std::size_t>(n));  // i -> pieces that must come after i
  std::vector<int> indegree(static_cast<std::size_t>(n), 0);
  const bool debug = std::getenv("ZOMEFAB_DEBUG_ORDER") != nullptr;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (debug && blocked[k]) {
      const auto [i, j] = pairs[k];
      const SweepHit h = sweep_blocked(pieces[static_cast<std::size_t>(i)], directions[static_cast<std::size_t>(i)], pieces[static_cast<std::size_t>(j)]);
      std::fprintf(stderr, "order: %d moving (%.2f %.2f %.2f) blocked by %d: %zu rays, at (%.1f %.1f %.1f)\n", i, directions[static_cast<std::size_t>(i)].x(),
                   directions[static_cast<std::size_t>(i)].y(), directions[static_cast<std::size_t>(i)].z(), j, h.rays, h.at.x(), h.at.y(), h.at.z());
    }
    if (!blocked[k]) continue;
    const auto [i, j] = pairs[k];
    out.before.emplace_back(i, j);
    after[static_cast<std::size_t>(i)].push_back(j);
    ++indegree[static_cast<std::size_t>(j)];
  }
  std::vector<double> height(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) height[static_cast<std::size_t>(i)] = boxes[static_cast<std::size_t>(i)].center().dot(up);
  std::vector<char> done(static_cast<std::size_t>(n), 0);
  for (int step = 0; step < n; ++step) {
    int pick = -1;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (done[ui] || indegree[ui] != 0 || !moves(i)) continue;
      if (pick < 0 || height[ui] < height[static_cast<std::size_t>(pick)] - 1e-9) pick = i;
    }
    if (pick < 0) break;
    done[static_cast<std::size_t>(pick)] = 1;
    out.order.push_back(pick);
    for (int j : after[static_cast<std::size_t>(pick)]) --indegree[static_cast<std::size_t>(j)];
  }
  for (int i = 0; i < n; ++i)
    if (!done[static_cast<std::size_t>(i)]) out.unplaced.push_back(i);
  if (!out.unplaced.empty()) {
    std::string list;
    for (int i : out.unplaced) list += fmt::format(" {}", i);
    out.problems.push_back(fmt::format("{} piece(s) block each other in a cycle or have no pegs (piece indices:{})", out.unplaced.size(), list));
  }
  return out;
}

}  // namespace zomefab
