// Every piece's insertion direction and pegs (connect.hpp, place_pegs). The paper's authors cast
// rays from the balls along 29 of the 30 blue directions and kept the one hit from the most
// balls; here all 62 holes are tried, and a peg counts only when it fits: it lands squarely on
// this piece's inner surface with room for its boss, stays clear of the frame and of other
// pegs, and the piece can come in along it without touching the frame.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>

#include "connect/sweep_grid.hpp"
#include "mesh/cgal_intersect.hpp"
#include "zomefab/collision.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::AlignedBox3d bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const Eigen::Vector3d& v : m.vertices) b.extend(v);
  return b;
}

// A peg as printed: peg_mesh with the boss's last ring (peg_mesh_local's last ring: the mesh's
// last vertices, in outline order) raised corner by corner to where the shell is.
TriangleMesh peg_solid(const Frame& frame, const Peg& g, const PegShapeOptions& shape) {
  TriangleMesh m = peg_mesh(frame, g.ball, g.hole, g.root_mm, shape);
  const Eigen::Vector3d u = frame.transform.direction_to_mm(hole(g.hole).unit);
  const std::size_t n = g.boss_top_mm.size();
  for (std::size_t k = 0; k < n && n <= m.vertices.size(); ++k) m.vertices[m.vertices.size() - n + k] += (g.boss_top_mm[k] - g.root_mm) * u;
  return m;
}

struct AllPieces {
  TriangleMesh mesh;                // every piece, one mesh
  std::vector<int> piece_of_triangle;
  std::vector<int> first_triangle;  // piece p's triangles are [first_triangle[p], first_triangle[p + 1])
};

AllPieces concatenate(const std::vector<TriangleMesh>& pieces) {
  AllPieces all;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    all.first_triangle.push_back(static_cast<int>(all.mesh.triangles.size()));
    const int base = static_cast<int>(all.mesh.vertices.size());
    all.mesh.vertices.insert(all.mesh.vertices.end(), pieces[p].vertices.begin(), pieces[p].vertices.end());
    for (const auto& t : pieces[p].triangles) {
      all.mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      all.piece_of_triangle.push_back(static_cast<int>(p));
    }
  }
  all.first_triangle.push_back(static_cast<int>(all.mesh.triangles.size()));
  return all;
}

// A peg as two capsules for collision tests: the shaft and the boss. The second ball id is a
// unique negative number, so two pegs are never taken to share a ball through it. The boss
// reaches to its farthest corner: on a tilted landing each corner of its last ring runs on to
// where its own line meets the shell (boss_top_mm), up to tens of mm past root_mm, the nearest
// (beast at 440 mm: a boss from 22 to about 56 mm passed through a ball that a capsule ending at
// root_mm, 26 mm, missed; the build's own validation caught it).
std::array<PartShape, 2> peg_capsules(const Frame& frame, const Peg& peg, int unique, const PegShapeOptions& shape) {
  const Eigen::Vector3d c = frame.ball_mm(peg.ball);
  const Eigen::Vector3d u = frame.transform.direction_to_mm(hole(peg.hole).unit);
  const double start = hole_section(peg.color).mouth_mm + shape.ball_gap_mm;
  const double boss_start = std::max(start, peg.root_mm - shape.boss_length_mm);
  double boss_end = peg.root_mm;
  for (double t : peg.boss_top_mm) boss_end = std::max(boss_end, t);
  PartShape shaft{c + start * u, c + boss_start * u, peg_shaft_radius(peg.color, shape), peg.ball, -(10 + 2 * unique)};
  PartShape boss{c + boss_start * u, c + boss_end * u, peg_boss_radius(peg.color, shape), peg.ball, -(11 + 2 * unique)};
  return {shaft, boss};
}

