#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include "zomefab/graph_cut.hpp"
#include "zomefab/partition.hpp"

namespace zomefab {

namespace {

using Tris = std::vector<int>;  // a set of triangles, ascending

// The triangle graph and the costs shared by the first cut and the constraint loop.
struct Surface {
  const TriangleMesh& mesh;
  const std::vector<PegLanding>& landings;
  const PartitionOptions& o;
  std::vector<Eigen::Vector3d> centroid, normal;
  std::vector<double> area;
  std::vector<std::array<int, 2>> edges;  // triangle pairs sharing an edge
  std::vector<double> edge_length, edge_weight;
  std::vector<std::vector<std::pair<int, int>>> adjacent;  // per triangle: (neighbour, edge)
  std::vector<int> landing_triangle;                       // per landing
  std::vector<std::vector<int>> landings_at;               // per triangle: landings hitting it

  Surface(const TriangleMesh& m, const std::vector<PegLanding>& l, const PartitionOptions& opt) : mesh(m), landings(l), o(opt) {
    const std::size_t nt = mesh.triangles.size();
    centroid.resize(nt), normal.resize(nt), area.resize(nt), adjacent.resize(nt), landings_at.resize(nt);
    for (std::size_t t = 0; t < nt; ++t) {
      const Eigen::Vector3d& a = vertex(t, 0);
      const Eigen::Vector3d& b = vertex(t, 1);
      const Eigen::Vector3d& c = vertex(t, 2);
      centroid[t] = (a + b + c) / 3;
      const Eigen::Vector3d n = (b - a).cross(c - a);
      area[t] = 0.5 * n.norm();
      normal[t] = area[t] > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    }
    // Seams: per mm of edge, cheapest across sharp creases (the dihedral's cosine near -1).
    std::map<std::pair<int, int>, int> first;
    for (std::size_t t = 0; t < nt; ++t)
      for (std::size_t e = 0; e < 3; ++e) {
        const int u = mesh.triangles[t][e], v = mesh.triangles[t][(e + 1) % 3];
        const auto [it, fresh] = first.emplace(std::minmax(u, v), static_cast<int>(t));
        if (fresh) continue;
        const int s = it->second;
        const double len = (mesh.vertices[static_cast<std::size_t>(u)] - mesh.vertices[static_cast<std::size_t>(v)]).norm();
        const double flatness = 0.5 * (1 + normal[t].dot(normal[static_cast<std::size_t>(s)]));
        const int id = static_cast<int>(edges.size());
        edges.push_back({s, static_cast<int>(t)});
        edge_length.push_back(len);
        edge_weight.push_back(o.smooth_weight * len * (o.crease_floor + flatness));
        adjacent[static_cast<std::size_t>(s)].emplace_back(static_cast<int>(t), id);
        adjacent[t].emplace_back(s, id);
      }
    landing_triangle.resize(landings.size());
    for (std::size_t l = 0; l < landings.size(); ++l) {
      landing_triangle[l] = resolve_landing_triangle(landings[l]);
      landings_at[static_cast<std::size_t>(landing_triangle[l])].push_back(static_cast<int>(l));
    }
  }

  const Eigen::Vector3d& vertex(std::size_t t, std::size_t c) const {
    return mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][c])];
  }
  std::size_t size() const { return mesh.triangles.size(); }

  // The landing's own triangle when it is given and the point lies on it (a landing computed
  // on another mesh would name an unrelated triangle), else the nearest by centroid.
  int resolve_landing_triangle(const PegLanding& l) const {
    if (l.triangle >= 0 && static_cast<std::size_t>(l.triangle) < size()) {
      const auto t = static_cast<std::size_t>(l.triangle);
      Eigen::AlignedBox3d box;
      for (std::size_t c = 0; c < 3; ++c) box.extend(vertex(t, c));
      const double slack = 1e-6 * box.diagonal().norm() + 1e-6;
      if ((box.min().array() - slack <= l.point.array()).all() && (l.point.array() <= box.max().array() + slack).all())
        return l.triangle;
    }
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < size(); ++t) {
      const double d = (centroid[t] - l.point).squaredNorm();
      if (d < best_d) best_d = d, best = static_cast<int>(t);
    }
    return best;
  }

  // Data cost, paper Eq. 7: -ω log P(p|t) with P = 1/d, d the distance from the triangle to the
  // label's landing point; weighted by the triangle's area so that it does not depend on the
  // tessellation.
  double data_cost(std::size_t t, std::size_t l) const {
    return o.data_weight * area[t] * std::log(std::max(1.0, (landings[l].point - centroid[t]).norm()));
  }

  TriangleMesh patch(const Tris& tris, bool with_triangles = true) const {
    TriangleMesh m;
    std::map<int, int> index;
    for (int t : tris)
      for (int v : mesh.triangles[static_cast<std::size_t>(t)])
        if (index.emplace(v, 0).second) {}
    for (auto& [v, i] : index) {
      i = static_cast<int>(m.vertices.size());
      m.vertices.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
    }
    if (with_triangles)
      for (int t : tris) {
        const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        m.triangles.push_back({index[tri[0]], index[tri[1]], index[tri[2]]});
      }
    return m;
  }

  double area_of(const Tris& tris) const {
    double a = 0;
    for (int t : tris) a += area[static_cast<std::size_t>(t)];
    return a;
  }
};

