#include "frame/work_frame.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace zomefab::detail {

// ---------------------------------------------------------------------------------------------
// Rng

namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& s : s_) s = splitmix(seed);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

// ---------------------------------------------------------------------------------------------
// StrutTable

StrutTable::StrutTable(const std::vector<StrutPart>& allowed, const FrameTransform& transform) {
  const auto& parts = all_parts();
  for (const Hole& h : holes())
    for (const StrutPart& p : allowed) {
      if (p.color != h.color) continue;
      const auto it = std::find_if(parts.begin(), parts.end(), [&](const StrutPart& q) { return q.name == p.name; });
      const GVec3 v = strut_vector(h.index, p);
      index_.emplace(v, static_cast<int>(vectors_.size()));
      vectors_.push_back({v, transform.rotation * (transform.mm_per_unit * v.to_double()), h.index,
                          static_cast<int>(it - parts.begin())});
    }
  splits_.resize(vectors_.size());
  for (std::size_t i = 0; i < vectors_.size(); ++i) {
    const int hi = vectors_[i].hole;
    for (std::size_t j = 0; j < vectors_.size(); ++j) {
      const int hj = vectors_[j].hole;
      if (hj == hi || hj == hole(hi).opposite) continue;
      const auto k = find(vectors_[i].v - vectors_[j].v);
      if (!k) continue;
      const int hk = vectors_[static_cast<std::size_t>(*k)].hole;
      if (hk == hi || hk == hole(hi).opposite) continue;
      splits_[i].emplace_back(static_cast<int>(j), *k);
    }
  }
}

std::optional<int> StrutTable::find(const GVec3& v) const {
  const auto it = index_.find(v);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

// ---------------------------------------------------------------------------------------------
// WorkFrame: construction

WorkFrame::WorkFrame(const Frame& initial, const FreeRegion& region, const SurfaceSamples& samples,
                     const AnnealOptions& options)
    : region_(region),
      samples_(samples),
      options_(options),
      transform_(initial.transform),
      geometry_(initial.geometry),
      free_spec_(initial.free_region),
      table_(catalogue(options.parts), initial.transform),
      index_(24.0, initial.geometry.clearance),
      part_counts_(all_parts().size(), 0) {
  L_ = options.energy.d_norm_mm;
  n_target_ = options.energy.n_target > 0 ? options.energy.n_target : default_n_target(samples.area, L_);
  for (const Hole& a : holes())
    for (const Hole& b : holes())
      angle_[static_cast<std::size_t>(a.index)][static_cast<std::size_t>(b.index)] =
          std::acos(std::clamp(a.unit.dot(b.unit), -1.0, 1.0));

  // Samples in cells of ~20 mm, so that a new ball only looks at cells that it could improve.
  const std::size_t ns = samples.size();
  owner_.assign(ns, -1);
  d_.assign(ns, std::numeric_limits<double>::infinity());
  cost_.assign(ns, 0);
  std::unordered_map<std::uint64_t, int> cell_of;
  constexpr double kCell = 20.0;
  for (std::size_t s = 0; s < ns; ++s) {
    const Eigen::Vector3d& p = samples.points[s];
    const auto key = [&](int a) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p[a] / kCell)) & 0x1FFFFF); };
    const std::uint64_t k = (key(0) << 42) | (key(1) << 21) | key(2);
    auto [it, fresh] = cell_of.emplace(k, static_cast<int>(cells_.size()));
    if (fresh) cells_.push_back({p, p, {}, std::numeric_limits<double>::infinity()});
    Cell& c = cells_[static_cast<std::size_t>(it->second)];
    c.lo = c.lo.cwiseMin(p);
    c.hi = c.hi.cwiseMax(p);
    c.samples.push_back(static_cast<int>(s));
    sample_cell_.push_back(it->second);
  }

  std::vector<int> id(initial.balls.size());
  for (std::size_t i = 0; i < initial.balls.size(); ++i) id[i] = add_ball(initial.balls[i].position);
  for (const Strut& s : initial.struts) {
    const GVec3 v = initial.balls[static_cast<std::size_t>(s.ball_b)].position - initial.balls[static_cast<std::size_t>(s.ball_a)].position;
    auto t = table_.find(v);
    if (!t) {
      // A part the moves may not add (e.g. B3) is still a real strut: add it to the table's
      // lookup on the fly is not possible, so it is kept as is through a private entry.
      throw std::invalid_argument(fmt::format("initial frame uses a part outside the allowed catalogue ({})", s.part_name()));
    }
    add_strut(id[static_cast<std::size_t>(s.ball_a)], id[static_cast<std::size_t>(s.ball_b)], *t);
  }
  for (Cell& c : cells_) {
    c.dmax = 0;
    for (int s : c.samples) c.dmax = std::max(c.dmax, d_[static_cast<std::size_t>(s)]);
  }
  stamp_.assign(balls_.size(), 0);
}