struct Context {
  const Frame& frame;
  const std::vector<TriangleMesh>& pieces;
  const ConnectOptions& o;
  // What the candidate pegs are tested with, in PegPlanner's constructor only: dropped at its
  // end, since the planner lives through the order search, where these were a third of the
  // build's peak (spot at 1 m: 1.4 of 4.5 GB in tcmalloc's heap sample).
  struct Queries {
    AllPieces all;
    // One tree for every piece: a ray within one piece asks it for that piece's triangles only
    // (first_hit_among), where a tree per piece held the triangles twice.
    SurfaceRaycaster all_rays;
    std::vector<TriangleBoxes> piece_triangles;  // for the pegs' test against neighbours
    explicit Queries(const std::vector<TriangleMesh>& p) : all(concatenate(p)), all_rays(all.mesh) {
      for (const auto& m : p) piece_triangles.emplace_back(m);
    }
  };
  std::unique_ptr<const Queries> q;
  CollisionIndex frame_parts;
  std::vector<std::uint64_t> used;  // per ball: holes taken by struts
  std::vector<std::vector<int>> struts_of_ball;
  Context(const Frame& f, const std::vector<TriangleMesh>& p, const ConnectOptions& opt)
      : frame(f), pieces(p), o(opt), q(std::make_unique<const Queries>(p)), frame_parts(24.0, opt.frame_clearance_mm) {
    const int nb = static_cast<int>(f.balls.size());
    for (int i = 0; i < nb; ++i) frame_parts.insert(i, ball_shape(f, i));
    for (int s = 0; s < static_cast<int>(f.struts.size()); ++s) frame_parts.insert(nb + s, strut_shape(f, s));
    used.assign(f.balls.size(), 0);
    struts_of_ball.resize(f.balls.size());
    for (int k = 0; k < static_cast<int>(f.struts.size()); ++k) {
      struts_of_ball[static_cast<std::size_t>(f.struts[static_cast<std::size_t>(k)].ball_a)].push_back(k);
      struts_of_ball[static_cast<std::size_t>(f.struts[static_cast<std::size_t>(k)].ball_b)].push_back(k);
    }
    for (const Strut& s : f.struts) {
      used[static_cast<std::size_t>(s.ball_a)] |= std::uint64_t{1} << s.hole_a;
      used[static_cast<std::size_t>(s.ball_b)] |= std::uint64_t{1} << s.hole_b;
    }
  }
};

// Why candidate pegs were turned down (counted for the report).
enum Reject { kOtherPiece, kFromInside, kGrazing, kTooLong, kTooShort, kWall, kRim, kRimWall, kFrame, kOwnStruts, kNeighbour, kRejectKinds };
std::array<std::atomic<long>, kRejectKinds> g_rejects{};

