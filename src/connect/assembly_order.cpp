// The order the pieces go on (connect.hpp, assembly_order): piece a must precede piece b when
// b, seated, stands in a's way; a topological order of that relation, or the pieces a cycle
// leaves over.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "connect/sweep_grid.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/coverage.hpp"

namespace zomefab {

AssemblyOrder assembly_order(const std::vector<TriangleMesh>& pieces, const std::vector<Eigen::Vector3d>& directions,
                             const Eigen::Vector3d& up) {
  AssemblyOrder out;
  const int n = static_cast<int>(pieces.size());
  std::vector<Eigen::AlignedBox3d> boxes(static_cast<std::size_t>(n));
  std::vector<SurfaceRaycaster> rays;
  rays.reserve(pieces.size());
  for (int i = 0; i < n; ++i) {
    for (const auto& v : pieces[static_cast<std::size_t>(i)].vertices) boxes[static_cast<std::size_t>(i)].extend(v);
    rays.emplace_back(pieces[static_cast<std::size_t>(i)]);
  }
  // Ordered pairs (moving i, still j) whose swept box can meet: i's box stretched far along
  // its direction against j's box.
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = directions[static_cast<std::size_t>(i)];
    Eigen::AlignedBox3d swept = boxes[static_cast<std::size_t>(i)];
    swept.extend(boxes[static_cast<std::size_t>(i)].min() + 1e4 * d);
    swept.extend(boxes[static_cast<std::size_t>(i)].max() + 1e4 * d);
    for (int j = 0; j < n; ++j)
      if (j != i && swept.intersects(boxes[static_cast<std::size_t>(j)])) pairs.emplace_back(i, j);
  }
  std::vector<char> blocked(pairs.size(), 0);
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
    const auto [i, j] = pairs[k];
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    blocked[k] = sweep_blocked(pieces[ui], boxes[ui], rays[ui], directions[ui], pieces[uj], boxes[uj], rays[uj]).rays > 0;
  });
  std::vector<std::vector<int>> after(static_cast<std::size_t>(n));  // i -> pieces that must come after i
  std::vector<int> indegree(static_cast<std::size_t>(n), 0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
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
      if (done[ui] || indegree[ui] != 0) continue;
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
    out.problems.push_back(fmt::format("{} piece(s) block each other in a cycle (piece indices:{})", out.unplaced.size(), list));
  }
  return out;
}

}  // namespace zomefab