// Pieces by label (landing index): each label's triangles, ascending.
std::map<int, Tris> pieces_of(const std::vector<int>& label) {
  std::map<int, Tris> p;
  for (std::size_t t = 0; t < label.size(); ++t) p[label[t]].push_back(static_cast<int>(t));
  return p;
}

// Edge-connected components of `tris` (each ascending, in order of their lowest triangle).
std::vector<Tris> components(const Surface& s, const Tris& tris, std::vector<int>& scratch) {
  for (int t : tris) scratch[static_cast<std::size_t>(t)] = -2;  // in the set, unvisited
  std::vector<Tris> out;
  for (int seed : tris) {
    if (scratch[static_cast<std::size_t>(seed)] != -2) continue;
    Tris comp{seed};
    scratch[static_cast<std::size_t>(seed)] = static_cast<int>(out.size());
    for (std::size_t i = 0; i < comp.size(); ++i)
      for (const auto& [nb, e] : s.adjacent[static_cast<std::size_t>(comp[i])])
        if (scratch[static_cast<std::size_t>(nb)] == -2) {
          scratch[static_cast<std::size_t>(nb)] = static_cast<int>(out.size());
          comp.push_back(nb);
        }
    std::sort(comp.begin(), comp.end());
    out.push_back(std::move(comp));
  }
  for (int t : tris) scratch[static_cast<std::size_t>(t)] = -1;
  return out;
}

// Shared seam length from `tris` to each other label, by label.
std::map<int, double> seams_from(const Surface& s, const Tris& tris, const std::vector<int>& label, const std::vector<char>* only = nullptr) {
  std::map<int, double> seam;
  const int own = label[static_cast<std::size_t>(tris.front())];
  for (int t : tris)
    for (const auto& [nb, e] : s.adjacent[static_cast<std::size_t>(t)]) {
      const int m = label[static_cast<std::size_t>(nb)];
      if (m == own || (only && !(*only)[static_cast<std::size_t>(nb)])) continue;
      seam[m] += s.edge_length[static_cast<std::size_t>(e)];
    }
  return seam;
}

// The constraint loop's state and its fit tests (cached by triangle set: most pieces do not
// change from one round to the next).
class Constrainer {
 public:
  Constrainer(const Surface& s, std::vector<int>& label) : s_(s), label_(label), scratch_(s.size(), -1) {
    if (s.o.printer) {
      shrunk_ = *s.o.printer;
      shrunk_->build_mm -= Eigen::Vector3d::Constant(2 * s.o.solid_growth_mm);
      const Eigen::Vector3d room = shrunk_->build_mm - Eigen::Vector3d(2, 2, 1) * s.o.orientation.margin_mm;
      room_diagonal_ = room.norm();
    }
  }

  bool has_printer() const { return shrunk_.has_value(); }
  const Printer& shrunk() const { return *shrunk_; }