// The peg of `ball` through `hole` into piece `piece`, if it fits (without the other pegs).
std::optional<Peg> try_peg(const Context& cx, int piece, int ball, int hole_index) {
  const auto no = [](Reject r) {
    ++g_rejects[r];
    return std::nullopt;
  };
  const Hole& h = hole(hole_index);
  const Eigen::Vector3d c = cx.frame.ball_mm(ball);
  const Eigen::Vector3d u = cx.frame.transform.direction_to_mm(h.unit);
  const HoleSection sec = hole_section(h.color);
  const PegShapeOptions& shape = cx.o.shape;
  const auto first = cx.q->all_rays.first_hit(c, u);
  if (!first || cx.q->all.piece_of_triangle[static_cast<std::size_t>(first->triangle)] != piece) return no(kOtherPiece);
  if (first->normal.dot(u) >= 0) return no(kFromInside);  // met from inside: the ball is not under this piece
  const double cosine = -first->normal.dot(u);
  if (cosine < std::cos(cx.o.max_landing_angle_deg * kPi / 180)) return no(kGrazing);
  const double length = first->t - sec.mouth_mm;
  const double root = first->t + shape.sink_mm;
  if (length > cx.o.max_length_mm) return no(kTooLong);
  if (root < sec.mouth_mm + shape.ball_gap_mm + shape.boss_length_mm + 0.5) return no(kTooShort);  // too near: no room for a shaft
  // The shell beyond the root: the axis and the boss's corners must stay inside this piece with
  // min_wall left before the outer surface. On a tilted inner surface a flat root would either
  // stop short of the shell on one side or break through it on the other, so each corner of the
  // boss's last ring gets its own height: sink_mm into the shell where its own line meets it
  // (less where the shell is thin).
  const int own_first = cx.q->all.first_triangle[static_cast<std::size_t>(piece)], own_end = cx.q->all.first_triangle[static_cast<std::size_t>(piece) + 1];
  const auto exit_at = [&](const Eigen::Vector3d& origin, double entry_t) -> std::optional<double> {
    const auto exit = cx.q->all_rays.first_hit_among(origin + (entry_t + 1e-4) * u, u, own_first, own_end);
    if (!exit || exit->normal.dot(u) <= 0) return std::nullopt;
    return entry_t + 1e-4 + exit->t;
  };
  const auto axis_exit = exit_at(c, first->t);
  if (!axis_exit || (*axis_exit - root) * cosine < cx.o.min_wall_mm) return no(kWall);
  const TriangleMesh probe = peg_mesh(cx.frame, ball, hole_index, root, shape);
  const std::size_t corners = hole_outline(h.color).size();
  std::vector<double> heights;
  for (std::size_t k = probe.vertices.size() - corners; k < probe.vertices.size(); ++k) {
    const Eigen::Vector3d& v = probe.vertices[k];
    const Eigen::Vector3d origin = v - (v - c).dot(u) * u;  // the corner's line, from the ball's plane
    const auto hit = cx.q->all_rays.first_hit(origin, u);
    if (!hit || cx.q->all.piece_of_triangle[static_cast<std::size_t>(hit->triangle)] != piece || hit->normal.dot(u) >= 0) return no(kRim);
    const auto out = exit_at(origin, hit->t);
    if (!out) return no(kRimWall);
    const double cos_k = std::max(0.2, -hit->normal.dot(u));
    const double height = std::min(hit->t + shape.sink_mm, *out - cx.o.min_wall_mm / cos_k);
    if (height < hit->t + 0.3) return no(kRimWall);  // the shell is too thin there to hold the boss
    heights.push_back(height);
  }
  const double nominal = std::min(root, *std::min_element(heights.begin(), heights.end()));
  if (nominal < sec.mouth_mm + shape.ball_gap_mm + shape.boss_length_mm + 0.5) return no(kTooShort);
  Peg peg;
  peg.ball = ball;
  peg.hole = hole_index;
  peg.color = h.color;
  peg.root_mm = nominal;
  peg.boss_top_mm = std::move(heights);
  peg.length_mm = length;
  peg.landing_angle_deg = std::acos(std::min(1.0, cosine)) * 180 / kPi;
  peg.landing_mm = first->point;
  const auto caps = peg_capsules(cx.frame, peg, 0, shape);
  for (const PartShape& s : caps)
    if (!cx.frame_parts.is_free(s)) return no(kFrame);
  // The collision model lets struts of one ball crowd each other at the ball (each sits in its
  // own hole); the boss is wider than a strut, so it must clear the struts of its own ball too.
  for (int s : cx.struts_of_ball[static_cast<std::size_t>(ball)]) {
    const PartShape st = strut_shape(cx.frame, s);
    if (segment_segment_distance(caps[1].a, caps[1].b, st.a, st.b) < caps[1].radius + st.radius + cx.o.frame_clearance_mm) return no(kOwnStruts);
  }
  // Every corner's line lands on this piece, but a seam can still cross the boss between two
  // corners (a kerf bending across its footprint): the boss then reaches through the kerf into
  // the neighbour, and the two pieces overlap as assembled (the squirrel at 600 mm, two pegs of
  // one ball either side of a seam). The solid as printed against every other piece near it,
  // exactly; the nub sits in a ball hole, outside every piece, so surfaces that do not meet
  // mean solids apart.
  const TriangleMesh solid = peg_solid(cx.frame, peg, shape);
  const Eigen::AlignedBox3d box = bounds(solid);
  for (std::size_t q = 0; q < cx.pieces.size(); ++q)
    if (static_cast<int>(q) != piece && cx.q->piece_triangles[q].bounds().intersects(box) && cx.q->piece_triangles[q].meets(solid)) return no(kNeighbour);
  return peg;
}