// ---------------------------------------------------------------------------------------------
// Energy pieces

// Paper Eq. 4, one ball: (valence - 6)² / 6.
static double valence_term(std::size_t valence) {
  const double v = static_cast<double>(valence);
  return (v - 6) * (v - 6) / 6;
}

double WorkFrame::ball_reg(const BallRec& b) const {
  if (b.struts.size() < 2) return 0;
  double best = std::numbers::pi;
  std::uint64_t m = b.holes;
  while (m) {
    const int h = std::countr_zero(m);
    m &= m - 1;
    std::uint64_t r = m;
    while (r) {
      const int g = std::countr_zero(r);
      r &= r - 1;
      best = std::min(best, angle_[static_cast<std::size_t>(h)][static_cast<std::size_t>(g)]);
    }
  }
  return std::abs(best - std::numbers::pi / 2);
}

double WorkFrame::node_cost(const Eigen::Vector3d& mm) const {
  if (options_.energy.mode != DistanceMode::kBallToSurface) return 0;
  return distance_cost(std::abs(region_.surface().signed_distance(mm)), L_);
}

void WorkFrame::refresh_ball_terms(int id) {
  BallRec& b = balls_[static_cast<std::size_t>(id)];
  const double reg = ball_reg(b);
  const double val = valence_term(b.struts.size());
  sums_.reg += reg - b.reg;
  sums_.val += val - b.val;
  b.reg = reg;
  b.val = val;
}

void WorkFrame::set_sample(int s, int owner, double d) {
  const std::size_t i = static_cast<std::size_t>(s);
  if (journaling_) journal_.push_back({OpKind::kSample, s, owner_[i], d_[i], cost_[i]});
  const double cost = distance_cost(d, L_);
  sums_.dist += cost - cost_[i];
  owner_[i] = owner;
  d_[i] = d;
  cost_[i] = cost;
  Cell& cell = cells_[static_cast<std::size_t>(sample_cell_[i])];
  cell.dmax = std::max(cell.dmax, d);  // keep it an upper bound at every moment
}

EnergyTerms WorkFrame::energy() const {
  EnergyTerms e;
  const double P = static_cast<double>(sums_.balls);
  if (options_.energy.mode == DistanceMode::kSurfaceToBall)
    e.dist = samples_.size() ? sums_.dist / (L_ * L_ * static_cast<double>(samples_.size())) : 0;
  else
    e.dist = P > 0 ? sums_.node / (L_ * L_ * P) : 0;
  e.reg = P > 0 ? sums_.reg / P : 0;
  e.val = sums_.val;
  const double N = static_cast<double>(sums_.balls + sums_.struts);
  e.sim = (N - n_target_) * (N - n_target_) / n_target_;
  // Parts beyond the user's inventory: a penalty far above any other term, so that a frame
  // that starts over budget is driven under it (moves that would go over are refused outright).
  const Inventory& inv = options_.inventory;
  if (inv.balls) e.over_inventory += std::max<std::int64_t>(0, sums_.balls - *inv.balls);
  if (inv.limits_struts)
    for (std::size_t p = 0; p < part_counts_.size(); ++p) {
      if (!part_counts_[p]) continue;
      const auto it = inv.struts.find(all_parts()[p].name);
      e.over_inventory += std::max(0, part_counts_[p] - (it == inv.struts.end() ? 0 : it->second));
    }
  const EnergyWeights& w = options_.energy.weights;
  e.total = w.dist * e.dist + w.reg * e.reg + w.val * e.val + w.sim * e.sim + kInventoryPenalty * e.over_inventory;
  return e;
}

