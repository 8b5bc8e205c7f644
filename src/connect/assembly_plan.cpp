// plan_assembly (connect.hpp): pegs, fusion and order, with directions changed where the order
// cannot place a piece.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>

#include "connect/fuse_cache.hpp"
#include "connect/sweep_cache.hpp"
#include "connect/sweep_grid.hpp"
#include "zomefab/boolean.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A piece and its pegs as one solid. The piece is named by its content (mesh_content_name):
// the union is looked up in `cache` first.
struct FuseInput {
  const Frame& frame;
  const PegShapeOptions& shape;
  FuseCache& cache;
};
Result<TriangleMesh> fuse(const FuseInput& in, const TriangleMesh& piece, std::uint64_t name, const PieceConnectors& pc) {
  if (pc.pegs.empty()) return piece;
  if (auto hit = in.cache.find(name, pc.pegs)) return std::move(*hit);
  std::vector<TriangleMesh> parts{piece};
  for (TriangleMesh& m : peg_solids(in.frame, pc, in.shape)) parts.push_back(std::move(m));
  auto fused = mesh_union(parts);
  in.cache.store(name, pc.pegs, fused);
  return fused;
}

// Fused, and one solid: a peg whose boss missed the shell (the rays that placed it run along the
// corners' lines; the shell can curve away between them) is dropped from the piece. A piece left
// with none is glued (PegPlanner::glue_only).
Result<TriangleMesh> fuse_whole(const FuseInput& in, const PegPlanner& planner, int index, const TriangleMesh& piece, std::uint64_t name,
                                PieceConnectors& pc) {
  auto f = fuse(in, piece, name, pc);
  if (f && analyze_mesh(*f).components == 1) return f;
  // One peg at a time: those that join the piece, and whose union CGAL can make (it refuses
  // where the piece's own triangles cross, which adaptive meshing leaves; cut_pieces.hpp).
  std::vector<Peg> kept;
  for (const Peg& g : pc.pegs) {
    PieceConnectors one = pc;
    one.pegs = {g};
    auto t = fuse(in, piece, name, one);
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
  auto again = fuse(in, piece, name, pc);
  if (again) return again;
  // Each peg alone fused, all together not: keep the first.
  pc.pegs.resize(1);
  pc.problem = "one peg only: the others " + why;
  return fuse(in, piece, name, pc);
}

// A mesh with what the sweep tests need of it, named by its content: the same triangles give
// the same name, so a test is run once however often a piece goes back to a solid it had.
// A bare piece is the caller's mesh, which outlives the search (kBorrow); a solid is copied,
// since the search replaces the plan's solids as it keeps changes.
struct Swept {
  std::optional<TriangleMesh> copy;
  const TriangleMesh* mesh = nullptr;
  Eigen::AlignedBox3d box;
  std::unique_ptr<SurfaceRaycaster> rays;
  int stride = 1;  // for sampled tests
  std::uint64_t name = 0;
  enum Hold { kCopy, kBorrow };
  Swept(const Swept&) = delete;  // `mesh` may point into `copy`
  Swept& operator=(const Swept&) = delete;
  // `content` is m's mesh_content_name.
  Swept(const TriangleMesh& m, std::uint64_t content, int samples, Hold hold = kCopy) : rays(std::make_unique<SurfaceRaycaster>(m)), name(content) {
    if (hold == kCopy) copy = m;
    mesh = copy ? &*copy : &m;
    for (const auto& v : m.vertices) box.extend(v);
    stride = std::max<int>(1, static_cast<int>(m.vertices.size()) / std::max(1, samples));
  }
};

// The blocking relation of the order, kept as pieces change: a test is (moving piece, its
// direction hole, still piece), exact (the piece with its pegs, every vertex) or sampled (the
// bare piece, about `samples` vertices: a screen for directions not yet chosen). Results are
// cached by the two solids' contents (sweep_cache.hpp, shared by the build's searches), so a
// change undone (or a piece glued bare, whose solid is the bare piece's), or a piece that comes
// out of a later cut as it was, finds its tests done; a change costs a new ray tree only for a
// solid not seen as a piece's current one.
class Blocking {
 public:
  Blocking(const std::vector<TriangleMesh>& bare, const std::vector<TriangleMesh>& solids, const Frame& frame, int samples,
           SweepTestCache& cache)
      : frame_(frame), samples_(samples), bare_(bare.size()), solid_(solids.size()), cache_(cache) {
    for (int d = 0; d < kHoleCount; ++d) holes_[static_cast<std::size_t>(d)] = push_direction(frame, d);
    tbb::parallel_for(std::size_t{0}, bare.size(), [&](std::size_t i) {
      bare_[i] = std::make_shared<const Swept>(bare[i], mesh_content_name(bare[i]), samples, Swept::kBorrow);
      const std::uint64_t name = mesh_content_name(solids[i]);
      solid_[i] = bare_[i]->name == name ? bare_[i] : std::make_shared<const Swept>(solids[i], name, samples);
    });
  }
  // What solid_changed replaced, for restore.
  struct Entries {
    std::shared_ptr<const Swept> old;
  };
  Entries solid_changed(int p, const TriangleMesh& m) {
    const auto up = static_cast<std::size_t>(p);
    Entries out{solid_[up]};
    const std::uint64_t name = mesh_content_name(m);
    if (name == solid_[up]->name) return out;
    solid_[up] = name == bare_[up]->name ? bare_[up] : std::make_shared<const Swept>(m, name, samples_);
    return out;
  }
  // Undoes solid_changed(p, ...): p's old solid back.
  void restore(int p, Entries kept) { solid_[static_cast<std::size_t>(p)] = std::move(kept.old); }
  // The searches ask for a hole's direction in every box test (n^2 per order at 2 m): kept.
  Eigen::Vector3d dir(int d) const { return d >= 0 && d < kHoleCount ? holes_[static_cast<std::size_t>(d)] : push_direction(frame_, d); }
  // Whether i's box (bare, or with its pegs) swept along hole d meets j's (with its pegs).
  bool meet(int i, int d, int j, bool exact = false) const {
    return swept_boxes_meet((exact ? solid_ : bare_)[static_cast<std::size_t>(i)]->box, dir(d), solid_[static_cast<std::size_t>(j)]->box);
  }
  // Runs the uncached tests among `tests` (i, d, j) in parallel.
  void run(const std::vector<std::tuple<int, int, int>>& tests, bool exact) {
    std::vector<SweepTestKey> todo;
    std::vector<std::pair<const Swept*, const Swept*>> meshes;
    for (const auto& t : tests) {
      const SweepTestKey k = key(t, exact);
      if (cache_.find(k)) continue;
      todo.push_back(k);
      meshes.emplace_back(mover(std::get<0>(t), exact), solid_[static_cast<std::size_t>(std::get<2>(t))].get());
    }
    std::vector<char> hit(todo.size(), 0);
    tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t k) {
      const Swept& m = *meshes[k].first;
      const Swept& s = *meshes[k].second;
      hit[k] = sweep_blocked(*m.mesh, m.box, *m.rays, dir(todo[k].dir), *s.mesh, s.box, *s.rays, exact ? 1 : std::max(m.stride, s.stride), true).rays > 0;
    });
    for (std::size_t k = 0; k < todo.size(); ++k) cache_.store(todo[k], hit[k] != 0);
    tests_ += todo.size();
  }
  // After run() on the same test (value() throws when that was not done: a bug, not an input).
  bool blocked(int i, int d, int j, bool exact) const { return cache_.find(key({i, d, j}, exact)).value(); }
  // The exact relation for the directions in `pcs` and its order (the subassemblies' pieces
  // going on together).
  // `rank` (when given) orders the pieces free to go instead of their height along `up`.
  AssemblyOrder order(const std::vector<PieceConnectors>& pcs, const Eigen::Vector3d& up, const std::vector<int>& rank,
                      const std::vector<Subassembly>& subassemblies = {}) {
    const int n = static_cast<int>(pcs.size());
    std::vector<char> moves(static_cast<std::size_t>(n));
    std::vector<double> height(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      moves[static_cast<std::size_t>(i)] = pcs[static_cast<std::size_t>(i)].direction_index >= 0;
      height[static_cast<std::size_t>(i)] = static_cast<std::size_t>(i) < rank.size() ? rank[static_cast<std::size_t>(i)]
                                                                                      : solid_[static_cast<std::size_t>(i)]->box.center().dot(up);
    }
    std::vector<std::tuple<int, int, int>> tests;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (i == j || !moves[static_cast<std::size_t>(i)] || !moves[static_cast<std::size_t>(j)]) continue;
        const int d = pcs[static_cast<std::size_t>(i)].direction_index;
        if (swept_boxes_meet(solid_[static_cast<std::size_t>(i)]->box, dir(d), solid_[static_cast<std::size_t>(j)]->box)) tests.emplace_back(i, d, j);
      }
    run(tests, true);
    std::vector<std::pair<int, int>> before;
    for (const auto& [i, d, j] : tests)
      if (blocked(i, d, j, true)) before.emplace_back(i, j);
    return topological_order(before, height, moves, subassemblies);
  }
  std::size_t tests() const { return tests_; }

 private:
  const Swept* mover(int i, bool exact) const { return (exact ? solid_ : bare_)[static_cast<std::size_t>(i)].get(); }
  // The moving solid is the bare piece when sampled.
  SweepTestKey key(const std::tuple<int, int, int>& t, bool exact) const {
    return {mover(std::get<0>(t), exact)->name, solid_[static_cast<std::size_t>(std::get<2>(t))]->name, std::get<1>(t), exact};
  }
  const Frame& frame_;
  std::array<Eigen::Vector3d, kHoleCount> holes_;
  int samples_;
  std::vector<std::shared_ptr<const Swept>> bare_, solid_;
  SweepTestCache& cache_;
  std::size_t tests_ = 0;
};

