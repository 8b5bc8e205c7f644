// plan_assembly (connect.hpp): pegs, fusion and order, with directions changed where the order
// cannot place a piece.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <tuple>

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
// corners' lines; the shell can curve away between them) is dropped from the piece. A piece left
// with none is glued (PegPlanner::glue_only).
Result<TriangleMesh> fuse_whole(const Frame& frame, const PegPlanner& planner, int index, const TriangleMesh& piece, PieceConnectors& pc,
                                const PegShapeOptions& shape) {
  auto f = fuse(frame, piece, pc, shape);
  if (f && analyze_mesh(*f).components == 1) return f;
  // One peg at a time: those that join the piece, and whose union CGAL can make (it refuses
  // where the piece's own triangles cross, which adaptive meshing leaves; cut_pieces.hpp).
  std::vector<Peg> kept;
  for (const Peg& g : pc.pegs) {
    PieceConnectors one = pc;
    one.pegs = {g};
    auto t = fuse(frame, piece, one, shape);
    if (t && analyze_mesh(*t).components == 1) kept.push_back(g);
  }
  pc.pegs = kept;
  const std::string why = f ? "did not join the shell" : "could not be fused (" + f.error().message + ")";
  if (pc.pegs.empty()) {
    pc = planner.glue_only(index);
    pc.problem = "no peg fits: the pegs found " + why;
    return piece;
  }
  if (pc.pegs.size() < 2 && pc.problem.empty()) pc.problem = "one peg only: the others " + why;
  auto again = fuse(frame, piece, pc, shape);
  if (again) return again;
  // Each peg alone fused, all together not: keep the first.
  pc.pegs.resize(1);
  pc.problem = "one peg only: the others " + why;
  return fuse(frame, piece, pc, shape);
}

// A mesh with what the sweep tests need of it.
struct Swept {
  const TriangleMesh* mesh = nullptr;
  Eigen::AlignedBox3d box;
  std::unique_ptr<SurfaceRaycaster> rays;
  int stride = 1;  // for sampled tests
  void set(const TriangleMesh& m, int samples) {
    mesh = &m;
    box.setEmpty();
    for (const auto& v : m.vertices) box.extend(v);
    rays = std::make_unique<SurfaceRaycaster>(m);
    stride = std::max<int>(1, static_cast<int>(m.vertices.size()) / std::max(1, samples));
  }
};