// Farthest-point choice among a direction's valid pegs.
std::vector<Peg> choose_spread(std::vector<Peg> cands, const ConnectOptions& o) {
  std::vector<Peg> out;
  if (cands.empty()) return out;
  // Deterministic start: the pair farthest apart (or the shortest single peg).
  std::sort(cands.begin(), cands.end(), [](const Peg& a, const Peg& b) {
    return a.length_mm != b.length_mm ? a.length_mm < b.length_mm : std::tie(a.ball, a.hole) < std::tie(b.ball, b.hole);
  });
  std::size_t bi = 0, bj = 0;
  double best = -1;
  for (std::size_t i = 0; i < cands.size(); ++i)
    for (std::size_t j = i + 1; j < cands.size(); ++j) {
      const double d = (cands[i].landing_mm - cands[j].landing_mm).norm();
      if (d > best + 1e-9) best = d, bi = i, bj = j;
    }
  out.push_back(cands[bi]);
  if (best >= o.min_spacing_mm) out.push_back(cands[bj]);
  while (static_cast<int>(out.size()) < o.max_pegs_per_piece) {
    double far = -1;
    std::size_t fk = 0;
    for (std::size_t k = 0; k < cands.size(); ++k) {
      double d = std::numeric_limits<double>::infinity();
      for (const Peg& p : out) d = std::min(d, (p.landing_mm - cands[k].landing_mm).norm());
      if (d > far + 1e-9) far = d, fk = k;
    }
    if (far < o.min_spacing_mm) break;
    out.push_back(cands[fk]);
  }
  return out;
}

double spread_of(const std::vector<Peg>& pegs) {
  double s = 0;
  for (std::size_t i = 0; i < pegs.size(); ++i)
    for (std::size_t j = i + 1; j < pegs.size(); ++j) s = std::max(s, (pegs[i].landing_mm - pegs[j].landing_mm).norm());
  return s;
}

double mean_length(const std::vector<Peg>& pegs) {
  double s = 0;
  for (const Peg& p : pegs) s += p.length_mm;
  return pegs.empty() ? 0 : s / static_cast<double>(pegs.size());
}

}  // namespace

struct PegPlanner::Impl {
  Context cx;
  int n = 0, nb = 0;
  // fits[piece][hole]: the pegs of that direction that fit the piece, ignoring other pegs.
  std::vector<std::vector<std::vector<Peg>>> fits;
  // sweep_free[piece][hole]: the piece can come in along that direction without touching the frame.
  std::vector<std::vector<char>> sweep_free;
  // The frame seen along each hole's direction, at the options' clearance: built once, since
  // glue_only sweeps all 62 for every piece it is asked about (at 1 m, building them per call
  // was 3 % of a build's CPU samples).
  std::vector<std::unique_ptr<const FrameSweepGrid>> hole_grids;
  std::vector<double> area;
  Impl(const Frame& f, const std::vector<TriangleMesh>& p, const ConnectOptions& o) : cx(f, p, o) {}

  // The best pegs of `piece` in direction `d`, given the holes and capsules others took.
  std::vector<Peg> choose(int piece, int d, const std::vector<std::uint64_t>& taken, const CollisionIndex& placed) const {
    std::vector<Peg> ok;
    for (const Peg& g : fits[static_cast<std::size_t>(piece)][static_cast<std::size_t>(d)]) {
      if ((taken[static_cast<std::size_t>(g.ball)] >> g.hole) & 1) continue;
      bool clear = true;
      for (const PartShape& s : peg_capsules(cx.frame, g, 1 << 20, cx.o.shape)) clear = clear && placed.is_free(s);
      if (clear) ok.push_back(g);
    }
    return choose_spread(std::move(ok), cx.o);
  }
  static double score(const std::vector<Peg>& pegs) {
    if (pegs.empty()) return -1e18;
    return 1000.0 * std::min<int>(static_cast<int>(pegs.size()), 3) + spread_of(pegs) - mean_length(pegs);
  }
  // Holes and capsules of every piece's pegs but `skip`'s.
  void occupied(const std::vector<PieceConnectors>& current, int skip, std::vector<std::uint64_t>& taken, CollisionIndex& placed) const {
    taken.assign(static_cast<std::size_t>(nb), 0);
    int unique = 0;
    for (int q = 0; q < static_cast<int>(current.size()); ++q) {
      if (q == skip) continue;
      for (const Peg& g : current[static_cast<std::size_t>(q)].pegs) {
        taken[static_cast<std::size_t>(g.ball)] |= std::uint64_t{1} << g.hole;
        const auto caps = peg_capsules(cx.frame, g, unique, cx.o.shape);
        placed.insert(2 * unique, caps[0]);
        placed.insert(2 * unique + 1, caps[1]);
        ++unique;
      }
    }
  }
  void finish(PieceConnectors& pc, int d, std::vector<Peg> pegs) const {
    pc.direction_index = d;
    pc.direction = cx.frame.transform.direction_to_mm(hole(d).unit);
    pc.pegs = std::move(pegs);
    std::sort(pc.pegs.begin(), pc.pegs.end(), [](const Peg& a, const Peg& b) { return std::tie(a.ball, a.hole) < std::tie(b.ball, b.hole); });
    pc.problem.clear();
    if (pc.pegs.empty())
      pc.problem = "no peg fits: no free hole of any direction reaches this piece squarely with the piece free to come in";
    else if (pc.pegs.size() < 2)
      pc.problem = fmt::format("one peg only: no direction has two free holes {:.0f} mm apart that reach this piece", cx.o.min_spacing_mm);
  }
};