// `pc` coming in along direction d (push_direction) instead (its pegs, if any, are the caller's
// to choose anew).
PieceConnectors coming_along(PieceConnectors pc, const Frame& frame, int d) {
  pc.direction_index = d;
  pc.direction = push_direction(frame, d);
  return pc;
}
constexpr const char* kPegsDropped = "pegs dropped: with them it had no place in the assembly order";

// The direction (a hole index) along which `piece` slides onto the pieces `base` off the frame:
// among the 62, the nearest to `along` first (sampled screen, then exact sweeps); -1 when none.
int join_direction(Blocking& blocking, int piece, const std::vector<int>& base, const Eigen::Vector3d& along) {
  std::vector<std::pair<double, int>> dirs;
  for (int e = 0; e < kHoleCount; ++e) dirs.emplace_back(-blocking.dir(e).dot(along), e);
  std::sort(dirs.begin(), dirs.end());
  std::vector<std::tuple<int, int, int>> screen;
  for (const auto& [key, e] : dirs)
    for (int b : base) screen.emplace_back(piece, e, b);
  blocking.run(screen, false);
  for (const auto& [key, e] : dirs) {
    bool free = true;
    for (int b : base) free = free && !blocking.blocked(piece, e, b, false);
    if (!free) continue;
    std::vector<std::tuple<int, int, int>> exact;
    for (int b : base) exact.emplace_back(piece, e, b);
    blocking.run(exact, true);
    for (int b : base) free = free && !blocking.blocked(piece, e, b, true);
    if (free) return e;
  }
  return -1;
}