// The blocking relation of the order, kept as pieces change: a test is (moving piece, its
// direction hole, still piece), exact (the piece with its pegs, every vertex) or sampled (the
// bare piece, about `samples` vertices: a screen for directions not yet chosen); results are
// cached and a piece's entries dropped when its solid changes.
class Blocking {
 public:
  Blocking(const std::vector<TriangleMesh>& bare, const std::vector<TriangleMesh>& solids, const Frame& frame, int samples)
      : frame_(frame), samples_(samples), bare_(bare.size()), solid_(solids.size()) {
    tbb::parallel_for(std::size_t{0}, bare.size(), [&](std::size_t i) {
      bare_[i].set(bare[i], samples);
      solid_[i].set(solids[i], samples);
    });
  }
  // The tests a piece's solid was in, set aside when it changes (put back if the change is undone).
  struct Entries {
    std::map<std::tuple<int, int, int>, char> exact, sampled;
  };
  Entries solid_changed(int p, const TriangleMesh& m) {
    solid_[static_cast<std::size_t>(p)].set(m, samples_);
    Entries out;
    for (auto it = exact_.begin(); it != exact_.end();)
      if (std::get<0>(it->first) == p || std::get<2>(it->first) == p)
        out.exact.insert(*it), it = exact_.erase(it);
      else
        ++it;
    for (auto it = sampled_.begin(); it != sampled_.end();)
      if (std::get<2>(it->first) == p)
        out.sampled.insert(*it), it = sampled_.erase(it);
      else
        ++it;
    return out;
  }
  // Undoes solid_changed(p, ...): p's old solid and its tests back.
  void restore(int p, const TriangleMesh& m, Entries kept) {
    solid_changed(p, m);
    exact_.merge(kept.exact);
    sampled_.merge(kept.sampled);
  }
  Eigen::Vector3d dir(int d) const { return frame_.transform.direction_to_mm(hole(d).unit); }
  bool meet(int i, int d, int j) const {
    return swept_boxes_meet(bare_[static_cast<std::size_t>(i)].box, dir(d), solid_[static_cast<std::size_t>(j)].box);
  }
  // Runs the uncached tests among `tests` (i, d, j) in parallel.
  void run(const std::vector<std::tuple<int, int, int>>& tests, bool exact) {
    auto& cache = exact ? exact_ : sampled_;
    std::vector<std::tuple<int, int, int>> todo;
    for (const auto& t : tests)
      if (!cache.count(t)) todo.push_back(t);
    std::vector<char> hit(todo.size(), 0);
    tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t k) {
      const auto [i, d, j] = todo[k];
      const Swept& m = exact ? solid_[static_cast<std::size_t>(i)] : bare_[static_cast<std::size_t>(i)];
      const Swept& s = solid_[static_cast<std::size_t>(j)];
      hit[k] = sweep_blocked(*m.mesh, m.box, *m.rays, dir(d), *s.mesh, s.box, *s.rays, exact ? 1 : std::max(m.stride, s.stride)).rays > 0;
    });
    for (std::size_t k = 0; k < todo.size(); ++k) cache[todo[k]] = hit[k];
    tests_ += todo.size();
  }
  bool blocked(int i, int d, int j, bool exact) const { return (exact ? exact_ : sampled_).at({i, d, j}); }
  // The exact relation for the directions in `pcs` and its order.
  // `rank` (when given) orders the pieces free to go instead of their height along `up`.
  AssemblyOrder order(const std::vector<PieceConnectors>& pcs, const Eigen::Vector3d& up, const std::vector<int>& rank) {
    const int n = static_cast<int>(pcs.size());
    std::vector<char> moves(static_cast<std::size_t>(n));
    std::vector<double> height(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      moves[static_cast<std::size_t>(i)] = pcs[static_cast<std::size_t>(i)].direction_hole >= 0;
      height[static_cast<std::size_t>(i)] = static_cast<std::size_t>(i) < rank.size() ? rank[static_cast<std::size_t>(i)]
                                                                                      : solid_[static_cast<std::size_t>(i)].box.center().dot(up);
    }
    std::vector<std::tuple<int, int, int>> tests;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (i == j || !moves[static_cast<std::size_t>(i)] || !moves[static_cast<std::size_t>(j)]) continue;
        const int d = pcs[static_cast<std::size_t>(i)].direction_hole;
        if (swept_boxes_meet(solid_[static_cast<std::size_t>(i)].box, dir(d), solid_[static_cast<std::size_t>(j)].box)) tests.emplace_back(i, d, j);
      }
    run(tests, true);
    std::vector<std::pair<int, int>> before;
    for (const auto& [i, d, j] : tests)
      if (blocked(i, d, j, true)) before.emplace_back(i, j);
    return topological_order(before, height, moves);
  }
  std::size_t tests() const { return tests_; }

 private:
  const Frame& frame_;
  int samples_;
  std::vector<Swept> bare_, solid_;
  std::map<std::tuple<int, int, int>, char> exact_, sampled_;
  std::size_t tests_ = 0;
};

// Blocking pairs among the unplaced pieces: fewer is nearer to an order.
int unplaced_pairs(const AssemblyOrder& o) {
  const std::set<int> u(o.unplaced.begin(), o.unplaced.end());
  int k = 0;
  for (const auto& [a, b] : o.before) k += u.count(a) && u.count(b);
  return k;
}
bool better(const AssemblyOrder& a, const AssemblyOrder& b) {
  if (a.order.size() != b.order.size()) return a.order.size() > b.order.size();
  return unplaced_pairs(a) < unplaced_pairs(b);
}
}  // namespace