// ---------------------------------------------------------------------------------------------
// Primitive edits (journaled when journaling_)

int WorkFrame::add_ball(const GVec3& p) {
  const int id = static_cast<int>(balls_.size());
  BallRec b;
  b.pos = p;
  b.mm = transform_.to_mm(p);
  b.alive = true;
  b.val = 6;  // valence 0: (0 - 6)² / 6
  b.node = node_cost(b.mm);
  balls_.push_back(std::move(b));
  ball_slot_.push_back(static_cast<int>(alive_balls_.size()));
  alive_balls_.push_back(id);
  at_.emplace(p, id);
  const Eigen::Vector3d mm = balls_.back().mm;
  index_.insert(id, {mm, mm, geometry_.ball_radius, id, id});
  sums_.balls += 1;
  sums_.val += 6;
  sums_.node += balls_.back().node;
  if (journaling_) journal_.push_back({OpKind::kAddBall, id});
  // Samples this ball is now the nearest ball of.
  for (Cell& c : cells_) {
    const double bd = (c.lo - mm).cwiseMax(mm - c.hi).cwiseMax(0.0).squaredNorm();
    if (bd >= c.dmax * c.dmax) continue;
    for (int s : c.samples) {
      const double d = (samples_.points[static_cast<std::size_t>(s)] - mm).norm();
      if (d < d_[static_cast<std::size_t>(s)]) set_sample(s, id, d);
    }
  }
  return id;
}

void WorkFrame::remove_ball(int id) {
  BallRec& b = balls_[static_cast<std::size_t>(id)];
  index_.remove(id);
  at_.erase(b.pos);
  const int slot = ball_slot_[static_cast<std::size_t>(id)];
  const int last = alive_balls_.back();
  alive_balls_[static_cast<std::size_t>(slot)] = last;
  ball_slot_[static_cast<std::size_t>(last)] = slot;
  alive_balls_.pop_back();
  ball_slot_[static_cast<std::size_t>(id)] = -1;
  b.alive = false;
  sums_.balls -= 1;
  sums_.val -= b.val;
  sums_.reg -= b.reg;
  sums_.node -= b.node;
  b.val = b.reg = 0;
  if (journaling_) journal_.push_back({OpKind::kRemoveBall, id});
  // Samples that had this ball as nearest find their next nearest.
  for (std::size_t s = 0; s < owner_.size(); ++s) {
    if (owner_[s] != id) continue;
    double best = std::numeric_limits<double>::infinity();
    int who = -1;
    for (int o : alive_balls_) {
      const double d2 = (samples_.points[s] - balls_[static_cast<std::size_t>(o)].mm).squaredNorm();
      if (d2 < best) {
        best = d2;
        who = o;
      }
    }
    const double d = std::sqrt(best);
    set_sample(static_cast<int>(s), who, d);
  }
}

int WorkFrame::add_strut(int a, int b, int t) {
  const StrutVector& sv = table_.vectors()[static_cast<std::size_t>(t)];
  const int id = static_cast<int>(struts_.size());
  StrutRec r{a, b, sv.hole, hole(sv.hole).opposite, sv.part, true};
  struts_.push_back(r);
  strut_slot_.push_back(static_cast<int>(alive_struts_.size()));
  alive_struts_.push_back(id);
  BallRec& ba = balls_[static_cast<std::size_t>(a)];
  BallRec& bb = balls_[static_cast<std::size_t>(b)];
  ba.holes |= std::uint64_t{1} << r.hole_a;
  bb.holes |= std::uint64_t{1} << r.hole_b;
  ba.struts.push_back(id);
  bb.struts.push_back(id);
  const Color color = hole(sv.hole).color;
  index_.insert(kStrutIdBase + id, {ba.mm, bb.mm, geometry_.strut_radius(color), a, b});
  ++part_counts_[static_cast<std::size_t>(sv.part)];
  sums_.struts += 1;
  refresh_ball_terms(a);
  refresh_ball_terms(b);
  if (journaling_) journal_.push_back({OpKind::kAddStrut, id});
  return id;
}