  // Conservative and cheaper than the full orientation search: the same search on the patch's
  // vertices alone (no faces, so no support to sum and no face-normal candidates). Its
  // candidates are a subset of best_print_orientation's on the patch, computed the same way,
  // so a patch that fits here fits there.
  bool fits(const Tris& tris) {
    if (!shrunk_) return true;
    const auto it = cover_cache_.find(tris);
    const bool cover = it != cover_cache_.end() ? it->second : cover_cache_.emplace(tris, coverable(tris)).first->second;
    return cover && fits_printer(tris);
  }
  // The printer alone (no coverable test).
  bool fits_printer(const Tris& tris) {
    if (!shrunk_) return true;
    const auto it = fit_cache_.find(tris);
    if (it != fit_cache_.end()) return it->second;
    const bool ok = fits_printer_uncached(tris);
    fit_cache_.emplace(tris, ok);
    return ok;
  }
  bool fits_printer_uncached(const Tris& tris) const {
    bool ok = true;
    // No orientation fits when some extent exceeds the room's diagonal (a cheap reject).
    const TriangleMesh cloud = s_.patch(tris, false);
    for (int a = 0; a < 3 && ok; ++a) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& v : cloud.vertices) lo = std::min(lo, v[a]), hi = std::max(hi, v[a]);
      ok = hi - lo <= room_diagonal_;
    }
    if (ok) ok = best_print_orientation(cloud, *shrunk_, s_.o.orientation).fits;
    return ok;
  }

  // Fills the caches fits() and orientation() read for these patches (each `others[k]` the
  // neighbour `joins[k]` was made with), the searches side by side: first whether each join is
  // coverable and fits, then the orientations of the joins that do and of their neighbours. What
  // a cache holds already is kept (merge_small forces some entries), so the answers are the ones
  // the calls would compute one by one. Patches are independent; the caches are written after.
  void warm_merge_caches(const std::vector<Tris>& joins, const std::vector<const Tris*>& others) {
    if (!shrunk_ || joins.size() < 2) return;
    const std::size_t n = joins.size();
    std::vector<std::optional<bool>> cover(n), fit(n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
      if (!cover_cache_.count(joins[k])) cover[k] = coverable(joins[k]);
      if (!fit_cache_.count(joins[k])) fit[k] = fits_printer_uncached(joins[k]);
    });
    for (std::size_t k = 0; k < n; ++k) {
      if (cover[k]) cover_cache_.emplace(joins[k], *cover[k]);
      if (fit[k]) fit_cache_.emplace(joins[k], *fit[k]);
    }
    std::vector<const Tris*> wanted;
    for (std::size_t k = 0; k < n; ++k) {
      if (!(cover_cache_.at(joins[k]) && fit_cache_.at(joins[k]))) continue;
      for (const Tris* t : {&joins[k], others[k]})
        if (!orient_cache_.count(*t) && std::find_if(wanted.begin(), wanted.end(), [&](const Tris* w) { return *w == *t; }) == wanted.end())
          wanted.push_back(t);
    }
    std::vector<std::optional<PrintOrientation>> found(wanted.size());
    tbb::parallel_for(std::size_t{0}, wanted.size(), [&](std::size_t k) {
      found[k] = best_print_orientation(s_.patch(*wanted[k]), *shrunk_, s_.o.orientation);
    });
    for (std::size_t k = 0; k < wanted.size(); ++k) orient_cache_.emplace(*wanted[k], std::move(*found[k]));
  }

  // Whether the patch can slide on along one push: some direction w (the area-weighted mean
  // normal or one of 26 spread directions) that no part of it faces away from (n·w >= -sin of
  // max_normal_spread_deg - 90°, but for 1 % of the area: noise, tiny folds). A cap, a thimble
  // over a horn, a sock over a leg pass; a patch wrapping around a limb from one side fails:
  // no push puts it on over the frame inside. Drives splits and merges like the printer's fit;
  // not itself a failure at the end.
  // The directions a patch is tested along: its area-weighted mean normal and 26 spread ones.
  std::vector<Eigen::Vector3d> push_directions(const Tris& tris, double& total) const {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    total = 0;
    for (int t : tris) mean += s_.area[static_cast<std::size_t>(t)] * s_.normal[static_cast<std::size_t>(t)], total += s_.area[static_cast<std::size_t>(t)];
    std::vector<Eigen::Vector3d> dirs;
    if (mean.norm() > 1e-9 * std::max(total, 1e-300)) dirs.push_back(mean.normalized());
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (x || y || z) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
    return dirs;
  }
  // Whether the patch's normals (but 1 % of its `total` area) all face within
  // max_normal_spread_deg of `w`.
  bool faces_along(const Tris& tris, const Eigen::Vector3d& w, double total) const {
    const double limit = std::cos(s_.o.max_normal_spread_deg * 3.14159265358979323846 / 180);
    double away = 0;
    for (int t : tris) {
      if (s_.normal[static_cast<std::size_t>(t)].dot(w) < limit) away += s_.area[static_cast<std::size_t>(t)];
      if (away > 0.01 * total) return false;
    }
    return true;
  }
  bool coverable(const Tris& tris) const {
    if (!(s_.o.max_normal_spread_deg > 0)) return true;
    double total = 0;
    const std::vector<Eigen::Vector3d> dirs = push_directions(tris, total);
    const bool normals = std::any_of(dirs.begin(), dirs.end(), [&](const Eigen::Vector3d& w) { return faces_along(tris, w, total); });
    return normals && passes_frame(tris);
  }
  // Whether one of the landings the patch holds gives a peg direction it slides on along: the
  // hole's push direction that its normals (but 1 %) face and that takes it past the frame.
  // The pegs are placed along such a direction (connect.hpp), so a join that has none would
  // leave a piece glued on without a peg. True without a frame, and for patches whose landings
  // have no hole (loose parts: glued anyway). frame_directions[h] is taken as hole h's push
  // direction (build_job gives the 62 in hole order).
  bool has_peg_direction(const Tris& tris) {
    if (!s_.o.passes_frame || s_.o.frame_directions.empty() || !(s_.o.max_normal_spread_deg > 0)) return true;
    const auto it = peg_cache_.find(tris);
    if (it != peg_cache_.end()) return it->second;
    std::set<int> holes;
    bool any_landing = false;
    for (int t : tris)
      for (int l : s_.landings_at[static_cast<std::size_t>(t)]) {
        any_landing = true;
        const int h = s_.landings[static_cast<std::size_t>(l)].hole;
        if (h >= 0 && h < static_cast<int>(s_.o.frame_directions.size())) holes.insert(h);
      }
    bool ok = any_landing && holes.empty();
    const double total = s_.area_of(tris);
    std::vector<Eigen::Vector3d> inner;
    for (auto h = holes.begin(); !ok && h != holes.end(); ++h) {
      const Eigen::Vector3d& w = s_.o.frame_directions[static_cast<std::size_t>(*h)];
      if (!faces_along(tris, w, total)) continue;
      if (inner.empty()) inner = inner_points(tris);
      ok = s_.o.passes_frame(inner, w);
    }
    peg_cache_.emplace(tris, ok);
    return ok;
  }
  // The inner face's points: a shell thickness below each triangle's centroid, at most ~4,000.
  std::vector<Eigen::Vector3d> inner_points(const Tris& tris) const {
    std::vector<Eigen::Vector3d> inner;
    const std::size_t stride = std::max<std::size_t>(1, tris.size() / 4000);
    for (std::size_t k = 0; k < tris.size(); k += stride) {
      const auto t = static_cast<std::size_t>(tris[k]);
      inner.push_back(s_.centroid[t] - s_.o.solid_growth_mm * s_.normal[t]);
    }
    return inner;
  }
  // Whether some direction (of the normal test's 27 or frame_directions) takes the patch past
  // the frame (true when no frame is given).
  bool passes_frame(const Tris& tris) const {
    if (!s_.o.passes_frame || !(s_.o.max_normal_spread_deg > 0)) return true;
    double total = 0;
    const std::vector<Eigen::Vector3d> dirs = push_directions(tris, total);
    // The frame: the inner face's points moved out along some direction miss it.
    const std::vector<Eigen::Vector3d> inner = inner_points(tris);
    for (const Eigen::Vector3d& w : dirs)
      if (s_.o.passes_frame(inner, w)) return true;
    for (const Eigen::Vector3d& w : s_.o.frame_directions)
      if (s_.o.passes_frame(inner, w)) return true;
    return false;
  }

  // The full search (support area counted): for choosing among splits and merges and for the output.
  const PrintOrientation& orientation(const Tris& tris) {
    auto it = orient_cache_.find(tris);
    if (it == orient_cache_.end())
      it = orient_cache_.emplace(tris, best_print_orientation(s_.patch(tris), *shrunk_, s_.o.orientation)).first;
    return it->second;
  }

  // (a) Each label keeps the component holding its landing triangle; another component goes to
  // a landing whose triangle it holds (a new piece), else into the settled neighbour with the
  // longest shared seam. Returns whether a label changed; `stranded` gets triangles no landing
  // can reach (a part of the surface without landings).
  bool repair_connectivity(std::vector<int>* stranded = nullptr) {
    bool changed = false;
    std::vector<char> settled(s_.size(), 0);
    std::vector<Tris> orphans;
    for (const auto& [l, tris] : pieces_of(label_)) {
      const int own = s_.landing_triangle[static_cast<std::size_t>(l)];
      for (Tris& comp : components(s_, tris, scratch_)) {
        if (std::binary_search(comp.begin(), comp.end(), own)) {
          for (int t : comp) settled[static_cast<std::size_t>(t)] = 1;
        } else {
          orphans.push_back(std::move(comp));
        }
      }
    }
    std::vector<Tris> unplaced;
    for (Tris& comp : orphans) {
      // A landing hitting this component cannot be in use: its triangle is labelled otherwise.
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      double a = 0;
      for (int t : comp) c += s_.area[static_cast<std::size_t>(t)] * s_.centroid[static_cast<std::size_t>(t)], a += s_.area[static_cast<std::size_t>(t)];
      if (a > 0) c /= a;
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int t : comp)
        for (int l : s_.landings_at[static_cast<std::size_t>(t)]) {
          const double d = (s_.landings[static_cast<std::size_t>(l)].point - c).squaredNorm();
          if (d < best_d || (d == best_d && l < best)) best_d = d, best = l;
        }
      if (best < 0) {
        unplaced.push_back(std::move(comp));
        continue;
      }
      for (int t : comp) label_[static_cast<std::size_t>(t)] = best, settled[static_cast<std::size_t>(t)] = 1;
      changed = true;
    }
    // Merge the rest into settled neighbours; a component touching only unsettled ones waits
    // for a later pass.
    for (bool progress = true; progress && !unplaced.empty();) {
      progress = false;
      std::vector<Tris> still;
      for (Tris& comp : unplaced) {
        const auto seam = seams_from(s_, comp, label_, &settled);
        int best = -1;
        double longest = 0;
        for (const auto& [m, len] : seam)
          if (len > longest) longest = len, best = m;
        if (best < 0) {
          still.push_back(std::move(comp));
          continue;
        }
        for (int t : comp) label_[static_cast<std::size_t>(t)] = best, settled[static_cast<std::size_t>(t)] = 1;
        changed = progress = true;
      }
      unplaced = std::move(still);
    }
    if (stranded)
      for (const Tris& comp : unplaced) stranded->insert(stranded->end(), comp.begin(), comp.end());
    return changed;
  }

  // Re-labels the region `tris` by alpha-expansion over `labels` (data cost as the first cut,
  // seams inside, and the seams to the triangles outside as data), with `fixed` triangles held
  // on their labels. Writes into `out` (per triangle of `tris`). False if the cut failed.
  bool relabel_region(const Tris& tris, const std::vector<int>& labels, const std::vector<std::pair<int, int>>& fixed, std::vector<int>& out) {
    std::map<int, int> local;
    for (std::size_t i = 0; i < tris.size(); ++i) local[tris[i]] = static_cast<int>(i);
    LabelingProblem p;
    p.nodes = static_cast<int>(tris.size());
    p.labels = static_cast<int>(labels.size());
    p.data.resize(tris.size());
    std::map<int, int> fixed_label;
    for (const auto& [t, l] : fixed) fixed_label[t] = l;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const auto t = static_cast<std::size_t>(tris[i]);
      const auto f = fixed_label.find(tris[i]);
      for (std::size_t j = 0; j < labels.size(); ++j) {
        if (f != fixed_label.end() && f->second != labels[j]) continue;
        double cost = s_.data_cost(t, static_cast<std::size_t>(labels[j]));
        for (const auto& [nb, e] : s_.adjacent[t])
          if (!local.count(nb) && label_[static_cast<std::size_t>(nb)] != labels[j]) cost += s_.edge_weight[static_cast<std::size_t>(e)];
        p.data[i].emplace_back(static_cast<int>(j), cost);
      }
      for (const auto& [nb, e] : s_.adjacent[t]) {
        const auto it = local.find(nb);
        if (it == local.end() || nb < tris[i]) continue;
        p.edges.push_back({static_cast<int>(i), it->second});
        p.edge_weight.push_back(s_.edge_weight[static_cast<std::size_t>(e)]);
      }
    }
    const auto r = alpha_expansion(p);
    if (!r) return false;
    out.resize(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) out[i] = labels[static_cast<std::size_t>(r->label[i])];
    return true;
  }

  // (b) Splits the pieces that do not fit. Returns whether a label changed.
  bool split_oversized() {
    if (!shrunk_) return false;
    bool changed = false;
    for (const auto& [l, tris] : pieces_of(label_)) {
      if (fits(tris)) continue;
      std::vector<int> inside;
      for (int t : tris)
        for (int m : s_.landings_at[static_cast<std::size_t>(t)]) inside.push_back(m);
      std::sort(inside.begin(), inside.end());
      std::vector<int> result;
      if (inside.size() < 2 || !best_split(tris, inside, result)) {
        // No two landings to split between: give part of the piece to its neighbours (which
        // may then split in turn).
        std::vector<int> labels{l};
        for (const auto& [m, len] : seams_from(s_, tris, label_)) labels.push_back(m);
        if (labels.size() < 2 ||
            !relabel_region(tris, labels, {{s_.landing_triangle[static_cast<std::size_t>(l)], l}}, result))
          continue;
      }
      for (std::size_t i = 0; i < tris.size(); ++i) {
        int& cur = label_[static_cast<std::size_t>(tris[i])];
        if (cur != result[i]) cur = result[i], changed = true;
      }
    }
    return changed;
  }

  // (c) Merges pieces below the minimum area into the neighbour that still fits with the least
  // added support (ties: the longest seam), smallest first. Returns whether a label changed.
  bool merge_small() {
    bool changed = false;
    auto pieces = pieces_of(label_);
    std::vector<std::pair<double, int>> small;
    for (const auto& [l, tris] : pieces) {
      const double a = s_.area_of(tris);
      if (a < s_.o.min_piece_area_mm2) small.emplace_back(a, l);
    }
    std::sort(small.begin(), small.end());
    for (const auto& [a, l] : small) {
      const auto here = pieces.find(l);
      if (here == pieces.end() || s_.area_of(here->second) >= s_.o.min_piece_area_mm2) continue;
      int best = -1;
      double best_cost = std::numeric_limits<double>::infinity(), best_seam = 0;
      Tris best_union;
      // A neighbour that stays coverable first; else one that only still fits the printer (a
      // small piece is worse than a piece that is harder to put on).
      const std::map<int, double> seams = seams_from(s_, here->second, label_);
      {
        // The first pass's searches, side by side (8 s on one core at max-planck 1 m).
        std::vector<Tris> joins;
        std::vector<const Tris*> others;
        for (const auto& [m, len] : seams) {
          const Tris& other = pieces.at(m);
          joins.emplace_back();
          std::merge(here->second.begin(), here->second.end(), other.begin(), other.end(), std::back_inserter(joins.back()));
          others.push_back(&other);
        }
        warm_merge_caches(joins, others);
      }
      for (int pass = 0; pass < 2 && best < 0; ++pass)
        for (const auto& [m, len] : seams) {
          const Tris& other = pieces.at(m);
          Tris joined;
          std::merge(here->second.begin(), here->second.end(), other.begin(), other.end(), std::back_inserter(joined));
          // The frame is not waived: a piece no push takes off cannot be put on at all.
          if (pass == 0 ? !fits(joined) : !fits_printer(joined)) continue;
          if (pass == 1 && !passes_frame(joined)) {
            if (std::getenv("ZOMEFAB_DEBUG_PARTITION")) fmt::print(stderr, "partition: merge of {} into {} refused: the frame holds it\n", l, m);
            continue;
          }
          const double cost = shrunk_ ? orientation(joined).support_area_mm2 - orientation(other).support_area_mm2 : 0;
          if (cost < best_cost - 1e-6 || (cost <= best_cost + 1e-6 && len > best_seam))
            best = m, best_cost = cost, best_seam = len, best_union = std::move(joined);
        }
      if (best < 0) continue;
      // A merge that only fits the printer is accepted as coverable, or the next round would
      // split it again (measured: homer at 400 mm never settled).
      cover_cache_[best_union] = true;
      for (int t : here->second) label_[static_cast<std::size_t>(t)] = best;
      pieces.erase(here);
      pieces[best] = std::move(best_union);
      changed = true;
    }
    return changed;
  }

  // (d) Once the rounds settle: joins neighbouring pieces while the union still meets every
  // constraint (fits the printer, slides on along one push, passes the frame; connected, holds a
  // landing, larger than either), smallest piece first, into the neighbour with the longest
  // shared seam. The graph cut's label cost cannot do this: a piece's cost is a constant while
  // the data term grows with the area a join moves away from its landing, so at any size the
  // cut keeps pieces far below the build volume (spot at 300 mm: 19 pieces, the largest
  // 26,000 mm² where the bed takes 40,000; joined: 7). The pegs are placed on the final pieces
  // (connect.hpp), several to a large one, so a join loses no hold; but the assembly order is
  // not tested here, and large pieces can block each other (join_pieces is off by default).
  // Keeps the label whose landing is nearer the union's triangles (the data term). Returns the
  // number of joins.
  int merge_neighbours() {
    int joins = 0;
    auto pieces = pieces_of(label_);
    std::set<std::pair<int, int>> refused;  // (smaller, larger) label pairs whose union failed
    for (bool again = true; again;) {
      again = false;
      std::vector<std::pair<double, int>> order;
      for (const auto& [l, tris] : pieces) order.emplace_back(s_.area_of(tris), l);
      std::sort(order.begin(), order.end());
      for (const auto& [a, l] : order) {
        const Tris& here = pieces.at(l);
        int best = -1;
        double best_seam = 0;
        Tris best_union;
        for (const auto& [m, len] : seams_from(s_, here, label_)) {
          const auto key = std::minmax(l, m);
          if (refused.count(key)) continue;
          const Tris& other = pieces.at(m);
          Tris joined;
          std::merge(here.begin(), here.end(), other.begin(), other.end(), std::back_inserter(joined));
          if (!fits(joined) || !has_peg_direction(joined)) {
            refused.insert(key);
            continue;
          }
          if (len > best_seam) best = m, best_seam = len, best_union = std::move(joined);
        }
        if (best < 0) continue;
        double cost_l = 0, cost_m = 0;
        for (int t : best_union) {
          cost_l += s_.data_cost(static_cast<std::size_t>(t), static_cast<std::size_t>(l));
          cost_m += s_.data_cost(static_cast<std::size_t>(t), static_cast<std::size_t>(best));
        }
        const int keep = cost_l < cost_m ? l : best, gone = keep == l ? best : l;
        for (int t : pieces.at(gone)) label_[static_cast<std::size_t>(t)] = keep;
        pieces.erase(gone);
        pieces[keep] = std::move(best_union);
        // Pairs with the joined piece are tried anew: its union with a neighbour is a new patch.
        for (auto it = refused.begin(); it != refused.end();)
          it = (it->first == keep || it->second == keep || it->first == gone || it->second == gone) ? refused.erase(it) : std::next(it);
        ++joins;
        again = true;
        break;  // the order changed: start again from the smallest
      }
    }
    return joins;
  }

 private:
  // Two-label cuts between the landings of `inside` that lie farthest apart along each of the
  // piece's principal axes; the cut whose halves fit best (both, one, none), then with the
  // least support, then the cheapest seam, wins.
  bool best_split(const Tris& tris, const std::vector<int>& inside, std::vector<int>& result) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    double total = 0;
    for (int t : tris) mean += s_.area[static_cast<std::size_t>(t)] * s_.centroid[static_cast<std::size_t>(t)], total += s_.area[static_cast<std::size_t>(t)];
    mean /= std::max(total, 1e-300);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int t : tris) {
      const Eigen::Vector3d d = s_.centroid[static_cast<std::size_t>(t)] - mean;
      cov += s_.area[static_cast<std::size_t>(t)] * d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    std::set<std::pair<int, int>> tried;
    bool found = false;
    std::tuple<int, double, double> best_score{-1, 0, 0};
    for (int axis = 2; axis >= 0; --axis) {  // longest extent first
      const Eigen::Vector3d dir = eig.eigenvectors().col(axis);
      int lo = inside.front(), hi = inside.front();
      double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x;
      for (int m : inside) {
        const double x = s_.landings[static_cast<std::size_t>(m)].point.dot(dir);
        if (x < lo_x) lo_x = x, lo = m;
        if (x > hi_x) hi_x = x, hi = m;
      }
      if (lo == hi || s_.landing_triangle[static_cast<std::size_t>(lo)] == s_.landing_triangle[static_cast<std::size_t>(hi)] ||
          !tried.insert(std::minmax(lo, hi)).second)
        continue;
      std::vector<int> cut;
      if (!relabel_region(tris, {lo, hi},
                          {{s_.landing_triangle[static_cast<std::size_t>(lo)], lo}, {s_.landing_triangle[static_cast<std::size_t>(hi)], hi}}, cut))
        continue;
      Tris half[2];
      for (std::size_t i = 0; i < tris.size(); ++i) half[cut[i] == hi].push_back(tris[i]);
      if (half[0].empty() || half[1].empty()) continue;
      int fitting = 0;
      double support = 0;
      for (const Tris& h : half) {
        if (fits(h)) {
          ++fitting;
          support += orientation(h).support_area_mm2;
        }
      }
      double seam = 0;
      for (std::size_t i = 0; i < tris.size(); ++i)
        for (const auto& [nb, e] : s_.adjacent[static_cast<std::size_t>(tris[i])])
          if (nb > tris[i] && std::binary_search(tris.begin(), tris.end(), nb) &&
              std::binary_search(half[1].begin(), half[1].end(), nb) != (cut[i] == hi))
            seam += s_.edge_weight[static_cast<std::size_t>(e)];
      // Higher is better: more halves fitting, then less support, then a cheaper seam.
      const std::tuple<int, double, double> score{fitting, -support, -seam};
      if (!found || score > best_score) found = true, best_score = score, result = std::move(cut);
    }
    return found;
  }

  const Surface& s_;
  std::vector<int>& label_;
  std::vector<int> scratch_;
  std::optional<Printer> shrunk_;
  double room_diagonal_ = std::numeric_limits<double>::infinity();
  std::map<Tris, bool> fit_cache_;
  std::map<Tris, bool> cover_cache_;
  std::map<Tris, bool> peg_cache_;
  std::map<Tris, PrintOrientation> orient_cache_;
};