Result<AssemblyPlan> plan_assembly(const Frame& frame, const std::vector<TriangleMesh>& pieces, const Eigen::Vector3d& up,
                                   const ConnectOptions& o, int max_direction_changes,
                                   const std::function<void(std::string_view, double)>& progress,
                                   const std::vector<int>& preferred_direction, const std::vector<int>& rank) {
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
    auto f = fuse_whole(frame, planner, i, pieces[ui], plan.connectors[ui], o.shape);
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
  Blocking blocking(pieces, plan.solids, frame, o.sweep_samples);
  plan.order = blocking.order(plan.connectors, up, rank);
  std::set<std::pair<int, int>> tried;
  // Each round tries at most this many changes (an exact order each) before it gives up.
  constexpr int kTrialsPerRound = 8;
  while (!plan.order.complete() && plan.direction_changes < max_direction_changes) {
    if (progress) progress("order", static_cast<double>(plan.order.order.size()) / n);
    const std::vector<int>& unplaced = plan.order.unplaced;
    // The unplaced pieces now in each one's way (exact).
    std::map<int, int> now;
    for (const auto& [a, b] : plan.order.before)
      if (std::count(unplaced.begin(), unplaced.end(), a) && std::count(unplaced.begin(), unplaced.end(), b)) ++now[a];
    // Candidate changes, screened with sampled sweeps of the bare piece.
    struct Candidate {
      int piece, dir, blockers;
    };
    std::vector<std::tuple<int, int, int>> tests;
    for (int p : unplaced) {
      const PieceConnectors& pc = plan.connectors[static_cast<std::size_t>(p)];
      for (int d : pc.alternatives) {
        if (d == pc.direction_hole || tried.count({p, d})) continue;
        for (int q : unplaced)
          if (q != p && plan.connectors[static_cast<std::size_t>(q)].direction_hole >= 0 && blocking.meet(p, d, q)) tests.emplace_back(p, d, q);
      }
    }
    blocking.run(tests, false);
    std::vector<Candidate> cands;
    for (int p : unplaced) {
      const PieceConnectors& pc = plan.connectors[static_cast<std::size_t>(p)];
      for (int d : pc.alternatives) {
        if (d == pc.direction_hole || tried.count({p, d})) continue;
        int blockers = 0;
        for (int q : unplaced)
          if (q != p && plan.connectors[static_cast<std::size_t>(q)].direction_hole >= 0 && blocking.meet(p, d, q) &&
              blocking.blocked(p, d, q, false))
            ++blockers;
        // As many in its way as now can still break a cycle (another piece in the way instead of
        // the one on the cycle): the exact order decides.
        if (blockers <= now[p]) cands.push_back({p, d, blockers - now[p]});
      }
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.blockers < b.blockers; });
    if (std::getenv("ZOMEFAB_DEBUG_ORDER")) {
      std::string text;
      for (int p : unplaced)
        text += fmt::format(" {}(dir {}, {} alternatives, {} in its way)", p, plan.connectors[static_cast<std::size_t>(p)].direction_hole,
                            plan.connectors[static_cast<std::size_t>(p)].alternatives.size(), now[p]);
      fmt::print(stderr, "order: {} placed; unplaced:{}; {} candidates\n", plan.order.order.size(), text, cands.size());
      for (const auto& [a, b] : plan.order.before)
        if (std::count(unplaced.begin(), unplaced.end(), a) && std::count(unplaced.begin(), unplaced.end(), b)) {
          const SweepHit h = sweep_blocked(plan.solids[static_cast<std::size_t>(a)], plan.connectors[static_cast<std::size_t>(a)].direction,
                                           plan.solids[static_cast<std::size_t>(b)]);
          fmt::print(stderr, "  {} before {}: {} rays, at ({:.1f}, {:.1f}, {:.1f})\n", a, b, h.rays, h.at.x(), h.at.y(), h.at.z());
        }
    }
    bool kept = false;
    int trials = 0;
    for (const Candidate& c : cands) {
      if (trials >= kTrialsPerRound) break;
      tried.insert({c.piece, c.dir});
      const auto up_ = static_cast<std::size_t>(c.piece);
      PieceConnectors pc;
      TriangleMesh solid;
      if (plan.connectors[up_].pegs.empty()) {  // glued: a new direction, nothing to fuse
        pc = plan.connectors[up_];
        pc.direction_hole = c.dir;
        pc.direction = frame.transform.direction_to_mm(hole(c.dir).unit);
        solid = plan.solids[up_];
      } else {
        auto picked = planner.repick(c.piece, c.dir, plan.connectors);
        if (!picked) continue;
        pc = std::move(*picked);
        auto f = fuse_whole(frame, planner, c.piece, pieces[up_], pc, o.shape);
        if (!f || pc.direction_hole != c.dir) continue;
        solid = std::move(*f);
      }
      ++trials;
      ++plan.direction_trials;
      std::vector<PieceConnectors> next = plan.connectors;
      next[up_] = pc;
      std::swap(plan.solids[up_], solid);
      Blocking::Entries before = blocking.solid_changed(c.piece, plan.solids[up_]);
      AssemblyOrder order = blocking.order(next, up, rank);
      if (better(order, plan.order)) {
        plan.connectors = std::move(next);
        plan.order = std::move(order);
        ++plan.direction_changes;
        kept = true;
        break;
      }
      std::swap(plan.solids[up_], solid);  // undone, with the tests of the old solid
      blocking.restore(c.piece, plan.solids[up_], std::move(before));
    }
    if (!kept) break;
  }
  plan.sweep_tests = blocking.tests();
  plan.seconds_order = since(t);
  return plan;
}

}  // namespace zomefab