// Blocking pairs among the unplaced pieces: fewer is nearer to an order.
// Pairs within a subassembly do not count: its pieces go on together.
int unplaced_pairs(const AssemblyOrder& o) {
  const std::set<int> u(o.unplaced.begin(), o.unplaced.end());
  std::map<int, int> sub;
  for (std::size_t k = 0; k < o.subassemblies.size(); ++k)
    for (int p : o.subassemblies[k].pieces) sub[p] = static_cast<int>(k);
  const auto together = [&](int a, int b) { return sub.count(a) && sub.count(b) && sub[a] == sub[b]; };
  int k = 0;
  for (const auto& [a, b] : o.before) k += u.count(a) && u.count(b) && !together(a, b);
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
  FuseCache cache;
  SweepTestCache sweeps;
  return plan_assembly(frame, pieces, up, o, max_direction_changes, progress, preferred_direction, rank, cache, sweeps);
}

Result<AssemblyPlan> plan_assembly(const Frame& frame, const std::vector<TriangleMesh>& pieces, const Eigen::Vector3d& up,
                                   const ConnectOptions& o, int max_direction_changes,
                                   const std::function<void(std::string_view, double)>& progress,
                                   const std::vector<int>& preferred_direction, const std::vector<int>& rank, FuseCache& cache,
                                   SweepTestCache& sweeps) {
  if (o.max_pegs_per_piece < 1) return make_error(ErrorCode::kInvalidArgument, "at least one peg per piece is needed");
  if (!(o.max_length_mm > 0)) return make_error(ErrorCode::kInvalidArgument, "the longest peg must be a positive length");
  AssemblyPlan plan;
  const int n = static_cast<int>(pieces.size());
  auto t = Clock::now();
  const PegPlanner planner(frame, pieces, o);
  plan.connectors = planner.place_all();
  for (int i = 0; i < n && static_cast<std::size_t>(i) < preferred_direction.size(); ++i) {
    const int d = preferred_direction[static_cast<std::size_t>(i)];
    if (d < 0 || d == plan.connectors[static_cast<std::size_t>(i)].direction_index) continue;
    if (auto pc = planner.repick(i, d, plan.connectors)) plan.connectors[static_cast<std::size_t>(i)] = std::move(*pc);
  }
  plan.seconds_place = since(t);

  t = Clock::now();
  const FuseInput fusing{frame, o.shape, cache};
  std::vector<std::uint64_t> names(pieces.size());
  tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) { names[i] = mesh_content_name(pieces[i]); });
  plan.solids.resize(pieces.size());
  std::vector<std::optional<Error>> errors(pieces.size());
  std::vector<double> seconds(pieces.size(), 0);
  std::atomic<int> done{0};
  tbb::parallel_for(0, n, [&](int i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto start = Clock::now();
    auto f = fuse_whole(fusing, planner, i, pieces[ui], names[ui], plan.connectors[ui]);
    if (f)
      plan.solids[ui] = std::move(*f);
    else
      errors[ui] = f.error();
    seconds[ui] = since(start);
    if (progress) progress("pegs", static_cast<double>(++done) / n);
  });
  for (int i = 0; i < n; ++i)
    if (errors[static_cast<std::size_t>(i)])
      return make_error(ErrorCode::kInternal, fmt::format("piece {}: its pegs could not be fused with it: {}", i + 1,
                                                             errors[static_cast<std::size_t>(i)]->message));
  plan.seconds_fuse = since(t);
  for (double s : seconds) plan.fuse_max_piece_seconds = std::max(plan.fuse_max_piece_seconds, s);

  t = Clock::now();
  Blocking blocking(pieces, plan.solids, frame, o.sweep_samples, sweeps);
  plan.order = blocking.order(plan.connectors, up, rank);
  std::set<std::pair<int, int>> tried;
  std::set<std::tuple<int, int, int>> tried_pairs;
  std::set<std::pair<std::vector<int>, int>> tried_glue;

  // A subassembly of more pieces than this is hard to hold while gluing, and to push on.
  constexpr std::size_t kMaxSubassemblyPieces = 4;
  // Each round tries at most this many changes (an exact order each) before it gives up.
  constexpr int kTrialsPerRound = 8;
  while (!plan.order.complete() && plan.direction_changes < max_direction_changes) {
    if (progress) progress("order", static_cast<double>(plan.order.order.size()) / n);
    const std::vector<int> unplaced = plan.order.unplaced;
    std::vector<char> is_unplaced(static_cast<std::size_t>(n), 0);
    for (int p : unplaced) is_unplaced[static_cast<std::size_t>(p)] = 1;
    const auto both_unplaced = [&](int a, int b) { return is_unplaced[static_cast<std::size_t>(a)] && is_unplaced[static_cast<std::size_t>(b)]; };
    const std::vector<std::pair<int, int>> before_now = plan.order.before;
    std::vector<int> sub_of(static_cast<std::size_t>(n), -1);  // the subassembly a piece is in
    for (std::size_t k = 0; k < plan.order.subassemblies.size(); ++k)
      for (int p : plan.order.subassemblies[k].pieces) sub_of[static_cast<std::size_t>(p)] = static_cast<int>(k);
    const auto single = [&](int p) { return sub_of[static_cast<std::size_t>(p)] < 0; };
    // The unplaced pieces now in each one's way (exact).
    std::map<int, int> now;
    for (const auto& [a, b] : plan.order.before)
      if (both_unplaced(a, b)) ++now[a];
    // Candidate changes, screened with sampled sweeps of the bare piece.
    struct Candidate {
      int piece, dir, blockers;
    };
    std::vector<std::tuple<int, int, int>> tests;
    struct Change {
      int piece, dir;
      std::size_t first, end;  // its tests
    };
    std::vector<Change> changes;
    for (int p : unplaced) {
      if (!single(p)) continue;  // a subassembly's pieces keep their common direction
      const PieceConnectors& pc = plan.connectors[static_cast<std::size_t>(p)];
      for (int d : pc.alternatives) {
        if (d == pc.direction_index || tried.count({p, d})) continue;
        const std::size_t first = tests.size();
        for (int q : unplaced)
          if (q != p && plan.connectors[static_cast<std::size_t>(q)].direction_index >= 0 && blocking.meet(p, d, q)) tests.emplace_back(p, d, q);
        changes.push_back({p, d, first, tests.size()});
      }
    }
    blocking.run(tests, false);
    std::vector<Candidate> cands;
    for (const Change& c : changes) {
      int blockers = 0;
      for (std::size_t k = c.first; k < c.end; ++k) blockers += blocking.blocked(c.piece, c.dir, std::get<2>(tests[k]), false);
      // As many in its way as now can still break a cycle (another piece in the way instead of
      // the one on the cycle): the exact order decides.
      if (blockers <= now[c.piece]) cands.push_back({c.piece, c.dir, blockers - now[c.piece]});
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.blockers < b.blockers; });
    if (std::getenv("ZOMEFAB_DEBUG_ORDER")) {
      std::string text;
      for (int p : unplaced)
        text += fmt::format(" {}(dir {}, {} alternatives, {} in its way)", p, plan.connectors[static_cast<std::size_t>(p)].direction_index,
                            plan.connectors[static_cast<std::size_t>(p)].alternatives.size(), now[p]);
      fmt::print(stderr, "order: {} placed; unplaced:{}; {} candidates\n", plan.order.order.size(), text, cands.size());
      for (const auto& [a, b] : plan.order.before)
        if (std::count(unplaced.begin(), unplaced.end(), a) && std::count(unplaced.begin(), unplaced.end(), b)) {
          const SweepHit h = sweep_blocked(plan.solids[static_cast<std::size_t>(a)], plan.connectors[static_cast<std::size_t>(a)].direction,
                                           plan.solids[static_cast<std::size_t>(b)]);
          fmt::print(stderr, "  {} before {}: {} rays, nearest {:.1f} mm, at ({:.1f}, {:.1f}, {:.1f})\n", a, b, h.rays, h.nearest_mm, h.at.x(), h.at.y(), h.at.z());
        }
    }
    // A change: pieces set to new directions together (their pegs chosen anew and fused), kept
    // when the exact order is better, else undone with the sweep tests of the old solids. With
    // `join` (a piece, and the subassembly to glue it to: an index, or -1 with `join_base` the
    // piece it starts one with) the piece is glued on first, along the first direction among the
    // 62 nearest to its common one that passes the pieces it joins.
    // -1: not tried (no pegs that way, or no way to join), 0: tried and undone, 1: kept.
    struct Join {
      int piece = -1, subassembly = -1, base = -1;
    };
    const auto attempt = [&](const std::vector<std::pair<int, int>>& change, const Join& join) {
      std::vector<PieceConnectors> next = plan.connectors;
      std::vector<TriangleMesh> solid(change.size());
      for (std::size_t k = 0; k < change.size(); ++k) {
        const auto [p, d] = change[k];
        const auto up_ = static_cast<std::size_t>(p);
        PieceConnectors pc;
        if (plan.connectors[up_].pegs.empty()) {  // glued: a new direction, nothing to fuse
          pc = coming_along(plan.connectors[up_], frame, d);
          solid[k] = plan.solids[up_];
        } else {
          auto picked = planner.repick(p, d, next);
          if (!picked) return -1;
          pc = std::move(*picked);
          auto f = fuse_whole(fusing, planner, p, pieces[up_], names[up_], pc);
          if (!f || pc.direction_index != d) return -1;
          solid[k] = std::move(*f);
        }
        next[up_] = std::move(pc);
      }
      std::vector<Blocking::Entries> old(change.size());
      for (std::size_t k = 0; k < change.size(); ++k) {
        const auto up_ = static_cast<std::size_t>(change[k].first);
        std::swap(plan.solids[up_], solid[k]);
        old[k] = blocking.solid_changed(change[k].first, plan.solids[up_]);
      }
      const auto undo = [&] {
        for (std::size_t k = change.size(); k-- > 0;) {  // each puts back the solid it replaced
          const auto up_ = static_cast<std::size_t>(change[k].first);
          std::swap(plan.solids[up_], solid[k]);
          blocking.restore(change[k].first, std::move(old[k]));
        }
      };
      std::vector<Subassembly> subs = plan.order.subassemblies;
      if (join.piece >= 0) {
        const std::vector<int> base = join.subassembly >= 0 ? subs[static_cast<std::size_t>(join.subassembly)].pieces : std::vector<int>{join.base};
        const int e = join_direction(blocking, join.piece, base, next[static_cast<std::size_t>(join.piece)].direction);
        if (e < 0) {
          undo();
          return -1;
        }
        if (join.subassembly < 0) subs.push_back({{join.base}, {}});
        Subassembly& s = join.subassembly >= 0 ? subs[static_cast<std::size_t>(join.subassembly)] : subs.back();
        s.pieces.push_back(join.piece);
        s.join_direction.push_back(blocking.dir(e));
      }
      ++plan.direction_trials;
      AssemblyOrder order = blocking.order(next, up, rank, subs);
      if (std::getenv("ZOMEFAB_DEBUG_ORDER")) fmt::print(stderr, "  trial: {} placed, {} pairs among the unplaced\n", order.order.size(), unplaced_pairs(order));
      if (better(order, plan.order)) {
        plan.connectors = std::move(next);
        plan.order = std::move(order);
        ++plan.direction_changes;
        return 1;
      }
      undo();
      return 0;
    };
    bool kept = false;
    int trials = 0;
    // The unions the next candidates need, made side by side into the fuse cache (the union is
    // most of a trial's time, and the trials run one after another): the pegs a candidate gets
    // follow from the connectors as they are until a change is kept, and a kept change ends the
    // loop, so the attempts find these unions and the search goes as it did. Two at a time (the
    // cores); a union made for a candidate never tried stays cached for a later round.
    const auto prefuse = [&](std::size_t from) {
      std::vector<std::size_t> next;
      for (std::size_t k = from; k < cands.size() && next.size() < 2; ++k)
        if (!plan.connectors[static_cast<std::size_t>(cands[k].piece)].pegs.empty()) next.push_back(k);
      if (next.size() < 2) return;  // one alone gains nothing from being made early
      tbb::parallel_for(std::size_t{0}, next.size(), [&](std::size_t j) {
        const Candidate& c = cands[next[j]];
        const auto up_ = static_cast<std::size_t>(c.piece);
        if (auto pc = planner.repick(c.piece, c.dir, plan.connectors)) (void)fuse_whole(fusing, planner, c.piece, pieces[up_], names[up_], *pc);
      });
    };
    for (std::size_t ci = 0; ci < cands.size(); ++ci) {
      const Candidate& c = cands[ci];
      if (trials >= kTrialsPerRound) break;
      if (ci % 2 == 0) prefuse(ci);
      tried.insert({c.piece, c.dir});
      const int r = attempt({{c.piece, c.dir}}, {});
      trials += r >= 0;
      if ((kept = r > 0)) break;
    }
    // The nodes of the order: a subassembly (n + its index) or a piece on its own; pairs of
    // nodes in each other's way among the unplaced.
    const auto node = [&](int p) { return single(p) ? p : n + sub_of[static_cast<std::size_t>(p)]; };
    std::set<std::pair<int, int>> node_before;
    for (const auto& [a, b] : before_now)
      if (node(a) != node(b) && both_unplaced(a, b))
        node_before.insert({node(a), node(b)});
    const auto directions_of = [&](int p) {
      const PieceConnectors& pc = plan.connectors[static_cast<std::size_t>(p)];
      std::vector<int> d = pc.alternatives;
      d.push_back(pc.direction_index);
      return d;
    };
    // Two pieces in each other's way, each along its own direction, may both pass along one
    // direction between them: a change of both at once (one at a time, each is worse).
    for (const auto& [a, b] : before_now) {
      if (kept || trials >= 2 * kTrialsPerRound) break;
      if (a > b || !single(a) || !single(b) || !node_before.count({a, b}) || !node_before.count({b, a})) continue;
      const PieceConnectors &pa = plan.connectors[static_cast<std::size_t>(a)], &pb = plan.connectors[static_cast<std::size_t>(b)];
      const std::vector<int> db = directions_of(b);
      for (int d : directions_of(a)) {
        if (kept || trials >= 2 * kTrialsPerRound) break;
        if (d < 0 || !std::count(db.begin(), db.end(), d) || (d == pa.direction_index && d == pb.direction_index) ||
            !tried_pairs.insert({a, b, d}).second)
          continue;
        // Screened like a single change: along d neither is in the other's way (sampled).
        blocking.run({{a, d, b}, {b, d, a}}, false);
        if (blocking.blocked(a, d, b, false) && blocking.blocked(b, d, a, false)) continue;
        const int r = attempt({{a, d}, {b, d}}, {});
        trials += r >= 0;
        kept = r > 0;
      }
    }
    // Still in each other's way: a piece glued to the other (or to the subassembly it is in)
    // off the frame, the two going on as one along a direction common to all their pegs.
    for (const auto& [x, y] : node_before) {
      if (kept || trials >= 3 * kTrialsPerRound) break;
      if (!node_before.count({y, x}) || (x >= n && y >= n)) continue;
      // The one to glue on: a piece on its own (of two pieces, the higher index, once).
      if (x < n && y < n && x < y) continue;
      const int piece = x < n ? x : y, other = x < n ? y : x;
      const int sub = other >= n ? other - n : -1;
      const std::vector<int> base = sub >= 0 ? plan.order.subassemblies[static_cast<std::size_t>(sub)].pieces : std::vector<int>{other};
      if (base.size() + 1 > kMaxSubassemblyPieces) continue;
      // Directions every piece of the two can take, those most of them already have first.
      std::vector<int> group = base;
      group.push_back(piece);
      std::vector<std::pair<int, int>> common;  // (-pieces already that way, hole)
      for (int d : directions_of(piece)) {
        if (d < 0) continue;
        int have = 0;
        bool all = true;
        for (int p : group) {
          const std::vector<int> ds = directions_of(p);
          all = all && std::count(ds.begin(), ds.end(), d) > 0;
          have += plan.connectors[static_cast<std::size_t>(p)].direction_index == d;
        }
        if (all) common.emplace_back(-have, d);
      }
      std::sort(common.begin(), common.end());
      for (const auto& [minus_have, d] : common) {
        if (kept || trials >= 3 * kTrialsPerRound) break;
        if (!tried_glue.insert({group, d}).second) continue;
        // A subassembly keeps its direction: only the new piece (and, starting one, its base) change.
        if (sub >= 0 && plan.connectors[static_cast<std::size_t>(base.front())].direction_index != d) continue;
        std::vector<std::pair<int, int>> change;
        for (int p : group)
          if (plan.connectors[static_cast<std::size_t>(p)].direction_index != d) change.emplace_back(p, d);
        const int r = attempt(change, {piece, sub, sub >= 0 ? -1 : other});
        if (std::getenv("ZOMEFAB_DEBUG_ORDER")) fmt::print(stderr, "  glue {} to node {} along hole {}: {}\n", piece, other, d, r);
        trials += r >= 0;
        kept = r > 0;
      }
    }
    if (!kept) break;
  }
  // While pieces are without a place, the order is found from the end backwards (disassembly):
  // a piece no other piece still there stands in the way of can go on after all of them. Along
  // its own direction first; else along another of its directions, its pegs chosen anew; else
  // glued instead of pegged, along a direction free of the frame. Taking a piece away only frees
  // the others, so the first that can go is taken; the cheapest kind of change is tried on
  // every piece before a dearer one.
  if (!plan.order.complete()) {
    // Every piece, not only those left over: a piece placed early may stand in a leftover one's
    // way and yet be free to go on after it.
    std::vector<int> rest;  // not yet given a place at the end
    for (int p = 0; p < n; ++p)
      if (plan.connectors[static_cast<std::size_t>(p)].direction_index >= 0) rest.push_back(p);
    std::vector<char> gone(static_cast<std::size_t>(n), 0);
    std::vector<int> sub_of(static_cast<std::size_t>(n), -1);
    for (std::size_t k = 0; k < plan.order.subassemblies.size(); ++k)
      for (int p : plan.order.subassemblies[k].pieces) sub_of[static_cast<std::size_t>(p)] = static_cast<int>(k);
    // The pieces still there but `moving` (a piece, or a subassembly's) that stand in its way
    // along hole d (exact sweeps); it is free to go when there are none.
    const auto blockers = [&](const std::vector<int>& moving, int d) {
      std::vector<std::tuple<int, int, int>> tests;
      for (int p : moving)
        for (int q = 0; q < n; ++q)
          if (!gone[static_cast<std::size_t>(q)] && !std::count(moving.begin(), moving.end(), q) &&
              plan.connectors[static_cast<std::size_t>(q)].direction_index >= 0 && blocking.meet(p, d, q, true))
            tests.emplace_back(p, d, q);
      blocking.run(tests, true);
      std::vector<int> by;
      for (const auto& [p, dd, q] : tests)
        if (blocking.blocked(p, dd, q, true)) by.push_back(q);
      return by;
    };
    const auto free_along = [&](const std::vector<int>& moving, int d) { return blockers(moving, d).empty(); };
    // Step 1 below asks every piece left whether it can go as it is, once for each piece taken:
    // n^2 box tests each time (spot at 2 m, 2,455 pieces: 20 minutes). While no solid,
    // direction or subassembly changes (steps 2-4 run only when step 1 took none), the pieces in
    // a piece's way only leave: its blockers are found once and then checked against `gone`.
    struct Waiting {
      int epoch = -1, dir = -1;
      std::vector<int> by;
    };
    std::vector<Waiting> waiting(static_cast<std::size_t>(n));
    int epoch = 0;
    const auto members = [&](int p) {
      return sub_of[static_cast<std::size_t>(p)] < 0 ? std::vector<int>{p} : plan.order.subassemblies[static_cast<std::size_t>(sub_of[static_cast<std::size_t>(p)])].pieces;
    };
    const auto take = [&](int p) {
      for (int m : members(p)) {
        gone[static_cast<std::size_t>(m)] = 1;
        rest.erase(std::remove(rest.begin(), rest.end(), m), rest.end());
      }
    };
    // Sets p's connectors (and solid) when they let it pass; else leaves it as it was.
    const auto change_to = [&](int p, PieceConnectors pc, TriangleMesh solid) {
      const auto up_ = static_cast<std::size_t>(p);
      std::swap(plan.solids[up_], solid);
      Blocking::Entries old = blocking.solid_changed(p, plan.solids[up_]);
      if (free_along({p}, pc.direction_index)) {
        plan.connectors[up_] = std::move(pc);
        ++plan.direction_changes;
        return true;
      }
      std::swap(plan.solids[up_], solid);
      blocking.restore(p, std::move(old));
      return false;
    };
    // Each piece's directions free of the frame when glued (PegPlanner::glue_only sweeps all 62),
    // found once.
    std::map<int, PieceConnectors> glued_cache;
    const auto glued = [&](int p) -> const PieceConnectors& {
      auto it = glued_cache.find(p);
      if (it == glued_cache.end()) it = glued_cache.emplace(p, planner.glue_only(p)).first;
      return it->second;
    };
    while (!rest.empty()) {
      if (progress) progress("order", static_cast<double>(n - static_cast<int>(rest.size())) / n);
      bool took = false;
      // 1. As it is.
      for (int p : rest) {
        const int d = plan.connectors[static_cast<std::size_t>(p)].direction_index;
        if (d < 0) continue;
        Waiting& w = waiting[static_cast<std::size_t>(p)];
        if (w.epoch != epoch || w.dir != d) w = {epoch, d, blockers(members(p), d)};
        if (std::all_of(w.by.begin(), w.by.end(), [&](int q) { return gone[static_cast<std::size_t>(q)] != 0; })) {
          take(p), took = true;
          break;
        }
      }
      if (!took) ++epoch;  // steps 2-4 may change solids, directions and subassemblies
      // 2. Another direction, pegs chosen anew (a glued piece: another direction).
      for (std::size_t k = 0; !took && k < rest.size(); ++k) {
        const int p = rest[k];
        const auto up_ = static_cast<std::size_t>(p);
        if (sub_of[up_] >= 0) continue;
        for (int d : plan.connectors[up_].alternatives) {
          if (d == plan.connectors[up_].direction_index) continue;
          if (plan.connectors[up_].pegs.empty()) {
            if (free_along({p}, d)) {
              plan.connectors[up_] = coming_along(plan.connectors[up_], frame, d), ++plan.direction_changes;
              take(p), took = true;
              break;
            }
            continue;
          }
          // Screened on the bare piece first (sampled): a change that cannot pass is not fused.
          std::vector<std::tuple<int, int, int>> screen;
          for (int q = 0; q < n; ++q)
            if (q != p && !gone[static_cast<std::size_t>(q)] && plan.connectors[static_cast<std::size_t>(q)].direction_index >= 0 && blocking.meet(p, d, q))
              screen.emplace_back(p, d, q);
          blocking.run(screen, false);
          if (std::any_of(screen.begin(), screen.end(), [&](const auto& t) { return blocking.blocked(std::get<0>(t), std::get<1>(t), std::get<2>(t), false); }))
            continue;
          auto picked = planner.repick(p, d, plan.connectors);
          if (!picked) continue;
          PieceConnectors pc = std::move(*picked);
          auto f = fuse_whole(fusing, planner, p, pieces[up_], names[up_], pc);
          if (!f || pc.direction_index != d) continue;
          ++plan.direction_trials;
          if (change_to(p, std::move(pc), std::move(*f))) {
            take(p), took = true;
            break;
          }
        }
      }
      // 3. Glued instead of pegged.
      for (std::size_t k = 0; !took && k < rest.size(); ++k) {
        const int p = rest[k];
        const auto up_ = static_cast<std::size_t>(p);
        if (sub_of[up_] >= 0 || plan.connectors[up_].pegs.empty()) continue;
        const PieceConnectors& base = glued(p);
        for (int d : base.alternatives) {
          PieceConnectors pc = coming_along(base, frame, d);
          pc.problem = kPegsDropped;
          ++plan.direction_trials;
          if (change_to(p, std::move(pc), pieces[up_])) {
            ++plan.pegs_dropped;
            take(p), took = true;
            break;
          }
        }
      }
      // 4. Glued, without pegs, onto another piece off the frame (a subassembly): the two go on
      // along the other's direction when that passes every piece still there. For a piece every
      // direction of which runs into one neighbour (a notch in it).
      for (std::size_t k = 0; !took && k < rest.size(); ++k) {
        const int p = rest[k];
        const auto up_ = static_cast<std::size_t>(p);
        if (sub_of[up_] >= 0) continue;
        for (int q : rest) {
          const auto uq = static_cast<std::size_t>(q);
          if (q == p || sub_of[uq] >= 0 || plan.connectors[uq].direction_index < 0) continue;
          const int d = plan.connectors[uq].direction_index;
          // p goes on with q, along q's direction: that must take p past the frame too.
          const std::vector<int>& passes = glued(p).alternatives;
          if (std::find(passes.begin(), passes.end(), d) == passes.end()) continue;
          PieceConnectors pc = coming_along(glued(p), frame, d);
          pc.problem = plan.connectors[up_].pegs.empty() ? plan.connectors[up_].problem : kPegsDropped;
          TriangleMesh solid = pieces[up_];
          std::swap(plan.solids[up_], solid);
          Blocking::Entries old = blocking.solid_changed(p, plan.solids[up_]);
          ++plan.direction_trials;
          const int e = free_along({q, p}, d) ? join_direction(blocking, p, {q}, pc.direction) : -1;
          if (e >= 0) {
            if (!plan.connectors[up_].pegs.empty()) ++plan.pegs_dropped;
            plan.connectors[up_] = std::move(pc);
            ++plan.direction_changes;
            plan.order.subassemblies.push_back({{q, p}, {blocking.dir(e)}});
            sub_of[up_] = sub_of[uq] = static_cast<int>(plan.order.subassemblies.size()) - 1;
            take(q), took = true;
            break;
          }
          std::swap(plan.solids[up_], solid);
          blocking.restore(p, std::move(old));
        }
      }
      // Stuck: a piece one neighbour stands in the way of along every direction free of the
      // frame is interlocked with it (a notch; no order, gluing or direction can part them: the
      // partition must). Reported for the caller to join the two.
      if (!took)
        for (int p : rest) {
          std::vector<int> always;  // in p's way along every direction so far
          bool first = true;
          for (int d : glued(p).alternatives) {
            std::vector<std::tuple<int, int, int>> tests;
            for (int q = 0; q < n; ++q)
              if (q != p && !gone[static_cast<std::size_t>(q)] && blocking.meet(p, d, q)) tests.emplace_back(p, d, q);
            blocking.run(tests, false);
            std::vector<int> by;
            for (const auto& [a, dd, q] : tests)
              if (blocking.blocked(a, dd, q, false)) by.push_back(q);
            if (first) always = by, first = false;
            std::vector<int> both;
            std::set_intersection(always.begin(), always.end(), by.begin(), by.end(), std::back_inserter(both));
            always = both;
            if (always.empty()) break;
          }
          if (std::getenv("ZOMEFAB_DEBUG_ORDER")) fmt::print(stderr, "order: piece {} stuck, {} piece(s) in its way along every direction\n", p, always.size());
          if (always.size() == 1) plan.interlocked.emplace_back(p, always.front());
        }
      if (!took) break;  // what is left is reported
    }
    // The relation and order for the directions now: the pieces taken form no cycle.
    plan.order = blocking.order(plan.connectors, up, rank, plan.order.subassemblies);
  }
  plan.sweep_tests = blocking.tests();
  plan.seconds_order = since(t);
  return plan;
}

}  // namespace zomefab