void WorkFrame::remove_strut(int id) {
  StrutRec& r = struts_[static_cast<std::size_t>(id)];
  BallRec& ba = balls_[static_cast<std::size_t>(r.a)];
  BallRec& bb = balls_[static_cast<std::size_t>(r.b)];
  ba.holes &= ~(std::uint64_t{1} << r.hole_a);
  bb.holes &= ~(std::uint64_t{1} << r.hole_b);
  std::erase(ba.struts, id);
  std::erase(bb.struts, id);
  index_.remove(kStrutIdBase + id);
  --part_counts_[static_cast<std::size_t>(r.part)];
  const int slot = strut_slot_[static_cast<std::size_t>(id)];
  const int last = alive_struts_.back();
  alive_struts_[static_cast<std::size_t>(slot)] = last;
  strut_slot_[static_cast<std::size_t>(last)] = slot;
  alive_struts_.pop_back();
  strut_slot_[static_cast<std::size_t>(id)] = -1;
  r.alive = false;
  sums_.struts -= 1;
  refresh_ball_terms(r.a);
  refresh_ball_terms(r.b);
  if (journaling_) journal_.push_back({OpKind::kRemoveStrut, id});
}

// ---------------------------------------------------------------------------------------------
// Journal

void WorkFrame::apply(const Change& c) {
  journaling_ = true;
  journal_.clear();
  saved_ = sums_;
  std::vector<int> new_ids;
  for (const GVec3& p : c.new_balls) new_ids.push_back(add_ball(p));
  const auto resolve = [&](int ref) { return ref >= 0 ? ref : new_ids[static_cast<std::size_t>(-1 - ref)]; };
  for (const auto& s : c.new_struts) add_strut(resolve(s.a), resolve(s.b), s.table);
  for (int s : c.remove_struts) remove_strut(s);
  for (int b : c.remove_balls) remove_ball(b);
}

void WorkFrame::commit() {
  // Tighten the bounds of cells whose samples moved closer to a ball.
  for (const Op& op : journal_) {
    if (op.kind != OpKind::kAddBall) continue;
    const Eigen::Vector3d& mm = balls_[static_cast<std::size_t>(op.id)].mm;
    for (Cell& cell : cells_) {
      const double bd = (cell.lo - mm).cwiseMax(mm - cell.hi).cwiseMax(0.0).squaredNorm();
      if (bd >= cell.dmax * cell.dmax) continue;
      cell.dmax = 0;
      for (int s : cell.samples) cell.dmax = std::max(cell.dmax, d_[static_cast<std::size_t>(s)]);
    }
  }
  journal_.clear();
  journaling_ = false;
  if (stamp_.size() < balls_.size()) stamp_.resize(balls_.size(), 0);
}

