// The order the pieces go on (connect.hpp, assembly_order): piece a must precede piece b when
// b, seated, stands in a's way; a topological order of that relation, or the pieces a cycle
// leaves over.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

#include "connect/sweep_grid.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

AssemblyOrder topological_order(const std::vector<std::pair<int, int>>& before, const std::vector<double>& height,
                                const std::vector<char>& moves, const std::vector<Subassembly>& subassemblies) {
  AssemblyOrder out;
  const int n = static_cast<int>(height.size());
  out.before = before;
  out.subassemblies = subassemblies;
  // Nodes: a subassembly, or a piece on its own.
  std::vector<int> node(static_cast<std::size_t>(n), -1);
  std::vector<std::vector<int>> members;
  for (const Subassembly& s : subassemblies) {
    for (int p : s.pieces) node[static_cast<std::size_t>(p)] = static_cast<int>(members.size());
    members.push_back(s.pieces);
  }
  for (int i = 0; i < n; ++i)
    if (node[static_cast<std::size_t>(i)] < 0) node[static_cast<std::size_t>(i)] = static_cast<int>(members.size()), members.push_back({i});
  const std::size_t nodes = members.size();
  std::vector<std::vector<int>> after(nodes);  // node -> nodes that must come after it
  std::vector<int> indegree(nodes, 0);
  for (const auto& [i, j] : before) {
    const int a = node[static_cast<std::size_t>(i)], b = node[static_cast<std::size_t>(j)];
    if (a == b) continue;
    after[static_cast<std::size_t>(a)].push_back(b);
    ++indegree[static_cast<std::size_t>(b)];
  }
  std::vector<double> low(nodes, std::numeric_limits<double>::infinity());
  std::vector<char> node_moves(nodes, 1), done(nodes, 0);
  for (std::size_t k = 0; k < nodes; ++k)
    for (int p : members[k]) {
      low[k] = std::min(low[k], height[static_cast<std::size_t>(p)]);
      node_moves[k] = node_moves[k] && moves[static_cast<std::size_t>(p)];
    }
  for (;;) {
    int pick = -1;
    for (std::size_t k = 0; k < nodes; ++k) {
      if (done[k] || indegree[k] != 0 || !node_moves[k]) continue;
      if (pick < 0 || low[k] < low[static_cast<std::size_t>(pick)] - 1e-9) pick = static_cast<int>(k);
    }
    if (pick < 0) break;
    done[static_cast<std::size_t>(pick)] = 1;
    for (int p : members[static_cast<std::size_t>(pick)]) out.order.push_back(p);
    for (int b : after[static_cast<std::size_t>(pick)]) --indegree[static_cast<std::size_t>(b)];
  }
  std::vector<char> placed(static_cast<std::size_t>(n), 0);
  for (int p : out.order) placed[static_cast<std::size_t>(p)] = 1;
  for (int i = 0; i < n; ++i)
    if (!placed[static_cast<std::size_t>(i)]) out.unplaced.push_back(i);
  // What is left is still ordered but for its cycles: one cycle stalls every piece that must
  // follow it (the squirrel at 600 mm: 40 of 47 pieces left over by 4 cycles holding 21), so the
  // left-over nodes are grouped into strongly connected components (Tarjan, iteratively) and
  // the components taken in a topological order of their own, lowest first. A node that cannot
  // move (a piece with no direction free of the frame) is in no step: no sweep checks it.
  std::vector<int> comp(nodes, -1), index(nodes, -1), lowlink(nodes, 0);
  std::vector<char> on_stack(nodes, 0);
  std::vector<int> stack;
  int counter = 0, components = 0;
  for (std::size_t root = 0; root < nodes; ++root) {
    if (done[root] || !node_moves[root] || index[root] >= 0) continue;
    std::vector<std::pair<int, std::size_t>> call{{static_cast<int>(root), 0}};  // (node, next edge)
    index[root] = lowlink[root] = counter++;
    stack.push_back(static_cast<int>(root)), on_stack[root] = 1;
    while (!call.empty()) {
      auto& [v, e] = call.back();
      const auto uv = static_cast<std::size_t>(v);
      if (e < after[uv].size()) {
        const auto w = static_cast<std::size_t>(after[uv][e++]);
        if (done[w] || !node_moves[w]) continue;
        if (index[w] < 0) {
          index[w] = lowlink[w] = counter++;
          stack.push_back(static_cast<int>(w)), on_stack[w] = 1;
          call.emplace_back(static_cast<int>(w), 0);
        } else if (on_stack[w]) {
          lowlink[uv] = std::min(lowlink[uv], index[w]);
        }
        continue;
      }
      if (lowlink[uv] == index[uv]) {
        for (;;) {
          const int w = stack.back();
          stack.pop_back(), on_stack[static_cast<std::size_t>(w)] = 0;
          comp[static_cast<std::size_t>(w)] = components;
          if (w == v) break;
        }
        ++components;
      }
      const int finished = v;
      call.pop_back();
      if (!call.empty()) {
        const auto up = static_cast<std::size_t>(call.back().first);
        lowlink[up] = std::min(lowlink[up], lowlink[static_cast<std::size_t>(finished)]);
      }
    }
  }
  std::vector<std::vector<int>> comp_nodes(static_cast<std::size_t>(components));
  for (std::size_t k = 0; k < nodes; ++k)
    if (comp[k] >= 0) comp_nodes[static_cast<std::size_t>(comp[k])].push_back(static_cast<int>(k));
  std::vector<int> comp_in(static_cast<std::size_t>(components), 0);
  std::vector<double> comp_low(static_cast<std::size_t>(components), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < nodes; ++k) {
    if (comp[k] < 0) continue;
    comp_low[static_cast<std::size_t>(comp[k])] = std::min(comp_low[static_cast<std::size_t>(comp[k])], low[k]);
    for (int b : after[k])
      if (comp[static_cast<std::size_t>(b)] >= 0 && comp[static_cast<std::size_t>(b)] != comp[k]) ++comp_in[static_cast<std::size_t>(comp[static_cast<std::size_t>(b)])];
  }
  std::vector<char> comp_done(static_cast<std::size_t>(components), 0);
  for (int taken = 0; taken < components; ++taken) {
    int pick = -1;
    for (int c = 0; c < components; ++c) {
      const auto uc = static_cast<std::size_t>(c);
      if (comp_done[uc] || comp_in[uc] != 0) continue;
      if (pick < 0 || comp_low[uc] < comp_low[static_cast<std::size_t>(pick)] - 1e-9) pick = c;
    }
    if (pick < 0) break;  // cannot happen: the components of a graph form no cycle
    comp_done[static_cast<std::size_t>(pick)] = 1;
    std::vector<int> ns = comp_nodes[static_cast<std::size_t>(pick)];
    std::sort(ns.begin(), ns.end(), [&](int a, int b) { return low[static_cast<std::size_t>(a)] != low[static_cast<std::size_t>(b)] ? low[static_cast<std::size_t>(a)] < low[static_cast<std::size_t>(b)] : a < b; });
    std::vector<int> step;
    for (int k : ns) {
      for (int p : members[static_cast<std::size_t>(k)]) step.push_back(p);
      for (int b : after[static_cast<std::size_t>(k)])
        if (comp[static_cast<std::size_t>(b)] >= 0 && comp[static_cast<std::size_t>(b)] != pick) --comp_in[static_cast<std::size_t>(comp[static_cast<std::size_t>(b)])];
    }
    out.unplaced_steps.push_back(std::move(step));
  }
  std::string blocked, still;
  int n_blocked = 0, n_still = 0;
  for (int i : out.unplaced) {
    const bool m = node_moves[static_cast<std::size_t>(node[static_cast<std::size_t>(i)])];
    (m ? blocked : still) += fmt::format(" {}", i);
    ++(m ? n_blocked : n_still);
  }
  if (n_blocked > 0) out.problems.push_back(fmt::format("{} piece(s) block each other in a cycle or follow such pieces (piece indices:{})", n_blocked, blocked));
  if (n_still > 0) out.problems.push_back(fmt::format("{} piece(s) have no direction to come in along (piece indices:{})", n_still, still));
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