std::string landing_name(const PegLanding& l) { return fmt::format("ball {} hole {}", l.ball, l.hole); }

}  // namespace

Result<SurfacePartition> partition_surface(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                           const PartitionOptions& o) {
  if (landings.empty()) return make_error(ErrorCode::kInvalidArgument, "partition: no ball can take a peg (no landing points)");
  if (mesh.triangles.empty()) return make_error(ErrorCode::kInvalidMesh, "partition: the mesh has no triangles");
  if (o.candidates_per_triangle < 1) return make_error(ErrorCode::kInvalidArgument, "partition: candidates per triangle must be >= 1");
  if (!(o.solid_growth_mm >= 0) || !(o.min_piece_area_mm2 >= 0) || o.max_rounds < 0)
    return make_error(ErrorCode::kInvalidArgument, "partition: solid growth, minimum piece area and rounds must be >= 0");
  if (o.printer) {
    const Eigen::Vector3d room = o.printer->build_mm - Eigen::Vector3d::Constant(2 * o.solid_growth_mm) -
                                 Eigen::Vector3d(2, 2, 1) * o.orientation.margin_mm;
    if (!(room.minCoeff() > 0))
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("partition: printer '{}' ({}x{}x{} mm) leaves no room once 2 x {} mm of solid growth and "
                                    "the {} mm margins are taken off",
                                    o.printer->name, o.printer->build_mm.x(), o.printer->build_mm.y(), o.printer->build_mm.z(),
                                    o.solid_growth_mm, o.orientation.margin_mm));
  }
  const Surface s(mesh, landings, o);
  const std::size_t nt = s.size();

  LabelingProblem p;
  p.nodes = static_cast<int>(nt);
  p.labels = static_cast<int>(landings.size());
  p.data.resize(nt);
  // Each triangle may take its nearest few labels only.
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(o.candidates_per_triangle), landings.size());
  // The start: landings spread by farthest-point order, at least start_spacing_mm apart.
  std::vector<int> start;
  if (o.start_spacing_mm > 0) {
    std::vector<double> gap(landings.size(), std::numeric_limits<double>::infinity());
    int next = 0;
    while (next >= 0) {
      start.push_back(next);
      int far = -1;
      double far_d = o.start_spacing_mm;
      for (std::size_t l = 0; l < landings.size(); ++l) {
        gap[l] = std::min(gap[l], (landings[l].point - landings[static_cast<std::size_t>(next)].point).norm());
        if (gap[l] >= far_d) far_d = gap[l], far = static_cast<int>(l);
      }
      next = far;
    }
  }
  std::vector<std::pair<double, int>> near(landings.size());
  LabelingOptions lo;
  for (std::size_t t = 0; t < nt; ++t) {
    for (std::size_t l = 0; l < landings.size(); ++l) near[l] = {(landings[l].point - s.centroid[t]).squaredNorm(), static_cast<int>(l)};
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
    for (std::size_t i = 0; i < k; ++i) p.data[t].emplace_back(near[i].second, s.data_cost(t, static_cast<std::size_t>(near[i].second)));
    if (!start.empty()) {
      // The nearest start label is always a candidate, and the initial label.
      int best = start.front();
      for (int l : start)
        if ((landings[static_cast<std::size_t>(l)].point - s.centroid[t]).squaredNorm() <
            (landings[static_cast<std::size_t>(best)].point - s.centroid[t]).squaredNorm())
          best = l;
      if (std::none_of(p.data[t].begin(), p.data[t].end(), [&](const auto& c) { return c.first == best; }))
        p.data[t].emplace_back(best, s.data_cost(t, static_cast<std::size_t>(best)));
      lo.initial.push_back(best);
    }
  }
  p.edges = s.edges;
  p.edge_weight = s.edge_weight;
  if (o.label_cost > 0) p.label_cost.assign(landings.size(), o.label_cost);

  report(o.progress, "partition: graph cut", 0);
  if (o.on_graph_cut) o.on_graph_cut(p, lo);
  auto r = alpha_expansion(p, lo);
  if (!r) return r.error();
  std::vector<int> label = r->label;  // landing per triangle

  // The hard constraints: connectivity and landing triangle, printer fit, minimum area.
  Constrainer c(s, label);
  std::vector<int> stranded;
  SurfacePartition out;
  bool changed = true;
  for (; changed && out.rounds < o.max_rounds; ++out.rounds) {
    report(o.progress, "partition: pieces that fit", static_cast<double>(out.rounds) / o.max_rounds);
    changed = c.repair_connectivity();
    if (c.split_oversized()) {
      changed = true;
      c.repair_connectivity();
    }
    changed = c.merge_small() || changed;
  }
  if (o.join_pieces && o.max_rounds > 0 && !changed) out.joins = c.merge_neighbours();
  // A no-op unless max_rounds stopped the loop; it also finds the triangles no landing reaches.
  // With max_rounds = 0 the graph cut is returned as it is, its violations listed in problems.
  if (o.max_rounds > 0) c.repair_connectivity(&stranded);

  // Keep only the labels used, renumbered in order of first use.
  out.triangle_label = label;
  std::vector<int> remap(landings.size(), -1), landing_of;
  for (int& l : out.triangle_label) {
    if (remap[static_cast<std::size_t>(l)] < 0) {
      remap[static_cast<std::size_t>(l)] = static_cast<int>(out.labels.size());
      out.labels.push_back(landings[static_cast<std::size_t>(l)]);
      out.labels.back().triangle = s.landing_triangle[static_cast<std::size_t>(l)];
      landing_of.push_back(l);
    }
    l = remap[static_cast<std::size_t>(l)];
  }
  out.pieces = static_cast<int>(out.labels.size());
  for (std::size_t e = 0; e < s.edges.size(); ++e) {
    const auto [a, b] = s.edges[e];
    if (out.triangle_label[static_cast<std::size_t>(a)] != out.triangle_label[static_cast<std::size_t>(b)]) {
      out.seam_length_mm += s.edge_length[e];
      out.energy += s.edge_weight[e];
    }
  }
  for (std::size_t t = 0; t < nt; ++t) out.energy += s.data_cost(t, static_cast<std::size_t>(label[t]));
  out.energy += o.label_cost * out.pieces;

  std::vector<Tris> tris(out.labels.size());
  for (std::size_t t = 0; t < nt; ++t) tris[static_cast<std::size_t>(out.triangle_label[t])].push_back(static_cast<int>(t));
  std::vector<int> scratch(nt, -1);
  std::sort(stranded.begin(), stranded.end());
  const auto problem = [&](std::size_t i, const std::string& why) {
    out.problems.push_back(fmt::format("piece {} ({}): {}", i, landing_name(out.labels[i]), why));
  };
  for (std::size_t i = 0; i < tris.size(); ++i) {
    PartitionPiece piece;
    piece.triangles = static_cast<int>(tris[i].size());
    piece.area_mm2 = s.area_of(tris[i]);
    piece.landing_triangle = out.labels[i].triangle;
    // A separate part no landing reaches keeps a label but is reported once, below.
    Tris reached;
    for (int t : tris[i])
      if (!std::binary_search(stranded.begin(), stranded.end(), t)) reached.push_back(t);
    piece.connected = components(s, reached, scratch).size() == 1;
    if (c.has_printer()) {
      piece.orientation = c.orientation(tris[i]);
      piece.fits = piece.orientation.fits;
      out.support_area_mm2 += piece.orientation.support_area_mm2;
    } else {
      piece.orientation.fits = piece.fits = true;
    }
    const bool holds_landing = std::binary_search(tris[i].begin(), tris[i].end(), piece.landing_triangle);
    if (!piece.fits) {
      const Eigen::Vector3d room = c.shrunk().build_mm;
      problem(i, fmt::format("its {:.0f} mm² patch fits the build volume less 2 x {} mm ({:.0f} x {:.0f} x {:.0f} mm) in no "
                             "orientation tried (closest {:.0f} x {:.0f} x {:.0f} mm) and it cannot be split between landings",
                             piece.area_mm2, o.solid_growth_mm, room.x(), room.y(), room.z(), piece.orientation.extent_mm.x(),
                             piece.orientation.extent_mm.y(), piece.orientation.extent_mm.z()));
    }
    if (!piece.connected) problem(i, "its triangles form more than one connected patch");
    if (!holds_landing) problem(i, "it does not hold the triangle its peg lands on");
    if (piece.area_mm2 < o.min_piece_area_mm2)
      problem(i, fmt::format("{:.0f} mm² is below the minimum {:.0f} mm² and no neighbour can take it within the printer",
                             piece.area_mm2, o.min_piece_area_mm2));
    out.piece_info.push_back(std::move(piece));
  }
  if (!stranded.empty()) {
    // Stranded triangles touch no placed piece, so they are whole separate parts of the model
    // (teapot_newell's lid): the frame is one connected structure inside one part.
    const std::vector<Tris> parts = components(s, stranded, scratch);
    Eigen::AlignedBox3d largest;
    std::size_t most = 0;
    for (const Tris& part : parts) {
      if (part.size() <= most) continue;
      most = part.size();
      largest.setEmpty();
      for (int t : part)
        for (int k = 0; k < 3; ++k) largest.extend(s.vertex(static_cast<std::size_t>(t), static_cast<std::size_t>(k)));
    }
    const Eigen::Vector3d size = largest.sizes();
    out.problems.push_back(fmt::format(
        "{} triangles lie on {} separate part(s) of the model that no peg landing reaches (the largest {:.0f} x {:.0f} x {:.0f} mm): "
        "the frame fills one part; build a separate part (a lid, a loose piece) from a file of its own, or join it to the rest",
        stranded.size(), parts.size(), size.x(), size.y(), size.z()));
  }
  if (changed && o.max_rounds > 0)
    out.problems.push_back(fmt::format("the constraint loop stopped after {} rounds with pieces still changing", out.rounds));
  return out;
}

}  // namespace zomefab