void WorkFrame::rollback() {
  journaling_ = false;
  for (auto it = journal_.rbegin(); it != journal_.rend(); ++it) {
    const Op& op = *it;
    switch (op.kind) {
      case OpKind::kSample: {
        const std::size_t s = static_cast<std::size_t>(op.id);
        owner_[s] = op.old_owner;
        d_[s] = op.old_d;
        cost_[s] = op.old_cost;
        break;
      }
      case OpKind::kAddStrut: {  // the newest strut: undo add_strut exactly and drop it
        remove_strut(op.id);
        struts_.pop_back();
        strut_slot_.pop_back();
        break;
      }
      case OpKind::kRemoveStrut: {
        StrutRec& r = struts_[static_cast<std::size_t>(op.id)];
        r.alive = true;
        strut_slot_[static_cast<std::size_t>(op.id)] = static_cast<int>(alive_struts_.size());
        alive_struts_.push_back(op.id);
        BallRec& ba = balls_[static_cast<std::size_t>(r.a)];
        BallRec& bb = balls_[static_cast<std::size_t>(r.b)];
        ba.holes |= std::uint64_t{1} << r.hole_a;
        bb.holes |= std::uint64_t{1} << r.hole_b;
        ba.struts.push_back(op.id);
        bb.struts.push_back(op.id);
        index_.insert(kStrutIdBase + op.id, {ba.mm, bb.mm, geometry_.strut_radius(hole(r.hole_a).color), r.a, r.b});
        ++part_counts_[static_cast<std::size_t>(r.part)];
        ba.reg = ball_reg(ba);
        bb.reg = ball_reg(bb);
        ba.val = valence_term(ba.struts.size());
        bb.val = valence_term(bb.struts.size());
        break;
      }
      case OpKind::kAddBall: {  // the newest ball, with no struts left
        BallRec& b = balls_[static_cast<std::size_t>(op.id)];
        index_.remove(op.id);
        at_.erase(b.pos);
        const int slot = ball_slot_[static_cast<std::size_t>(op.id)];
        const int last = alive_balls_.back();
        alive_balls_[static_cast<std::size_t>(slot)] = last;
        ball_slot_[static_cast<std::size_t>(last)] = slot;
        alive_balls_.pop_back();
        balls_.pop_back();
        ball_slot_.pop_back();
        break;
      }
      case OpKind::kRemoveBall: {
        BallRec& b = balls_[static_cast<std::size_t>(op.id)];
        b.alive = true;
        ball_slot_[static_cast<std::size_t>(op.id)] = static_cast<int>(alive_balls_.size());
        alive_balls_.push_back(op.id);
        at_.emplace(b.pos, op.id);
        index_.insert(op.id, {b.mm, b.mm, geometry_.ball_radius, op.id, op.id});
        b.node = node_cost(b.mm);
        b.reg = ball_reg(b);
        b.val = valence_term(b.struts.size());
        break;
      }
    }
  }
  journal_.clear();
  sums_ = saved_;
}

// ---------------------------------------------------------------------------------------------
// Validity

bool WorkFrame::connected_without(const std::vector<int>& gone_balls, const std::vector<int>& gone_struts,
                                  const std::vector<int>& must_reach) {
  if (must_reach.size() <= 1) return true;
  if (stamp_.size() < balls_.size()) stamp_.resize(balls_.size(), 0);
  ++stamp_value_;
  const int blocked = stamp_value_;
  ++stamp_value_;
  const int seen = stamp_value_;
  for (int b : gone_balls) stamp_[static_cast<std::size_t>(b)] = blocked;
  std::vector<int> queue{must_reach.front()};
  stamp_[static_cast<std::size_t>(must_reach.front())] = seen;
  std::size_t found = 1;
  const auto needed = [&](int b) { return std::find(must_reach.begin(), must_reach.end(), b) != must_reach.end(); };
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const BallRec& b = balls_[static_cast<std::size_t>(queue[q])];
    for (int s : b.struts) {
      if (std::find(gone_struts.begin(), gone_struts.end(), s) != gone_struts.end()) continue;
      const StrutRec& r = struts_[static_cast<std::size_t>(s)];
      const int o = r.a == queue[q] ? r.b : r.a;
      int& st = stamp_[static_cast<std::size_t>(o)];
      if (st == seen || st == blocked) continue;
      st = seen;
      if (needed(o) && ++found == must_reach.size()) return true;
      queue.push_back(o);
    }
  }
  return false;
}