PegPlanner::PegPlanner(const Frame& frame, const std::vector<TriangleMesh>& pieces, const ConnectOptions& o)
    : impl_(std::make_unique<Impl>(frame, pieces, o)) {
  Impl& m = *impl_;
  const Context& cx = m.cx;
  m.n = static_cast<int>(pieces.size());
  m.nb = static_cast<int>(frame.balls.size());
  const int n = m.n, nb = m.nb;
  // Every (piece, ball, hole) that fits, ignoring the other pegs: the expensive part, in parallel.
  m.fits.assign(static_cast<std::size_t>(n), std::vector<std::vector<Peg>>(kHoleCount));
  {
    std::vector<std::vector<std::pair<int, Peg>>> per_ball(static_cast<std::size_t>(nb));
    tbb::parallel_for(0, nb, [&](int b) {
      for (const Hole& h : holes()) {
        if ((cx.used[static_cast<std::size_t>(b)] >> h.index) & 1) continue;
        const auto hit = cx.q->all_rays.first_hit(frame.ball_mm(b), frame.transform.direction_to_mm(h.unit));
        if (!hit) continue;
        const int piece = cx.q->all.piece_of_triangle[static_cast<std::size_t>(hit->triangle)];
        if (auto peg = try_peg(cx, piece, b, h.index)) per_ball[static_cast<std::size_t>(b)].emplace_back(piece, *peg);
      }
    });
    for (int b = 0; b < nb; ++b)
      for (const auto& [piece, p] : per_ball[static_cast<std::size_t>(b)])
        m.fits[static_cast<std::size_t>(piece)][static_cast<std::size_t>(p.hole)].push_back(p);
  }
  m.cx.q.reset();  // no peg is tested after this (Context::Queries)
  // Which directions let each piece come in without touching the frame (sampled vertices).
  m.sweep_free.assign(static_cast<std::size_t>(n), std::vector<char>(kHoleCount, 0));
  m.hole_grids.resize(kHoleCount);
  tbb::parallel_for(0, kHoleCount, [&](int d) {
    m.hole_grids[static_cast<std::size_t>(d)] = std::make_unique<const FrameSweepGrid>(frame, frame.transform.direction_to_mm(hole(d).unit), o.frame_clearance_mm);
    const FrameSweepGrid& grid = *m.hole_grids[static_cast<std::size_t>(d)];
    for (int p = 0; p < n; ++p) {
      const auto& f = m.fits[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)];
      if (f.empty()) continue;
      std::vector<int> own;
      for (const Peg& g : f) own.push_back(g.ball);
      const int stride = std::max<int>(1, static_cast<int>(pieces[static_cast<std::size_t>(p)].vertices.size()) / std::max(1, o.sweep_samples));
      m.sweep_free[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)] =
          grid.hits(pieces[static_cast<std::size_t>(p)], own, stride).empty() ? 1 : 0;
    }
  });
  m.area.assign(static_cast<std::size_t>(n), 0);
  for (int p = 0; p < n; ++p) {
    const auto& mesh = pieces[static_cast<std::size_t>(p)];
    for (const auto& t : mesh.triangles)
      m.area[static_cast<std::size_t>(p)] +=
          0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - mesh.vertices[static_cast<std::size_t>(t[0])])
                    .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - mesh.vertices[static_cast<std::size_t>(t[0])])
                    .norm();
  }
}

