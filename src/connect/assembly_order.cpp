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

AssemblyOrder topological_order(const std::vector<std::pair<int, int>>& before, const std::vector<double>& height,
                                const std::vector<char>& moves) {
  AssemblyOrder out;
  const int n = static_cast<int>(height.size());
  out.before = before;
  std::vector<std::vector<int>> after(static_cast<std::size_t>(n));  // i -> pieces that must come after i
  std::vector<int> indegree(static_cast<std::size_t>(n), 0);
  for (const auto& [i, j] : before) {
    after[static_cast<std::size_t>(i)].push_back(j);
    ++indegree[static_cast<std::size_t>(j)];
  }
  std::vector<char> done(static_cast<std::size_t>(n), 0);
  for (int step = 0; step < n; ++step) {
    int pick = -1;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (done[ui] || indegree[ui] != 0 || !moves[ui]) continue;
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
    out.problems.push_back(fmt::format("{} piece(s) block each other in a cycle or have no direction (piece indices:{})", out.unplaced.size(), list));
  }
  return out;
}

AssemblyOrder assembly_order(const std::vector<TriangleMesh>& pieces, const std::vector<Eigen::Vector3d>& directions,
                             const Eigen::Vector3d& up) {
  const int n = static_cast<int>(pieces.size());
  std::vector<Eigen::AlignedBox3d> boxes(static_cast<std::size_t>(n));
  std::vector<SurfaceRaycaster> rays;
  rays.reserve(pieces.size());
  std::vector<double> height(static_cast<std::size_t>(n));
  std::vector<char> moves(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    for (const auto& v : pieces[ui].vertices) boxes[ui].extend(v);
    rays.emplace_back(pieces[ui]);
    height[ui] = boxes[ui].center().dot(up);
    // A piece without a direction has no motion to check: it is left out of the order.
    moves[ui] = directions[ui].norm() > 0.5;
  }
  // Ordered pairs (moving i, still j) whose swept box can meet.
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i && moves[static_cast<std::size_t>(i)] && moves[static_cast<std::size_t>(j)] &&
          swept_boxes_meet(boxes[static_cast<std::size_t>(i)], directions[static_cast<std::size_t>(i)], boxes[static_cast<std::size_t>(j)]))
        pairs.emplace_back(i, j);
  std::vector<char> blocked(pairs.size(), 0);
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
    const auto [i, j] = pairs[k];
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    blocked[k] = sweep_blocked(pieces[ui], boxes[ui], rays[ui], directions[ui], pieces[uj], boxes[uj], rays[uj]).rays > 0;
  });
  std::vector<std::pair<int, int>> before;
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (blocked[k]) before.push_back(pairs[k]);
  return topological_order(before, height, moves);
}

}  // namespace zomefab
