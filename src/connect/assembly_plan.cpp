// plan_assembly (connect.hpp): pegs, fusion and order, with directions changed where the order
// cannot place a piece.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <set>

#include "connect/sweep_grid.hpp"
#include "zomefab/boolean.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/coverage.hpp"

namespace zomefab {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Result<TriangleMesh> fuse(const Frame& frame, const TriangleMesh& piece, const PieceConnectors& pc, const PegShapeOptions& shape) {
  std::vector<TriangleMesh> parts{piece};
  for (TriangleMesh& m : peg_solids(frame, pc, shape)) parts.push_back(std::move(m));
  if (parts.size() == 1) return piece;
  return mesh_union(parts);
}

// Fused, and one solid: a peg whose boss missed the shell (the rays that placed it run along the
// corners' lines; the shell can curve away between them) is dropped from the piece.
Result<TriangleMesh> fuse_whole(const Frame& frame, const TriangleMesh& piece, PieceConnectors& pc, const PegShapeOptions& shape) {
  auto f = fuse(frame, piece, pc, shape);
  if (!f || analyze_mesh(*f).components == 1) return f;
  std::vector<Peg> kept;
  for (const Peg& g : pc.pegs) {
    PieceConnectors one = pc;
    one.pegs = {g};
    auto t = fuse(frame, piece, one, shape);
    if (t && analyze_mesh(*t).components == 1) kept.push_back(g);
  }
  pc.pegs = kept;
  if (pc.pegs.empty()) pc.problem = "no peg fits: the pegs found did not join the shell", pc.direction = Eigen::Vector3d::Zero(), pc.direction_hole = -1;
  else if (pc.pegs.size() < 2 && pc.problem.empty()) pc.problem = "one peg only: the others did not join the shell";
  return fuse(frame, piece, pc, shape);
}
}  // namespace

Result<AssemblyPlan> plan_assembly(const Frame& frame, const std::vector<TriangleMesh>& pieces, const Eigen::Vector3d& up,
                                   const ConnectOptions& o, int max_direction_changes,
                                   const std::function<void(std::string_view, double)>& progress,
                                   const std::vector<int>& preferred_direction, double order_near_mm) {
  if (o.max_pegs_per_piece < 1) return make_error(ErrorCode::kInvalidArgument, "at least one peg per piece is needed");
  if (!(o.max_length_mm > 0)) return make_error(ErrorCode::kInvalidArgument, "the longest peg must be a positive length");
  AssemblyPlan plan;
  const int n = static_cast<int>(pieces.size());
  auto t = Clock::now();
  const PegPlanner planner(frame, pieces, o);
  plan.connectors = planner.place_all();
  for (int i = 0; i < n && static_cast<std::size_t>(i) < preferred_direction.size(); ++i) {
    const int d = preferred_direction[static_cast<std::size_t>(i)];
    if (d < 0 || d == plan.connectors[static_cast<std::size_t>(i)].direction_hole) continue;
    if (auto pc = planner.repick(i, d, plan.connectors)) plan.connectors[static_cast<std::size_t>(i)] = std::move(*pc);
  }
  plan.seconds_place = since(t);

  t = Clock::now();
  plan.solids.resize(pieces.size());
  std::vector<std::optional<Error>> errors(pieces.size());
  std::vector<double> seconds(pieces.size(), 0);
  std::atomic<int> done{0};
  tbb::parallel_for(0, n, [&](int i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto start = Clock::now();
    auto f = fuse_whole(frame, pieces[ui], plan.connectors[ui], o.shape);
    if (f)
      plan.solids[ui] = std::move(*f);
    else
      errors[ui] = f.error();
    seconds[ui] = since(start);
    if (progress) progress("pegs", static_cast<double>(++done) / n);
  });
  for (int i = 0; i < n; ++i)
    if (errors[static_cast<std::size_t>(i)])
      return make_error(ErrorCode::kInvalidMesh, fmt::format("piece {}: its pegs could not be fused with it: {}", i + 1,
                                                             errors[static_cast<std::size_t>(i)]->message));
  plan.seconds_fuse = since(t);
  for (double s : seconds) plan.fuse_max_piece_seconds = std::max(plan.fuse_max_piece_seconds, s);

  t = Clock::now();
  std::vector<Eigen::Vector3d> dirs;
  for (const PieceConnectors& pc : plan.connectors) dirs.push_back(pc.direction);
  plan.order = assembly_order(plan.solids, dirs, up, order_near_mm);
  // Pieces the order leaves out: give one of them another direction, the one with the fewest
  // pieces in its way among those still unplaced or that need it first.
  std::set<std::pair<int, int>> tried;
  while (!plan.order.complete() && plan.direction_changes < max_direction_changes) {
    const std::set<int> unplaced(plan.order.unplaced.begin(), plan.order.unplaced.end());
    struct Change {
      int piece = -1, dir = -1, blockers = 1 << 30;
      PieceConnectors pc;
    };
    Change best;
    for (int p : plan.order.unplaced) {
      const auto up_ = static_cast<std::size_t>(p);
      // Its blockers now, to beat.
      int now = 0;
      for (const auto& [a, b] : plan.order.before)
        if (a == p && unplaced.count(b)) ++now;
      for (int d : plan.connectors[up_].alternatives) {
        if (d == plan.connectors[up_].direction_hole || tried.count({p, d})) continue;
        const Eigen::Vector3d dir = frame.transform.direction_to_mm(hole(d).unit);
        int blockers = 0;
        for (int q : plan.order.unplaced)
          if (q != p && sweep_blocked(pieces[up_], dir, plan.solids[static_cast<std::size_t>(q)]).rays > 0) ++blockers;
        if (blockers >= now || blockers >= best.blockers) continue;
        auto pc = planner.repick(p, d, plan.connectors);
        if (!pc) continue;
        best = {p, d, blockers, std::move(*pc)};
      }
    }
    if (best.piece < 0) break;
    tried.insert({best.piece, best.dir});
    auto f = fuse_whole(frame, pieces[static_cast<std::size_t>(best.piece)], best.pc, o.shape);
    if (!f || best.pc.pegs.empty()) continue;
    plan.connectors[static_cast<std::size_t>(best.piece)] = std::move(best.pc);
    plan.solids[static_cast<std::size_t>(best.piece)] = std::move(*f);
    dirs[static_cast<std::size_t>(best.piece)] = plan.connectors[static_cast<std::size_t>(best.piece)].direction;
    ++plan.direction_changes;
    plan.order = assembly_order(plan.solids, dirs, up, order_near_mm);
  }
  plan.seconds_order = since(t);
  return plan;
}

}  // namespace zomefab