PegPlanner::~PegPlanner() = default;

std::vector<PieceConnectors> PegPlanner::place_all() const {
  if (std::getenv("ZOMEFAB_DEBUG_PEGS")) {
    const char* names[] = {"other piece", "from inside", "grazing", "too long", "too short", "wall", "rim", "rim wall", "frame", "own struts", "neighbour"};
    for (int r = 0; r < kRejectKinds; ++r) std::fprintf(stderr, "peg rejects: %s %ld\n", names[r], g_rejects[r].load());
    int free_dirs = 0, fit_dirs = 0;
    for (int p = 0; p < impl_->n; ++p)
      for (int d = 0; d < kHoleCount; ++d) {
        fit_dirs += !impl_->fits[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)].empty();
        free_dirs += impl_->sweep_free[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)];
      }
    std::fprintf(stderr, "piece directions with pegs %d, of which sweep-free %d\n", fit_dirs, free_dirs);
    for (int p = 0; p < impl_->n; ++p) {
      int fit = 0, both = 0, sweep = 0;
      for (int d = 0; d < kHoleCount; ++d) {
        const bool f = !impl_->fits[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)].empty();
        const bool w = impl_->sweep_free[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)];
        fit += f, sweep += w, both += f && w;
      }
      std::fprintf(stderr, "piece %d: %d directions with pegs, %d sweep-free, %d both\n", p, fit, sweep, both);
    }
  }
  const Impl& m = *impl_;
  const int n = m.n;
  // Pieces in order of size (the largest choose first), each its best direction given the pegs
  // already placed.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return m.area[static_cast<std::size_t>(a)] > m.area[static_cast<std::size_t>(b)]; });
  std::vector<PieceConnectors> out(static_cast<std::size_t>(n));
  for (int p : order) {
    std::vector<std::uint64_t> taken;
    CollisionIndex placed(24.0, m.cx.o.frame_clearance_mm);
    m.occupied(out, p, taken, placed);
    struct Option {
      int dir;
      std::vector<Peg> pegs;
      double score;
    };
    std::vector<Option> options;
    for (int d = 0; d < kHoleCount; ++d) {
      if (!m.sweep_free[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)]) continue;
      std::vector<Peg> chosen = m.choose(p, d, taken, placed);
      if (chosen.empty()) continue;
      const double score = Impl::score(chosen);
      options.push_back({d, std::move(chosen), score});
    }
    std::stable_sort(options.begin(), options.end(), [](const Option& a, const Option& b) { return a.score > b.score; });
    PieceConnectors& pc = out[static_cast<std::size_t>(p)];
    for (const Option& opt : options) pc.alternatives.push_back(opt.dir);
    if (options.empty()) {
      pc = glue_only(p);
      continue;
    }
    m.finish(pc, options.front().dir, options.front().pegs);
  }
  return out;
}

std::optional<PieceConnectors> PegPlanner::repick(int piece, int direction_hole, const std::vector<PieceConnectors>& current) const {
  const Impl& m = *impl_;
  if (piece < 0 || piece >= m.n || direction_hole < 0 || direction_hole >= kHoleCount) return std::nullopt;
  if (!m.sweep_free[static_cast<std::size_t>(piece)][static_cast<std::size_t>(direction_hole)]) return std::nullopt;
  std::vector<std::uint64_t> taken;
  CollisionIndex placed(24.0, m.cx.o.frame_clearance_mm);
  m.occupied(current, piece, taken, placed);
  std::vector<Peg> chosen = m.choose(piece, direction_hole, taken, placed);
  if (chosen.empty()) return std::nullopt;
  PieceConnectors pc = current[static_cast<std::size_t>(piece)];
  m.finish(pc, direction_hole, std::move(chosen));
  return pc;
}