bool WorkFrame::valid(Change& c) {
  const Inventory& inv = options_.inventory;
  const std::int64_t balls_after = sums_.balls + static_cast<std::int64_t>(c.new_balls.size()) - static_cast<std::int64_t>(c.remove_balls.size());
  if (balls_after < 2) return false;
  if (inv.balls && balls_after > *inv.balls && !c.new_balls.empty()) return false;

  // New balls: free position, inside, no collision.
  std::vector<Eigen::Vector3d> new_mm;
  for (std::size_t i = 0; i < c.new_balls.size(); ++i) {
    const GVec3& p = c.new_balls[i];
    if (at_.count(p)) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (c.new_balls[j] == p) return false;
    const Eigen::Vector3d mm = transform_.to_mm(p);
    const int pseudo = -2 - static_cast<int>(i);
    if (!region_.holds_sphere(mm, geometry_.ball_radius)) return false;
    if (!index_.is_free({mm, mm, geometry_.ball_radius, pseudo, pseudo})) return false;
    new_mm.push_back(mm);
  }
  const auto ball_mm = [&](int ref) -> Eigen::Vector3d {
    return ref >= 0 ? balls_[static_cast<std::size_t>(ref)].mm : new_mm[static_cast<std::size_t>(-1 - ref)];
  };
  const auto pseudo_id = [](int ref) { return ref >= 0 ? ref : -2 - (-1 - ref); };

  // Holes used by this change, per ball ref.
  std::vector<std::pair<int, std::uint64_t>> used;
  // Index (not reference: the vector may grow) of a ball's hole mask within this change.
  const auto holes_of = [&](int ref) -> std::size_t {
    for (std::size_t i = 0; i < used.size(); ++i)
      if (used[i].first == ref) return i;
    used.emplace_back(ref, ref >= 0 ? balls_[static_cast<std::size_t>(ref)].holes : 0);
    return used.size() - 1;
  };
  std::vector<PartShape> new_parts;
  for (std::size_t i = 0; i < c.new_balls.size(); ++i) {
    const int pseudo = -2 - static_cast<int>(i);
    new_parts.push_back({new_mm[i], new_mm[i], geometry_.ball_radius, pseudo, pseudo});
  }
  std::vector<int> added_per_part;
  const auto strut_ok = [&](const Change::NewStrut& s) {
    const StrutVector& sv = table_.vectors()[static_cast<std::size_t>(s.table)];
    const int ha = sv.hole, hb = hole(sv.hole).opposite;
    const std::size_t ia = holes_of(s.a), ib = holes_of(s.b);
    if ((used[ia].second >> ha) & 1 || (used[ib].second >> hb) & 1) return false;
    if (inv.limits_struts) {
      const auto& name = all_parts()[static_cast<std::size_t>(sv.part)].name;
      const auto it = inv.struts.find(name);
      int adding = 1;
      for (int p : added_per_part) adding += p == sv.part;
      if (it == inv.struts.end() || part_count(sv.part) + adding > it->second) return false;
    }
    const Eigen::Vector3d a = ball_mm(s.a), b = ball_mm(s.b);
    const double r = geometry_.strut_radius(hole(sv.hole).color);
    const PartShape shape{a, b, r, pseudo_id(s.a), pseudo_id(s.b)};
    for (const PartShape& q : new_parts)
      if (parts_collide(shape, q, geometry_.clearance)) return false;
    if (!index_.is_free(shape)) return false;
    if (!region_.holds_capsule(a, b, r)) return false;
    used[ia].second |= std::uint64_t{1} << ha;
    used[ib].second |= std::uint64_t{1} << hb;
    new_parts.push_back(shape);
    added_per_part.push_back(sv.part);
    return true;
  };
  for (const auto& s : c.new_struts)
    if (!strut_ok(s)) return false;

  // A grown ball is joined to every ball one strut away that it can reach.
  if (c.kind == MoveKind::kGrow && c.new_balls.size() == 1) {
    const GVec3 p = c.new_balls.front();
    const auto& vec = table_.vectors();
    for (std::size_t u = 0; u < vec.size(); ++u) {
      const auto it = at_.find(p + vec[u].v);
      if (it == at_.end()) continue;
      const int other = it->second;
      bool already = false;
      for (const auto& s : c.new_struts) already = already || s.b == other || s.a == other;
      if (already) continue;
      // Strut from `other` to the new ball: the vector is -v_u.
      const auto back = table_.find(-vec[u].v);
      if (!back) continue;
      const Change::NewStrut extra{other, -1, *back};
      if (strut_ok(extra)) c.new_struts.push_back(extra);
    }
  }

  // Removals keep the frame connected.
  if (!c.remove_struts.empty() || !c.remove_balls.empty()) {
    std::vector<int> reach;
    for (int s : c.remove_struts) {
      const StrutRec& r = struts_[static_cast<std::size_t>(s)];
      for (int e : {r.a, r.b})
        if (std::find(c.remove_balls.begin(), c.remove_balls.end(), e) == c.remove_balls.end() &&
            std::find(reach.begin(), reach.end(), e) == reach.end())
          reach.push_back(e);
    }
    // A ball left with no strut is disconnected.
    for (int b : reach) {
      std::size_t left = balls_[static_cast<std::size_t>(b)].struts.size();
      for (int s : c.remove_struts) {
        const StrutRec& r = struts_[static_cast<std::size_t>(s)];
        left -= (r.a == b) + (r.b == b);
      }
      if (left == 0) return false;
    }
    if (!connected_without(c.remove_balls, c.remove_struts, reach)) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Proposals

std::optional<Change> WorkFrame::propose(MoveKind kind, Rng& rng) {
  Change c;
  c.kind = kind;
  const auto& vec = table_.vectors();
  switch (kind) {
    case MoveKind::kSplit: {
      if (alive_struts_.empty()) return std::nullopt;
      const StrutRec& s = struts_[static_cast<std::size_t>(random_strut(rng))];
      const BallRec& a = balls_[static_cast<std::size_t>(s.a)];
      const BallRec& b = balls_[static_cast<std::size_t>(s.b)];
      const auto t = table_.find(b.pos - a.pos);
      if (!t) return std::nullopt;
      const auto& options = table_.splits(*t);
      if (options.empty()) return std::nullopt;
      const auto [j, k] = options[rng.below(options.size())];
      c.new_balls.push_back(a.pos + vec[static_cast<std::size_t>(j)].v);
      c.new_struts.push_back({s.a, -1, j});
      c.new_struts.push_back({-1, s.b, k});
      return c;
    }
    case MoveKind::kMerge: {
      const int id = random_ball(rng);
      const BallRec& a = balls_[static_cast<std::size_t>(id)];
      if (a.struts.size() < 2) return std::nullopt;
      const std::size_t i = rng.below(a.struts.size());
      std::size_t j = rng.below(a.struts.size() - 1);
      if (j >= i) ++j;
      const auto other = [&](int s) {
        const StrutRec& r = struts_[static_cast<std::size_t>(s)];
        return r.a == id ? r.b : r.a;
      };
      const int n1 = other(a.struts[i]), n2 = other(a.struts[j]);
      const auto t = table_.find(balls_[static_cast<std::size_t>(n2)].pos - balls_[static_cast<std::size_t>(n1)].pos);
      if (!t) return std::nullopt;
      c.new_struts.push_back({n1, n2, *t});
      return c;
    }
    case MoveKind::kBridge: {
      const int id = random_ball(rng);
      const int t = static_cast<int>(rng.below(vec.size()));
      const auto it = at_.find(balls_[static_cast<std::size_t>(id)].pos + vec[static_cast<std::size_t>(t)].v);
      if (it == at_.end()) return std::nullopt;
      c.new_struts.push_back({id, it->second, t});
      return c;
    }
    case MoveKind::kKill: {
      const int id = random_ball(rng);
      c.remove_struts = balls_[static_cast<std::size_t>(id)].struts;
      c.remove_balls.push_back(id);
      return c;
    }
    case MoveKind::kGrow: {
      const int id = random_ball(rng);
      const int t = static_cast<int>(rng.below(vec.size()));
      const BallRec& a = balls_[static_cast<std::size_t>(id)];
      if ((a.holes >> vec[static_cast<std::size_t>(t)].hole) & 1) return std::nullopt;
      c.new_balls.push_back(a.pos + vec[static_cast<std::size_t>(t)].v);
      c.new_struts.push_back({id, -1, t});
      return c;
    }
    case MoveKind::kUnlink: {
      if (alive_struts_.empty()) return std::nullopt;
      c.remove_struts.push_back(random_strut(rng));
      return c;
    }
    case MoveKind::kCount: break;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Output and checks

Frame WorkFrame::to_frame() const {
  Frame f;
  f.transform = transform_;
  f.geometry = geometry_;
  f.free_region = free_spec_;
  std::vector<int> order = alive_balls_;
  std::sort(order.begin(), order.end(), [&](int x, int y) { return balls_[static_cast<std::size_t>(x)].pos < balls_[static_cast<std::size_t>(y)].pos; });
  std::vector<int> new_id(balls_.size(), -1);
  for (int id : order) new_id[static_cast<std::size_t>(id)] = f.add_ball(balls_[static_cast<std::size_t>(id)].pos);
  std::vector<std::pair<int, int>> pairs;
  for (int s : alive_struts_) {
    const StrutRec& r = struts_[static_cast<std::size_t>(s)];
    int a = new_id[static_cast<std::size_t>(r.a)], b = new_id[static_cast<std::size_t>(r.b)];
    if (b < a) std::swap(a, b);
    pairs.emplace_back(a, b);
  }
  std::sort(pairs.begin(), pairs.end());
  for (auto [a, b] : pairs) f.add_strut(a, b);
  return f;
}

std::vector<std::string> WorkFrame::check_invariants() const {
  std::vector<std::string> out;
  Sums s;
  for (int id : alive_balls_) {
    const BallRec& b = balls_[static_cast<std::size_t>(id)];
    if (!b.alive) out.push_back(fmt::format("ball {} listed alive but is dead", id));
    std::uint64_t holes_seen = 0;
    for (int st : b.struts) {
      const StrutRec& r = struts_[static_cast<std::size_t>(st)];
      if (!r.alive) out.push_back(fmt::format("ball {} lists dead strut {}", id, st));
      const int h = r.a == id ? r.hole_a : r.hole_b;
      if ((holes_seen >> h) & 1) out.push_back(fmt::format("ball {} uses hole {} twice", id, h));
      holes_seen |= std::uint64_t{1} << h;
    }
    if (holes_seen != b.holes) out.push_back(fmt::format("ball {} hole mask out of date", id));
    if (std::abs(b.reg - ball_reg(b)) > 1e-12) out.push_back(fmt::format("ball {} regularity out of date", id));
    s.balls += 1;
    s.reg += ball_reg(b);
    s.val += valence_term(b.struts.size());
    s.node += node_cost(b.mm);
    if (!index_.contains(id)) out.push_back(fmt::format("ball {} missing from the collision index", id));
  }
  for (int id : alive_struts_) {
    const StrutRec& r = struts_[static_cast<std::size_t>(id)];
    const auto m = match_strut(balls_[static_cast<std::size_t>(r.b)].pos - balls_[static_cast<std::size_t>(r.a)].pos);
    if (!m || m->hole != r.hole_a) out.push_back(fmt::format("strut {} is not the Zome strut its holes say", id));
    s.struts += 1;
  }
  if (index_.size() != alive_balls_.size() + alive_struts_.size()) out.push_back("collision index holds stale parts");
  if (at_.size() != alive_balls_.size()) out.push_back("position map holds stale balls");
  for (std::size_t q = 0; q < owner_.size(); ++q) {
    double best = std::numeric_limits<double>::infinity();
    for (int id : alive_balls_) best = std::min(best, (samples_.points[q] - balls_[static_cast<std::size_t>(id)].mm).norm());
    if (std::abs(best - d_[q]) > 1e-9) out.push_back(fmt::format("sample {} nearest distance {} but is {}", q, d_[q], best));
    s.dist += distance_cost(best, L_);
  }
  const auto close = [](double x, double y) { return std::abs(x - y) <= 1e-7 * std::max(1.0, std::abs(y)); };
  if (!close(sums_.dist, s.dist)) out.push_back(fmt::format("distance sum {} but is {}", sums_.dist, s.dist));
  if (!close(sums_.reg, s.reg)) out.push_back(fmt::format("regularity sum {} but is {}", sums_.reg, s.reg));
  if (!close(sums_.val, s.val)) out.push_back(fmt::format("valence sum {} but is {}", sums_.val, s.val));
  if (!close(sums_.node, s.node)) out.push_back(fmt::format("node distance sum {} but is {}", sums_.node, s.node));
  if (sums_.balls != s.balls || sums_.struts != s.struts) out.push_back("part counts out of date");
  return out;
}

}  // namespace zomefab::detail