PieceConnectors PegPlanner::glue_only(int piece) const {
  const Impl& m = *impl_;
  PieceConnectors pc;
  m.finish(pc, 0, {});  // the problem line: no peg
  pc.direction_index = -1;
  pc.direction = Eigen::Vector3d::Zero();
  if (piece < 0 || piece >= m.n) return pc;
  const TriangleMesh& mesh = m.cx.pieces[static_cast<std::size_t>(piece)];
  if (mesh.vertices.empty() || m.cx.frame.balls.empty()) return pc;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) centre += v;
  centre /= static_cast<double>(mesh.vertices.size());
  // The frame is inside the shell: from the nearest ball the piece's centre lies outwards.
  Eigen::Vector3d ball = m.cx.frame.ball_mm(0);
  for (int b = 1; b < m.nb; ++b)
    if ((m.cx.frame.ball_mm(b) - centre).squaredNorm() < (ball - centre).squaredNorm()) ball = m.cx.frame.ball_mm(b);
  const Eigen::Vector3d out = (centre - ball).norm() > 1e-9 ? Eigen::Vector3d((centre - ball).normalized()) : Eigen::Vector3d::UnitZ();
  const int stride = std::max<int>(1, static_cast<int>(mesh.vertices.size()) / std::max(1, m.cx.o.sweep_samples));
  std::vector<std::pair<double, int>> free;
  for (int d = 0; d < kHoleCount; ++d) {
    const Eigen::Vector3d dir = m.cx.frame.transform.direction_to_mm(hole(d).unit);
    if (!m.hole_grids[static_cast<std::size_t>(d)]->hits(mesh, {}, stride).empty()) continue;
    free.emplace_back(-dir.dot(out), d);
  }
  if (free.empty()) {
    // Not bound to a hole: the finer directions, and of those it passes along, a few spread
    // apart (farthest-point order from the best), so the order search has real choices.
    std::vector<std::pair<double, int>> fine;
    for (int d = kHoleCount; d < kPushDirections; ++d) {
      const Eigen::Vector3d dir = push_direction(m.cx.frame, d);
      if (sweep_frame_hits(m.cx.frame, mesh, dir, {}, m.cx.o.frame_clearance_mm, stride).empty()) fine.emplace_back(-dir.dot(out), d);
    }
    std::sort(fine.begin(), fine.end());
    std::vector<char> taken(fine.size(), 0);
    for (std::size_t k = 0; k < fine.size() && free.size() < static_cast<std::size_t>(kFineAlternatives); ++k) {
      std::size_t pick = 0;
      double far = -1;
      for (std::size_t c = 0; c < fine.size(); ++c) {
        if (taken[c]) continue;
        double near = 4;  // 1 - cos of the angle to the nearest kept one
        for (const auto& f : free) near = std::min(near, 1 - push_direction(m.cx.frame, f.second).dot(push_direction(m.cx.frame, fine[c].second)));
        if (near > far + 1e-12) far = near, pick = c;
      }
      taken[pick] = 1;
      free.push_back(fine[pick]);
    }
  } else {
    std::sort(free.begin(), free.end());
  }
  for (const auto& f : free) pc.alternatives.push_back(f.second);
  if (!free.empty()) {
    pc.direction_index = free.front().second;
    pc.direction = push_direction(m.cx.frame, pc.direction_index);
  }
  return pc;
}

Result<std::vector<PieceConnectors>> place_pegs(const Frame& frame, const std::vector<TriangleMesh>& pieces, const ConnectOptions& o) {
  if (o.max_pegs_per_piece < 1) return make_error(ErrorCode::kInvalidArgument, "at least one peg per piece is needed");
  if (!(o.max_length_mm > 0)) return make_error(ErrorCode::kInvalidArgument, "the longest peg must be a positive length");
  return PegPlanner(frame, pieces, o).place_all();
}

std::vector<TriangleMesh> peg_solids(const Frame& frame, const PieceConnectors& connectors, const PegShapeOptions& shape) {
  std::vector<TriangleMesh> out;
  for (const Peg& g : connectors.pegs) out.push_back(peg_solid(frame, g, shape));
  return out;
}

}  // namespace zomefab
