// The shell cut into pieces along the partition's labels (pieces.hpp). One of the two shell
// translation units with OpenVDB.
//
// With d the model's exact signed distance (shell/shell_band.hpp), the shell is s <= 0 for
// s = max(d, -t - d). Every band voxel knows its closest triangle (label L1, closest point q).
// Piece L1 gets max(s, r) at the voxel with a cut field r < 0 inside, and the label across the
// nearest cut (L2) gets max(s, kerf - r): the two values sum to the kerf at every voxel, so at
// most one piece is inside at any voxel. The cut field:
//  - near a seam of the surface labelling (within thickness + kerf + 4 voxels of q): minus the
//    distance from q to the nearest seam edge of L1's patch, + kerf/2: the cut is the seam swept
//    along the surface normal, through the thickness, as a maker would cut it; but at least the
//    first-order distance to the bisector of the two labels' surfaces, (d1 - d2) / |g1 - g2|
//    + kerf/2 (g the unit directions from the closest points): below a convex crease the two
//    sides' swept seams meet along the crease's bisector with no gap (measured: 1-6 crossing
//    neighbour pairs on bunny at 400 mm without this term, none with it);
//  - else, where a voxel is near the surface of another label (the two sides of a part thinner
//    than twice the shell), the bisector (d1 - d2)/2 + kerf/2 of the two surfaces, d2 the
//    distance to the nearest triangle of another label (propagated between neighbours as the
//    closest triangles are);
//  - else -t (interior of the piece: s decides).
// (The bisector alone is not a distance near a seam: at depth z its kerf level set lies
// sqrt(kerf^2 + 2 kerf z) from the seam, a 1 mm gap for a 0.2 mm kerf; measured in the tests.
// A fast-sweeping redistance of it was tried: neighbours then overlapped by up to 0.5 mm on bunny.)
// Before the fields, d moves where the model is thinner than min_feature (thin_features.hpp);
// each piece is then meshed (no adaptive merging near the cuts), cleaned of specks, slivers,
// crossings and mesher faults at mesh level (piece_cleanup.hpp), and its outer face snapped
// onto the input's planes (snap_to_input).
#include "zomefab/pieces.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <cstring>
#include <new>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <openvdb/tools/Morphology.h>

#include "mesh/cgal_cleanup.hpp"
#include "mesh/cgal_self_intersect.hpp"
#include "shell/piece_cleanup.hpp"
#include "shell/shell_band.hpp"
#include "shell/thin_features.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {

using detail::drop_specks;
using detail::drop_islands;
using detail::fill_voids;
using detail::fmt_mm;
using detail::remove_crossings;
using detail::repair_piece;
using detail::thin_feature_shift;
using detail::ThinFeatures;
using detail::Int32Tree;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;
using Clock = std::chrono::steady_clock;
using IndexLeaf = Int32Tree::LeafNodeType;

double piece_band_estimate(double area, double t, double h) { return area / (h * h) * detail::band_layers(t, h); }

// For every band voxel, the closest triangle whose label differs from that of its closest
// triangle, while d2 - d1 <= limit (index units); -1 elsewhere. Jacobi sweeps (deterministic).
int propagate_other_label(const openvdb::FloatTree& dist, const Int32Tree& closest, Int32Tree& other, const detail::IndexMesh& mesh,
                          const std::vector<int>& label, double limit, const ProgressFn& progress) {
  const double expected_sweeps = std::max(1.0, limit);  // a front moves about a voxel a sweep
  std::vector<const FloatLeaf*> dleaves;
  dist.getNodes(dleaves);
  std::vector<const IndexLeaf*> cleaves(dleaves.size());
  std::vector<IndexLeaf*> oleaves(dleaves.size());
  std::unordered_map<openvdb::Coord, std::size_t> leaf_of;
  for (std::size_t i = 0; i < dleaves.size(); ++i) {
    cleaves[i] = closest.probeConstLeaf(dleaves[i]->origin());
    oleaves[i] = other.probeLeaf(dleaves[i]->origin());
    leaf_of.emplace(dleaves[i]->origin(), i);
  }
  const auto ntri = static_cast<openvdb::Int32>(mesh.t->size());
  // First sweep: only leaves where labels meet (a leaf with two labels, or a neighbour leaf with
  // another); nothing else can find a triangle of another label among its neighbours.
  std::vector<int> lo(dleaves.size(), std::numeric_limits<int>::max()), hi(dleaves.size(), -1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dleaves.size()), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (!cleaves[i]) continue;
      for (auto it = dleaves[i]->cbeginValueOn(); it; ++it) {
        const openvdb::Int32 k = cleaves[i]->getValue(it.pos());
        if (k < 0 || k >= ntri) continue;
        lo[i] = std::min(lo[i], label[static_cast<std::size_t>(k)]);
        hi[i] = std::max(hi[i], label[static_cast<std::size_t>(k)]);
      }
    }
  });
  std::vector<char> todo(dleaves.size(), 0);
  for (std::size_t i = 0; i < dleaves.size(); ++i) {
    if (hi[i] < 0) continue;
    if (lo[i] != hi[i]) {
      todo[i] = 1;
      continue;
    }
    const openvdb::Coord o = dleaves[i]->origin();
    for (int dx = -8; dx <= 8 && !todo[i]; dx += 8)
      for (int dy = -8; dy <= 8 && !todo[i]; dy += 8)
        for (int dz = -8; dz <= 8 && !todo[i]; dz += 8) {
          auto f = leaf_of.find(o.offsetBy(dx, dy, dz));
          if (f != leaf_of.end() && hi[f->second] >= 0 && (lo[f->second] != lo[i] || hi[f->second] != hi[i])) todo[i] = 1;
        }
  }
  detail::IndexUpdates updates(dleaves.size());
  // The first sweep: every voxel of those leaves; then the neighbours of what changed (apply_sweep).
  detail::VoxelMasks visit(dleaves.size());
  for (std::size_t i = 0; i < dleaves.size(); ++i)
    if (todo[i]) visit[i] = dleaves[i]->getValueMask();
  int sweeps = 0;
  for (; sweeps < 400; ++sweeps) {
    report(progress, "cut: other labels", std::min(0.99, sweeps / expected_sweeps));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dleaves.size()), [&](const tbb::blocked_range<std::size_t>& range) {
      openvdb::tree::ValueAccessor<const Int32Tree, false> cacc(closest), oacc(other);
      std::vector<openvdb::Int32> tried;
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        updates[i].clear();
        if (!todo[i] || !cleaves[i] || !oleaves[i]) continue;
        for (auto it = visit[i].beginOn(); it; ++it) {
          const openvdb::Index off = it.pos();
          if (!dleaves[i]->isValueOn(off)) continue;
          const openvdb::Int32 k1 = cleaves[i]->getValue(off);
          if (k1 < 0 || k1 >= ntri) continue;
          const int l1 = label[static_cast<std::size_t>(k1)];
          const openvdb::Coord ijk = dleaves[i]->offsetToGlobalCoord(off);
          const Eigen::Vector3d p(ijk.x(), ijk.y(), ijk.z());
          const double d1 = std::sqrt(mesh.dist2(p, static_cast<std::size_t>(k1)));
          const openvdb::Int32 start = oleaves[i]->getValue(off);
          openvdb::Int32 best = start;
          tried.clear();
          double best_d2 = start >= 0 ? mesh.dist2(p, static_cast<std::size_t>(start)) : std::numeric_limits<double>::infinity();
          for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dz = -1; dz <= 1; ++dz) {
                const openvdb::Coord n = ijk.offsetBy(dx, dy, dz);
                for (int which = 0; which < 2; ++which) {
                  openvdb::Int32 k;
                  if (!(which == 0 ? cacc.probeValue(n, k) : oacc.probeValue(n, k))) continue;
                  if (k < 0 || k >= ntri || k == best || label[static_cast<std::size_t>(k)] == l1) continue;
                  if (std::find(tried.begin(), tried.end(), k) != tried.end()) continue;
                  tried.push_back(k);
                  const double q = mesh.dist2(p, static_cast<std::size_t>(k));
                  if (q < best_d2 * (1 - 1e-12)) best_d2 = q, best = k;
                }
              }
          if (best != start && std::sqrt(best_d2) - d1 <= limit) updates[i].emplace_back(off, best);
        }
      }
    });
    if (!detail::apply_sweep(oleaves, updates, leaf_of, todo, visit)) break;
  }
  return sweeps;
}

// Where a label's piece goes in the assembly order (options.label_rank; its index without).
int label_rank(const PieceCutOptions& o, int label) {
  return label >= 0 && static_cast<std::size_t>(label) < o.label_rank.size() ? o.label_rank[static_cast<std::size_t>(label)] : label;
}
// The steepest a cut leans from the surface normal towards an insertion direction: tan 60°, so
// it moves at most 1.73 shell thicknesses along the surface (the seam band reaches that far).
constexpr double kMaxWallTilt = 1.7320508075688772;

// Seam edges of the labelled surface (index space) in a hash grid: the nearest seam edge
// bounding a given label, within `reach`.
class SeamIndex {
 public:
  SeamIndex(const TriangleMesh& mesh, const detail::IndexMesh& index_mesh, const std::vector<int>& label, double reach)
      : reach_(reach), cell_(std::max(1.0, reach)) {
    std::map<std::pair<int, int>, int> first;  // edge -> first triangle (ordered: deterministic)
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      for (int e = 0; e < 3; ++e) {
        const int u = mesh.triangles[f][static_cast<std::size_t>(e)], w = mesh.triangles[f][static_cast<std::size_t>((e + 1) % 3)];
        const auto [it, fresh] = first.emplace(std::minmax(u, w), static_cast<int>(f));
        if (fresh) continue;
        const int a = label[static_cast<std::size_t>(it->second)], b = label[f];
        if (a == b) continue;
        edges_.push_back({index_mesh.v[static_cast<std::size_t>(u)], index_mesh.v[static_cast<std::size_t>(w)], a, b});
      }
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      Eigen::AlignedBox3d box;
      box.extend(edges_[i].a);
      box.extend(edges_[i].b);
      const Eigen::Vector3i lo = cell(box.min()), hi = cell(box.max());
      for (int x = lo.x(); x <= hi.x(); ++x)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int z = lo.z(); z <= hi.z(); ++z) grid_[key({x, y, z})].push_back(static_cast<int>(i));
    }
  }
  struct Hit {
    int label = -1;  // the label across the seam; -1: none within reach
    double distance = 0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  // the nearest point of the seam
    // The seam edge, oriented so that `own`'s triangle lies on its left seen from outside:
    // n × edge points into `own`, edge × n across the seam.
    Eigen::Vector3d edge = Eigen::Vector3d::Zero();
  };
  Hit nearest(const Eigen::Vector3d& q, int own) const {
    Hit best;
    double best_d2 = reach_ * reach_;
    const Eigen::Vector3i c = cell(q);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid_.end()) continue;
          for (int i : it->second) {
            const Edge& e = edges_[static_cast<std::size_t>(i)];
            if (e.la != own && e.lb != own) continue;
            const Eigen::Vector3d ab = e.b - e.a;
            const double len2 = ab.squaredNorm();
            const double s = len2 > 0 ? std::clamp((q - e.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
            const double d2 = (q - (e.a + s * ab)).squaredNorm();
            // Stored as it runs in lb's triangle (lb on its left).
            if (d2 < best_d2) best_d2 = d2, best = {e.la == own ? e.lb : e.la, std::sqrt(d2), e.a + s * ab, e.lb == own ? ab : Eigen::Vector3d(-ab)};
          }
        }
    return best;
  }

 private:
  struct Edge {
    Eigen::Vector3d a, b;
    int la, lb;
  };
  Eigen::Vector3i cell(const Eigen::Vector3d& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_)), static_cast<int>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x()) & 0x1fffff) << 42) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y()) & 0x1fffff) << 21) | (static_cast<std::uint32_t>(c.z()) & 0x1fffff);
  }
  double reach_, cell_;
  std::vector<Edge> edges_;
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;
};

// d -= the shift at each band voxel's closest point (barycentric in its closest triangle).
void shift_thin_features(detail::DistanceBand& band, const std::vector<double>& vertex_shift_mm) {
  const auto ntri = static_cast<openvdb::Int32>(band.mesh.t->size());
  detail::for_each_closest_voxel(band.dist->tree(), band.closest->tree(), ntri, [&](auto& it, openvdb::Int32 k, const openvdb::Coord& ijk) {
    const auto& tr = (*band.mesh.t)[static_cast<std::size_t>(k)];
    const double s0 = vertex_shift_mm[static_cast<std::size_t>(tr[0])], s1 = vertex_shift_mm[static_cast<std::size_t>(tr[1])],
                 s2 = vertex_shift_mm[static_cast<std::size_t>(tr[2])];
    if (s0 == 0 && s1 == 0 && s2 == 0) return;  // most voxels
    const Eigen::Vector3d q = band.mesh.closest(Eigen::Vector3d(ijk.x(), ijk.y(), ijk.z()), static_cast<std::size_t>(k));
    const Eigen::Vector3d& a = band.mesh.v[static_cast<std::size_t>(tr[0])];
    const Eigen::Vector3d& b = band.mesh.v[static_cast<std::size_t>(tr[1])];
    const Eigen::Vector3d& c = band.mesh.v[static_cast<std::size_t>(tr[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double n2 = n.squaredNorm();
    double shift = (s0 + s1 + s2) / 3;
    if (n2 > 0) {
      const double wa = std::clamp((c - b).cross(q - b).dot(n) / n2, 0.0, 1.0), wb = std::clamp((a - c).cross(q - c).dot(n) / n2, 0.0, 1.0);
      shift = wa * s0 + wb * s1 + std::max(0.0, 1 - wa - wb) * s2;
    }
    it.setValue(static_cast<float>(*it - shift));
  });
}

// The level set rounds the input's sharp creases and corners by up to about a voxel (fandisk:
// 0.59 mm at a cube corner with 0.5 mm voxels). Each vertex of the outer face away from the cuts
// (not in `keep`) and from moved thin features moves to the point that best fits the planes of
// the input triangles nearest to its voxels (dual contouring's quadric error function, small
// eigenvalues truncated: on a flat or smooth patch it is the projection onto the surface), when
// that point is within 1.5 voxels (a cell corner is 0.87 away; a cube corner came out 1.18
// voxels inside) and none of its triangles flips and (if `undo_crossings`) none crosses another.
struct SnapResult {
  std::size_t moved = 0;                      // vertices snapped
  std::optional<std::size_t> crossing_pairs;  // left after the undo (when asked for and countable)
  std::vector<std::array<int, 2>> pairs;      // those pairs (crossing_pairs), on the mesh as it is left
};
SnapResult snap_to_input(TriangleMesh& m, const detail::DistanceBand& band, const openvdb::BoolTree& keep, const std::vector<char>& moved,
                         bool undo_crossings) {
  const double h = band.h;
  const auto ntri = static_cast<openvdb::Int32>(band.mesh.t->size());
  const std::size_t nv = m.vertices.size();
  std::vector<Eigen::Vector3d> target(m.vertices);
  std::vector<char> moving(nv, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
    const detail::FieldSampler field(*band.dist);
    openvdb::tree::ValueAccessor<const Int32Tree, false> cacc(band.closest->tree());
    openvdb::tree::ValueAccessor<const openvdb::BoolTree, false> kacc(keep);
    std::vector<openvdb::Int32> near;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Eigen::Vector3d& x = m.vertices[i];
      // Not the inner face (at -thickness, >= 2 voxels); cut faces are in `keep`. Vertices cut
      // off a corner lie up to ~0.6 voxel inside.
      if (std::abs(field(x)) > h) continue;
      const Eigen::Vector3d p = (x - band.origin) / h;
      const openvdb::Coord c(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.z())));
      if (kacc.isValueOn(c)) continue;
      near.clear();
      bool skip = false;
      for (int dx = -1; dx <= 1 && !skip; ++dx)
        for (int dy = -1; dy <= 1 && !skip; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            openvdb::Int32 k;
            if (!cacc.probeValue(c.offsetBy(dx, dy, dz), k) || k < 0 || k >= ntri) continue;
            if (moved[static_cast<std::size_t>(k)]) {
              skip = true;
              break;
            }
            if (std::find(near.begin(), near.end(), k) == near.end()) near.push_back(k);
          }
      if (skip || near.empty()) continue;
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (openvdb::Int32 k : near) {
        const auto& tr = (*band.mesh.t)[static_cast<std::size_t>(k)];
        const Eigen::Vector3d& a = band.mesh.v[static_cast<std::size_t>(tr[0])];
        Eigen::Vector3d n = (band.mesh.v[static_cast<std::size_t>(tr[1])] - a).cross(band.mesh.v[static_cast<std::size_t>(tr[2])] - a);
        if (!(n.norm() > 0)) continue;
        n.normalize();
        const Eigen::Vector3d q = band.mesh.closest(p, static_cast<std::size_t>(k));
        if ((q - p).squaredNorm() > 4) continue;  // over two voxels away: another part's
        A += n * n.transpose();
        b += n * n.dot(q);
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
      const double top = eig.eigenvalues().maxCoeff();
      if (!(top > 0)) continue;
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      const Eigen::Vector3d residual = b - A * p;
      for (int e = 0; e < 3; ++e) {
        const double lambda = eig.eigenvalues()[e];
        if (lambda > 0.1 * top) step += eig.eigenvectors().col(e) * (eig.eigenvectors().col(e).dot(residual) / lambda);
      }
      if (step.norm() > 1.5) continue;  // farther than a cell corner: not this vertex's feature
      target[i] = band.origin + (p + step) * h;
      moving[i] = 1;
    }
  });
  // Incident triangles (compressed rows); a move that flips one of them is halved (at a corner
  // the vertex then stops short of it), and after three halvings undone, until none flips.
  std::vector<std::size_t> start(nv + 1, 0);
  for (const auto& t : m.triangles)
    for (int v : t) ++start[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  std::vector<int> around(start.back());
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int v : m.triangles[f]) around[fill[static_cast<std::size_t>(v)]++] = static_cast<int>(f);
  const auto position = [&](int v) -> const Eigen::Vector3d& { return moving[static_cast<std::size_t>(v)] ? target[static_cast<std::size_t>(v)] : m.vertices[static_cast<std::size_t>(v)]; };
  std::vector<unsigned char> halvings(nv, 0);
  // Each failure halves (at most three times) or undoes a move, so this ends; the cap is a guard.
  for (int pass = 0;; ++pass) {
    std::vector<char> undo(nv, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v != r.end(); ++v) {
        if (!moving[v]) continue;
        for (std::size_t j = start[v]; j < start[v + 1]; ++j) {
          const auto& t = m.triangles[static_cast<std::size_t>(around[j])];
          const Eigen::Vector3d& a0 = m.vertices[static_cast<std::size_t>(t[0])];
          const Eigen::Vector3d n0 = (m.vertices[static_cast<std::size_t>(t[1])] - a0).cross(m.vertices[static_cast<std::size_t>(t[2])] - a0);
          const Eigen::Vector3d n1 = (position(t[1]) - position(t[0])).cross(position(t[2]) - position(t[0]));
          // Turned by more than ~84 degrees, or shrunk below a tenth (all three corners on one
          // crease line): undone.
          if (!(n0.dot(n1) > 0.1 * n0.norm() * n1.norm()) || n1.norm() < 0.1 * n0.norm()) {
            undo[v] = 1;
            break;
          }
        }
      }
    });
    std::size_t undone = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!undo[v]) continue;
      ++undone;
      if (++halvings[v] > 3 || pass >= 32)
        moving[v] = 0;
      else
        target[v] = (target[v] + m.vertices[v]) / 2;
    }
    if (undone == 0) break;
    if (pass >= 64) {  // not reached on the shared models; keep the mesher's surface
      std::fill(moving.begin(), moving.end(), 0);
      break;
    }
  }
  const std::vector<Eigen::Vector3d> before = m.vertices;
  for (std::size_t v = 0; v < nv; ++v)
    if (moving[v]) m.vertices[v] = target[v];
  // No flip is not enough: at creases, snapped vertices from both sides can push triangles
  // through others (fandisk: 36 crossing pairs over its 19 pieces without this undo, 2 with it). Moves of the vertices of crossing triangles, and of their neighbours, are
  // undone until none is left that a move made (at most 8 rounds).
  SnapResult out;
  for (int round = 0;; ++round) {
    if (!undo_crossings) break;
    std::vector<std::array<int, 2>>& pairs = out.pairs;
    const std::optional<std::size_t> crossing = crossing_pairs(m, pairs);
    out.crossing_pairs = crossing;
    if (!crossing || pairs.empty() || round == 8) break;
    std::size_t undone = 0;
    for (const auto& pair : pairs)
      for (int f : pair)
        for (int v : m.triangles[static_cast<std::size_t>(f)])
          for (std::size_t j = start[static_cast<std::size_t>(v)]; j < start[static_cast<std::size_t>(v) + 1]; ++j)
            for (int w : m.triangles[static_cast<std::size_t>(around[j])]) {
              const auto wi = static_cast<std::size_t>(w);
              if (moving[wi]) moving[wi] = 0, m.vertices[wi] = before[wi], ++undone;
            }
    if (undone == 0) break;  // the mesher's own crossings
  }
  for (std::size_t v = 0; v < nv; ++v) out.moved += moving[v] ? 1 : 0;
  return out;
}

}  // namespace

double piece_band_voxels(double area_mm2, double thickness_mm, double voxel_mm) {
  return piece_band_estimate(area_mm2, thickness_mm, voxel_mm);
}

double default_piece_voxel_mm(double largest_extent_mm, double thickness_mm) {
  return std::min(thickness_mm / 2, std::max(0.5, largest_extent_mm * kVoxelPerExtent));
}

double auto_piece_voxel_mm(const TriangleMesh& outer_mm, const PieceCutOptions& options) {
  const double t = options.thickness_mm;
  const double area = detail::surface_area(outer_mm);
  Eigen::AlignedBox3d box;
  for (const auto& v : outer_mm.vertices) box.extend(v);
  double h = default_piece_voxel_mm(outer_mm.vertices.empty() ? 0.0 : box.sizes().maxCoeff(), t);
  while (piece_band_estimate(area, t, h) > options.max_voxels && h < t / 2) h = std::min(t / 2, h * 1.05);
  return h;
}

// What a cut keeps of its band for the next (pieces.hpp, CutBandCache).
namespace {
// A piece's largest distance to the input (its vertices on the outer face), as the Hausdorff
// measure finds it: the worst distance and vertex, and the largest one to a moved thin feature.
struct PieceToInput {
  double worst = 0;
  std::size_t at = 0;
  double thin = 0;
};
// What one label's field gave: its pieces (each finished) and their distances to the input.
struct MeshedLabel {
  std::vector<CutPiece> pieces;
  std::vector<PieceToInput> to_input;  // per piece, once measured
  bool without_volume = false;
  std::size_t split_off = 0;
  std::uint64_t key = 0;  // label_field_key
  bool reused = false;
};

// splitmix64's finaliser: the words of a label's field mixed into one key.
struct FieldHash {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  void add(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    h ^= x ^ (x >> 31);
  }
  void add(const openvdb::Coord& c) {
    add(static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x())) << 32 | static_cast<std::uint32_t>(c.y()));
    add(static_cast<std::uint32_t>(c.z()));
  }
};

// Everything a label's pieces are made from besides the band: its field (every active voxel and
// value), the no-merge mask in and around the field's leaves (the mesher's adaptivity and the
// snap read it), its outer area, and the options that act on meshing and finishing. Two cuts of
// the same band giving a label the same key give it the same pieces.
std::uint64_t label_field_key(const openvdb::FloatGrid& grid, const openvdb::BoolTree& no_merge, bool several_labels, double outer_area,
                              const PieceCutOptions& o) {
  FieldHash k;
  std::set<openvdb::Coord> mask_leaves;
  for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) {
    k.add(leaf->origin());
    for (auto it = leaf->cbeginValueOn(); it; ++it) {
      float v = *it;
      std::uint32_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      k.add(static_cast<std::uint64_t>(it.pos()) << 32 | bits);
    }
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) mask_leaves.insert(leaf->origin().offsetBy(8 * dx, 8 * dy, 8 * dz));
  }
  for (const openvdb::Coord& c : mask_leaves) {
    if (const auto* m = no_merge.probeConstLeaf(c)) {
      k.add(c);
      for (auto w = m->getValueMask().beginOn(); w; ++w) k.add(w.pos());
    } else if (no_merge.isValueOn(c)) {
      k.add(c);
      k.add(~0ULL);  // an active tile
    }
  }
  std::uint64_t area_bits, adaptivity_bits;
  std::memcpy(&area_bits, &outer_area, sizeof area_bits);
  const double adaptivity = o.adaptivity;
  std::memcpy(&adaptivity_bits, &adaptivity, sizeof adaptivity_bits);
  k.add(area_bits);
  k.add(adaptivity_bits);
  k.add((several_labels ? 1u : 0u) | (o.snap_to_input ? 2u : 0u));
  return k.h;
}
}  // namespace

struct CutBandCache::Impl {
  TriangleMesh outer;  // the surface it was made for (the band's index mesh points into it)
  double h = 0, t = 0, min_feature_mm = 0;
  detail::DistanceBand band;
  detail::ThinFeatures thin;
  std::vector<char> moved, sealed;  // per triangle of `outer`, as cut_pieces uses them
  // The last cut's labels by label_field_key: a joining's cut takes the pieces of every label
  // whose field and mask came out as before (12 of max-planck's 18 at 400 mm) instead of meshing,
  // finishing and measuring them again.
  std::unordered_map<std::uint64_t, MeshedLabel> labels;
};

CutBandCache::CutBandCache() = default;
CutBandCache::~CutBandCache() = default;
void CutBandCache::clear() { impl_.reset(); }
bool CutBandCache::holds_band() const { return impl_ != nullptr; }
std::size_t CutBandCache::bytes() const {
  if (!impl_ || !impl_->band.dist) return 0;
  std::size_t pieces = 0;
  for (const auto& [key, label] : impl_->labels)
    for (const CutPiece& p : label.pieces) pieces += p.mesh.vertices.size() * sizeof(Eigen::Vector3d) + p.mesh.triangles.size() * sizeof(std::array<int, 3>);
  return static_cast<std::size_t>(impl_->band.dist->memUsage() + impl_->band.closest->memUsage()) +
         impl_->outer.vertices.size() * sizeof(Eigen::Vector3d) + impl_->outer.triangles.size() * (sizeof(std::array<int, 3>) + 2) + pieces;
}

Result<CutResult> cut_pieces(const TriangleMesh& outer_mm, const std::vector<int>& triangle_label, int labels,
                             const PieceCutOptions& options, CutBandCache* band_cache) {
  const double t = options.thickness_mm, kerf = options.kerf_mm;
  if (!std::isfinite(t) || t <= 0)
    return make_error(ErrorCode::kInvalidArgument, "pieces: the thickness must be a positive number of millimetres (got " + fmt_mm(t) + ")");
  if (!std::isfinite(kerf) || kerf < 0 || kerf >= t)
    return make_error(ErrorCode::kInvalidArgument, "pieces: the kerf must be at least 0 and less than the thickness (got " + fmt_mm(kerf) + " mm)");
  if (!std::isfinite(options.min_feature_mm) || options.min_feature_mm < 0 || options.min_feature_mm > t)
    return make_error(ErrorCode::kInvalidArgument, "pieces: the minimum feature must be between 0 and the thickness (got " + fmt_mm(options.min_feature_mm) + " mm)");
  if (outer_mm.triangles.empty()) return make_error(ErrorCode::kInvalidMesh, "pieces: the mesh has no triangles");
  if (triangle_label.size() != outer_mm.triangles.size())
    return make_error(ErrorCode::kInvalidArgument, "pieces: " + std::to_string(triangle_label.size()) + " labels for " +
                                                       std::to_string(outer_mm.triangles.size()) + " triangles");
  if (labels < 1) return make_error(ErrorCode::kInvalidArgument, "pieces: no labels");
  for (int l : triangle_label)
    if (l < 0 || l >= labels) return make_error(ErrorCode::kInvalidArgument, "pieces: a triangle label is outside [0, " + std::to_string(labels) + ")");
  for (const auto& v : outer_mm.vertices)
    if (!v.allFinite()) return make_error(ErrorCode::kInvalidMesh, "pieces: the mesh has a non-finite coordinate");
  double h = options.voxel_mm;
  if (h == 0) h = auto_piece_voxel_mm(outer_mm, options);
  if (!std::isfinite(h) || h <= 0)
    return make_error(ErrorCode::kInvalidArgument, "pieces: the voxel size must be a positive number of millimetres (got " + fmt_mm(h) + ")");
  if (h > t / 2 + 1e-12)
    return make_error(ErrorCode::kInvalidArgument, "pieces: the voxel size (" + fmt_mm(h) + " mm) must be at most half the thickness (" + fmt_mm(t / 2) + " mm)");
  const double area = detail::surface_area(outer_mm);
  if (!(piece_band_estimate(area, t, h) <= options.max_voxels))
    return make_error(ErrorCode::kInvalidArgument, "pieces: about " + fmt_mm(piece_band_estimate(area, t, h)) + " voxels of " + fmt_mm(h) +
                                                       " mm exceed the limit of " + fmt_mm(options.max_voxels) + "; use larger voxels (or --voxel 0 to choose)");

  CutResult out;
  out.voxel_mm = h;
  std::optional<SeamIndex> seams;  // index space
  // Model triangles moved by min_feature (a vertex shifted): measured apart from the rest.
  std::vector<char> moved(outer_mm.triangles.size(), 0);
  // Model triangles the distance field does not see as surface (|d| > 2 voxels at the centroid):
  // the walls of a cavity closed off by a gap narrower than a voxel, filled as solid.
  std::vector<char> sealed(outer_mm.triangles.size(), 0);
  Eigen::Vector3d band_origin = Eigen::Vector3d::Zero();
  auto hausdorff_start = Clock::now();
  try {
    auto clock = Clock::now();
    const auto lap = [&clock] {
      const auto now = Clock::now();
      const double d = std::chrono::duration<double>(now - clock).count();
      clock = now;
      return d;
    };
    report(options.progress, "cut: band", 0);
    // The band, its thin-feature shift and its sealed triangles depend on the surface, the
    // voxel, the thickness and min_feature only: a cache holding them for the same four is used
    // as it is (a joining's cut of the same shell with fewer labels).
    std::unique_ptr<CutBandCache::Impl> made;
    const CutBandCache::Impl* held = band_cache ? band_cache->impl_.get() : nullptr;
    if (held && !(held->h == h && held->t == t && held->min_feature_mm == options.min_feature_mm && held->outer.vertices == outer_mm.vertices &&
                  held->outer.triangles == outer_mm.triangles))
      held = nullptr;
    if (held) {
      ++band_cache->reuses_;
      out.band_reused = true;
    } else {
      made = std::make_unique<CutBandCache::Impl>();
      CutBandCache::Impl& b = *made;
      b.outer = outer_mm;  // the band's index mesh points into this copy
      b.h = h, b.t = t, b.min_feature_mm = options.min_feature_mm;
      b.moved.assign(outer_mm.triangles.size(), 0);
      b.sealed.assign(outer_mm.triangles.size(), 0);
      b.band = detail::make_distance_band(b.outer, h, std::ceil(t / h) + 3, 2);
      if (!b.band.dist) return make_error(ErrorCode::kInvalidMesh, "pieces: the mesh gave an empty volume (not closed at " + fmt_mm(h) + " mm voxels?)");
      if (options.min_feature_mm > 0) {
        b.thin = thin_feature_shift(outer_mm, options.min_feature_mm);
        for (std::size_t f = 0; f < outer_mm.triangles.size(); ++f)
          for (int k : outer_mm.triangles[f])
            if (b.thin.vertex_shift_mm[static_cast<std::size_t>(k)] != 0) b.moved[f] = 1;
        if (b.thin.wall_triangles + b.thin.gap_triangles > 0) shift_thin_features(b.band, b.thin.vertex_shift_mm);
      }
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, outer_mm.triangles.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        const detail::FieldSampler field(*b.band.dist);
        for (std::size_t f = r.begin(); f != r.end(); ++f) {
          Eigen::Vector3d c = Eigen::Vector3d::Zero();
          for (int k : outer_mm.triangles[f]) c += outer_mm.vertices[static_cast<std::size_t>(k)] / 3;
          b.sealed[f] = std::abs(field(c)) > 2 * h;
        }
      });
      held = made.get();
    }
    // Where this cut's labels are kept for the next one (and the last cut's looked up).
    CutBandCache::Impl* store = made ? made.get() : band_cache ? band_cache->impl_.get() : nullptr;
    if (!band_cache) store = nullptr;
    const detail::DistanceBand& band = held->band;
    moved = held->moved;
    sealed = held->sealed;
    out.thin_wall_triangles = held->thin.wall_triangles;
    out.thin_gap_triangles = held->thin.gap_triangles;
    out.thin_wall_area_mm2 = held->thin.wall_area_mm2;
    out.thin_gap_area_mm2 = held->thin.gap_area_mm2;
    out.seconds.band = lap();
    report(options.progress, "cut: other labels", 0);
    out.stored_voxels = static_cast<std::size_t>(band.dist->tree().activeVoxelCount());
    const openvdb::FloatTree& dist = band.dist->tree();
    const Int32Tree& closest = band.closest->tree();
    Int32Tree other(closest);
    for (auto it = other.beginValueOn(); it; ++it) it.setValue(-1);
    const double limit = (t + kerf) / h + 4;  // index units
    propagate_other_label(dist, closest, other, band.mesh, triangle_label, limit + 4, options.progress);
    out.seconds.other_label = lap();
    report(options.progress, "cut: fields", 0);

    const auto ntri = static_cast<openvdb::Int32>(outer_mm.triangles.size());
    // With leaning cuts the seam band reaches as far as a cut can lean.
    const double seam_reach = options.label_direction.empty() ? limit : (t * kMaxWallTilt + kerf) / h + 4;
    seams.emplace(outer_mm, band.mesh, triangle_label, seam_reach);
    band_origin = band.origin;

    // Per voxel: its own label's value and (near a cut) the value of the label across it.
    // 20 bytes, held for every band voxel at once (the voxel by its offset in its leaf, each
    // leaf's list reserved to its voxel count): with its coordinate and a growing vector it was
    // 32 bytes and up to twice that, 1.1 of the 2.4 GB at the peak of spot at 600 mm.
    struct Value {
      int l1, l2;
      float v1, v2;
      std::uint16_t offset;  // in the leaf (FloatLeaf::offsetToGlobalCoord)
      bool at_cut;  // within two voxels of either side of the cut: meshed without merging
    };
    static_assert(sizeof(Value) == 20);
    std::vector<const FloatLeaf*> leaves;
    dist.getNodes(leaves);
    std::vector<std::vector<Value>> values(leaves.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& range) {
      openvdb::tree::ValueAccessor<const Int32Tree, false> cacc(closest), oacc(other);
      for (std::size_t li = range.begin(); li != range.end(); ++li) {
        values[li].reserve(leaves[li]->onVoxelCount());
        for (auto it = leaves[li]->cbeginValueOn(); it; ++it) {
          const openvdb::Coord ijk = it.getCoord();
          const openvdb::Int32 k1 = cacc.getValue(ijk);
          if (k1 < 0 || k1 >= ntri) continue;
          const double d = *it;
          const double s = std::max(d, -t - d);
          const int l1 = triangle_label[static_cast<std::size_t>(k1)];
          const openvdb::Int32 k2 = oacc.getValue(ijk);
          const Eigen::Vector3d p(ijk.x(), ijk.y(), ijk.z());
          // r1: the bisector-type field of the own label (< 0 inside), r2 = kerf - r1 that of
          // the label across; interior voxels (no other label near) are r1 = -t.
          double r1 = -t, r2 = 0;
          int l2 = -1;
          const Eigen::Vector3d q = band.mesh.closest(p, static_cast<std::size_t>(k1));
          const auto seam = seams->nearest(q, l1);
          if (seam.label >= 0) {
            // Near a seam of the surface: the cut is the seam swept along the surface normal
            // (its points have their closest surface point on the seam); distance to it ~ the
            // closest point's distance to the seam.
            r1 = -seam.distance * h + kerf / 2;
            l2 = seam.label;
            // Swept along the insertion direction of the piece that goes on later instead, when
            // there is one (options.label_direction): that piece then slides past the other along
            // the cut. First order: the wall through the seam point e along w lies, at depth z
            // below q, z·(w·m)/(w·n) nearer (along m, from q towards e) than e.
            bool leaned = false;
            if (!options.label_direction.empty()) {
              const int later = label_rank(options, l1) >= label_rank(options, l2) ? l1 : l2;
              const Eigen::Vector3d w = options.label_direction[static_cast<std::size_t>(later)];
              const Eigen::Vector3d to_seam = seam.point - q, up = q - p;
              const double z = up.norm();
              if (w.norm() > 0.5 && z > 1e-9) {
                const Eigen::Vector3d n = up / z;
                // Across the seam, in the surface: from the seam edge (on the seam itself the
                // closest points give no direction), or towards the seam point at an edge's end.
                Eigen::Vector3d m = seam.edge.cross(n);
                if (to_seam.norm() > 0.5 && (m.norm() < 1e-9 || to_seam.dot(m) <= 0)) m = to_seam;
                m = m.norm() > 1e-12 ? Eigen::Vector3d(m.normalized()) : Eigen::Vector3d::Zero();
                const double wn = w.dot(n);
                // Only where the later piece, lifted off along w, would drag over the other
                // (w leans towards it); leaning away, it comes off clear of a straight cut.
                double k = w.dot(m) / wn;
                k = later == l1 ? std::max(k, 0.0) : std::min(k, 0.0);
                if (wn > 0.3 && k != 0) r1 += z * h * std::clamp(k, -kMaxWallTilt, kMaxWallTilt), leaned = true;
              }
            }
            // Below a convex crease the swept seams of the two sides meet along the crease's
            // bisector with no gap; the bisector's own distance (first order: (d1 - d2) over
            // the gradient difference) keeps the kerf there too.
            // (Not under a leaning cut: the bisector would pull the cut back upright there,
            // cutting a sliver of the other piece off under the lean; measured on a slab.)
            if (!leaned && k2 >= 0 && k2 < ntri && triangle_label[static_cast<std::size_t>(k2)] == l2) {
              const Eigen::Vector3d q2 = band.mesh.closest(p, static_cast<std::size_t>(k2));
              const double d1 = (p - q).norm(), d2 = (p - q2).norm();
              if (d1 > 0 && d2 > 0) {
                const double g = ((p - q) / d1 - (p - q2) / d2).norm();
                // Beside a flat seam below the surface this first-order distance is about half
                // the true one, so the gap there grows to up to ~1.75 kerf (measured); limiting
                // it to creases (closest points facing > 30 or 40 degrees apart) left one
                // crossing on bunny.
                if (g > 1e-6) r1 = std::max(r1, (d1 - d2) * h / g + kerf / 2);
              }
            }
          } else if (k2 >= 0 && k2 < ntri) {
            // Elsewhere (the two sides of a part thinner than twice the shell): the bisector of
            // the two labels' surfaces, whose gradient is ~2 there.
            const double d1 = std::sqrt(band.mesh.dist2(p, static_cast<std::size_t>(k1)));
            const double d2 = std::sqrt(band.mesh.dist2(p, static_cast<std::size_t>(k2)));
            if (d2 - d1 <= limit) {
              r1 = (d1 - d2) * h / 2 + kerf / 2;
              l2 = triangle_label[static_cast<std::size_t>(k2)];
            }
          }
          if (l2 >= 0) r2 = kerf - r1;
          const bool at_cut = l2 >= 0 && r1 > -2 * h && r1 < kerf + 2 * h && s < 2 * h;
          values[li].push_back({l1, l2, static_cast<float>(std::min(3 * h, std::max(s, r1))),
                                static_cast<float>(std::min(3 * h, std::max(s, r2))), static_cast<std::uint16_t>(it.pos()), at_cut});
        }
      }
    });
    // Piece fields. Background (inactive) +3h: outside every piece.
    const auto bg = static_cast<float>(3 * h);
    std::vector<openvdb::FloatGrid::Ptr> grids(static_cast<std::size_t>(labels));
    std::vector<openvdb::FloatGrid::Accessor> acc;
    acc.reserve(grids.size());
    for (auto& g : grids) {
      g = openvdb::FloatGrid::create(bg);
      g->setTransform(band.dist->transform().copy());
      acc.push_back(g->getAccessor());
    }
    // Adaptive meshing merges faces where the field is flat, moving the surface by up to a
    // fraction of a voxel: two neighbours' merged faces, a kerf apart, crossed on fandisk (4
    // vertices, 0.05 mm). Near the cut the faces keep the voxel resolution.
    auto no_merge = std::make_shared<openvdb::BoolTree>(false);
    {
      openvdb::tree::ValueAccessor<openvdb::BoolTree> macc(*no_merge);
      for (std::size_t li = 0; li < values.size(); ++li) {
        for (const Value& v : values[li]) {
          const openvdb::Coord ijk = leaves[li]->offsetToGlobalCoord(v.offset);
          acc[static_cast<std::size_t>(v.l1)].setValue(ijk, v.v1);
          if (v.l2 >= 0) acc[static_cast<std::size_t>(v.l2)].setValue(ijk, v.v2);
          if (v.at_cut) macc.setValueOn(ijk, true);
        }
        values[li] = {};
      }
    }
    openvdb::tools::dilateActiveValues(*no_merge, 1, openvdb::tools::NN_FACE_EDGE_VERTEX);
    acc.clear();
    other.clear();

    out.seconds.fields = lap();
    report(options.progress, "cut: pieces", 0);
    std::vector<double> patch_area(static_cast<std::size_t>(labels), 0.0);
    std::vector<char> used(static_cast<std::size_t>(labels), 0);
    for (std::size_t f = 0; f < outer_mm.triangles.size(); ++f) {
      const auto& tri = outer_mm.triangles[f];
      const Eigen::Vector3d& a = outer_mm.vertices[static_cast<std::size_t>(tri[0])];
      patch_area[static_cast<std::size_t>(triangle_label[f])] +=
          0.5 * (outer_mm.vertices[static_cast<std::size_t>(tri[1])] - a).cross(outer_mm.vertices[static_cast<std::size_t>(tri[2])] - a).norm();
      used[static_cast<std::size_t>(triangle_label[f])] = 1;
    }
    const bool several_labels = std::count(used.begin(), used.end(), 1) > 1;
    // What every cut piece goes through once its solid is one part: degenerate triangles, the
    // snap to the input, crossing triangles, repair.
    const auto finish_piece = [&](CutPiece& p) {
      MeshReport report = analyze_mesh(p.mesh);
      if (report.degenerate_triangles > 0) {
        p.removed_degenerate = report.degenerate_triangles;
        remove_degenerate_triangles(p.mesh);  // if CGAL cannot, the report below says so
        // Slivers whose corners are only nearly collinear (a U with a 1 mm slot at 330 mm: 15
        // pieces failed on them; CGAL's exact removal above does not see them).
        if (analyze_mesh(p.mesh).degenerate_triangles > 0) remove_almost_degenerate_triangles(p.mesh);
      }
      // Adaptive merging leaves a few triangles crossing others of the same piece (fandisk's STLs
      // before the snap: 4 pairs in 2 of its 19 pieces; none at adaptivity 0): counted (by the
      // snap when it runs) and reported.
      std::optional<std::size_t> crossing;
      std::vector<std::array<int, 2>> pairs;
      if (options.snap_to_input) {
        SnapResult snap = snap_to_input(p.mesh, band, *no_merge, moved, true);
        p.snapped_vertices = snap.moved;
        crossing = snap.crossing_pairs;
        pairs = std::move(snap.pairs);
      } else {
        crossing = crossing_pairs(p.mesh, pairs);
      }
      p.self_intersections = crossing.value_or(0);
      if (p.self_intersections > 0) remove_crossings(p, pairs);
      report = analyze_mesh(p.mesh);
      p.components = report.components;
      p.closed_manifold = report.closed() && report.manifold() && report.consistently_oriented() && report.degenerate_triangles == 0;
      if (!p.closed_manifold && p.components == 1) {
        repair_piece(p, h);
        report = analyze_mesh(p.mesh);
      }
      p.volume_mm3 = report.signed_volume;
    };
    // The label's outer area shared among its parts: each model triangle of the label to the
    // part with the nearest vertex (sampled; a rare path).
    const auto split_outer_area = [&](CutPiece& first, std::vector<CutPiece>& rest) {
      std::vector<CutPiece*> all{&first};
      for (CutPiece& r : rest) all.push_back(&r);
      for (CutPiece* c : all) c->outer_area_mm2 = 0;
      for (std::size_t f = 0; f < outer_mm.triangles.size(); ++f) {
        if (triangle_label[f] != first.label) continue;
        const auto& tri = outer_mm.triangles[f];
        const Eigen::Vector3d& a = outer_mm.vertices[static_cast<std::size_t>(tri[0])];
        const Eigen::Vector3d& b = outer_mm.vertices[static_cast<std::size_t>(tri[1])];
        const Eigen::Vector3d& c = outer_mm.vertices[static_cast<std::size_t>(tri[2])];
        const Eigen::Vector3d centre = (a + b + c) / 3;
        std::size_t best = 0;
        double best_d = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < all.size(); ++k) {
          const auto& vs = all[k]->mesh.vertices;
          const std::size_t stride = std::max<std::size_t>(1, vs.size() / 4000);
          for (std::size_t i = 0; i < vs.size(); i += stride) {
            const double d = (vs[i] - centre).squaredNorm();
            if (d < best_d) best_d = d, best = k;
          }
        }
        all[best]->outer_area_mm2 += 0.5 * (b - a).cross(c - a).norm();
      }
    };
    // The labels are meshed side by side (each from its own grid), their pieces then listed in
    // label order: the same pieces, in the same order, as one label after another.
    std::vector<MeshedLabel> meshed(static_cast<std::size_t>(labels));
    std::atomic<int> labels_done{0};
    const int labels_used = static_cast<int>(std::count(used.begin(), used.end(), 1));
    tbb::parallel_for(0, labels, 1, [&](int l) {
      if (!used[static_cast<std::size_t>(l)]) return;
      MeshedLabel& result = meshed[static_cast<std::size_t>(l)];
      CutPiece piece;
      piece.label = l;
      piece.outer_area_mm2 = patch_area[static_cast<std::size_t>(l)];
      const openvdb::FloatGrid& grid = *grids[static_cast<std::size_t>(l)];
      if (store) {
        result.key = label_field_key(grid, *no_merge, several_labels, piece.outer_area_mm2, options);
        if (const auto it = store->labels.find(result.key); it != store->labels.end()) {
          result = it->second;
          result.reused = true;
          for (CutPiece& p : result.pieces) p.label = l;
          grids[static_cast<std::size_t>(l)] = nullptr;
          report(options.progress, "cut: pieces", static_cast<double>(++labels_done) / labels_used);
          return;
        }
      }
      piece.mesh = detail::mesh_level_set(grid, 0.0, options.adaptivity, nullptr, no_merge);
      grids[static_cast<std::size_t>(l)] = nullptr;
      // Specks: below a cube of one voxel edge... times 8 (a 2-voxel cube).
      piece.dropped_specks = drop_specks(piece.mesh, 8 * h * h * h, &piece.dropped_volume_mm3);
      // A label whose surface the band never reaches gives no piece: the walls of a cavity
      // closed off by a gap narrower than a voxel (ogre's mouth at 400 mm: 2,131 mm² of
      // teeth and tongue behind lips that meet), which the volume fills as solid. The shell
      // there belongs to the pieces round it.
      if (piece.mesh.triangles.empty()) {
        result.without_volume = true;
        report(options.progress, "cut: pieces", static_cast<double>(++labels_done) / labels_used);
        return;
      }
      // With one label the piece's void would be the frame's room; with more, a void under one
      // label is a bubble the frame cannot reach (fill_voids).
      if (several_labels) piece.filled_voids = fill_voids(piece.mesh, &piece.filled_volume_mm3);
      // Islands below a cube of the shell's thickness: no printable piece of their own.
      piece.dropped_islands = drop_islands(piece.mesh, t * t * t, &piece.dropped_island_volume_mm3);
      // Larger parts apart from the piece (the kerf cut the label's solid through where its
      // patch narrows below it) are pieces of their own, each with the label triangles nearest
      // to it as its outer area.
      std::vector<CutPiece> parts;
      if (several_labels)
        for (TriangleMesh& part : detail::split_off_parts(piece.mesh)) {
          CutPiece extra;
          extra.label = l;
          extra.mesh = std::move(part);
          parts.push_back(std::move(extra));
        }
      if (!parts.empty()) {
        result.split_off = parts.size();
        split_outer_area(piece, parts);
      }
      parts.insert(parts.begin(), std::move(piece));
      for (CutPiece& part : parts) finish_piece(part);
      result.pieces = std::move(parts);
      report(options.progress, "cut: pieces", static_cast<double>(++labels_done) / labels_used);
    });
    // Each piece's label and part, for the Hausdorff measure (kept with a reused label).
    std::vector<std::pair<int, std::size_t>> origin;
    for (int l = 0; l < labels; ++l) {
      MeshedLabel& m = meshed[static_cast<std::size_t>(l)];
      if (m.without_volume) {
        ++out.labels_without_volume;
        out.area_without_volume_mm2 += patch_area[static_cast<std::size_t>(l)];
      }
      out.parts_split_off += m.split_off;
      out.labels_reused += m.reused ? 1 : 0;
      for (std::size_t k = 0; k < m.pieces.size(); ++k) {
        out.pieces.push_back(std::move(m.pieces[k]));
        origin.emplace_back(l, k);
      }
      m.pieces.clear();
    }

    out.seconds.meshing = lap();
    report(options.progress, "cut: uncut shell", 0);
    // The uncut shell from the same field, for the volume check.
    {
      openvdb::FloatGrid::Ptr shell = band.dist->deepCopy();
      for (auto it = shell->tree().beginValueAll(); it; ++it) {
        const float d = *it;
        it.setValue(std::max(d, static_cast<float>(-t) - d));
      }
      // The background (outside) and inside tiles are both outside the shell now.
      // Meshed and snapped as the pieces are (the snap moves the outer face out by ~0.04 mm on
      // a sphere of 30 mm: 1.7 % of its shell).
      TriangleMesh shell_mesh = detail::mesh_level_set(*shell, 0.0, options.adaptivity, nullptr, no_merge);
      // Without the crossing undo: fandisk's shell differs by 3.8 mm³ of 860,789 and the cut
      // takes 32.8 s instead of 37.2.
      if (options.snap_to_input) snap_to_input(shell_mesh, band, *no_merge, moved, false);
      // The voids filled in pieces are printed: they count as shell.
      out.shell_volume_mm3 = detail::signed_volume(shell_mesh);
      for (const CutPiece& piece : out.pieces) out.shell_volume_mm3 += piece.filled_volume_mm3;
    }

    out.seconds.shell = lap();
    report(options.progress, "cut: Hausdorff", 0);
    // Outer Hausdorff, pieces -> input: piece vertices on the outer face (|d| <= h/2 by the
    // interpolated field), each to the nearest of the closest triangles of its 27 voxels (an
    // upper bound on the true distance, from real triangles).
    {
      using Worst = std::pair<double, std::size_t>;  // distance, vertex
      for (std::size_t pi = 0; pi < out.pieces.size(); ++pi) {
        const CutPiece& piece = out.pieces[pi];
        MeshedLabel& from = meshed[static_cast<std::size_t>(origin[pi].first)];
        if (from.reused) {  // measured by the cut it was made in
          const PieceToInput& d = from.to_input[origin[pi].second];
          out.thin_feature_hausdorff_mm = std::max(out.thin_feature_hausdorff_mm, d.thin);
          if (d.worst > out.outer_hausdorff_mm) {
            out.outer_hausdorff_mm = d.worst;
            out.outer_hausdorff_at = piece.mesh.vertices[d.at];
            out.outer_hausdorff_on_input = false;
          }
          continue;
        }
        tbb::combinable<Worst> w([] { return Worst{0.0, 0}; });
        tbb::combinable<double> thin([] { return 0.0; });
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, piece.mesh.vertices.size()), [&](const tbb::blocked_range<std::size_t>& r) {
          const detail::FieldSampler field(*band.dist);
          openvdb::tree::ValueAccessor<const Int32Tree, false> ca(closest);
          Worst& m = w.local();
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Eigen::Vector3d& x = piece.mesh.vertices[i];
            if (std::abs(field(x)) > h / 2) continue;
            const Eigen::Vector3d p = (x - band.origin) / h;
            const openvdb::Coord c(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.z())));
            double best = std::numeric_limits<double>::infinity();
            openvdb::Int32 best_k = -1;
            for (int dx = -1; dx <= 1; ++dx)
              for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                  openvdb::Int32 k;
                  if (!ca.probeValue(c.offsetBy(dx, dy, dz), k) || k < 0 || k >= ntri) continue;
                  const double d2 = band.mesh.dist2(p, static_cast<std::size_t>(k));
                  if (d2 < best) best = d2, best_k = k;
                }
            if (!std::isfinite(best)) continue;
            if (moved[static_cast<std::size_t>(best_k)])
              thin.local() = std::max(thin.local(), std::sqrt(best) * h);
            else
              m = std::max(m, Worst{std::sqrt(best) * h, i});
          }
        });
        const Worst piece_worst = w.combine([](const Worst& a, const Worst& b) { return std::max(a, b); });
        const double piece_thin = thin.combine([](double a, double b) { return std::max(a, b); });
        from.to_input.resize(std::max(from.to_input.size(), origin[pi].second + 1));
        from.to_input[origin[pi].second] = {piece_worst.first, piece_worst.second, piece_thin};
        out.thin_feature_hausdorff_mm = std::max(out.thin_feature_hausdorff_mm, piece_thin);
        if (piece_worst.first > out.outer_hausdorff_mm) {
          out.outer_hausdorff_mm = piece_worst.first;
          out.outer_hausdorff_at = piece.mesh.vertices[piece_worst.second];
          out.outer_hausdorff_on_input = false;
        }
      }
    }
    hausdorff_start = clock;
    // This cut's labels, for the next cut of the band (the last cut's are let go).
    if (store) {
      std::unordered_map<std::uint64_t, MeshedLabel> keep;
      for (std::size_t pi = 0; pi < out.pieces.size(); ++pi) meshed[static_cast<std::size_t>(origin[pi].first)].pieces.push_back(out.pieces[pi]);
      for (MeshedLabel& m : meshed)
        if (m.key != 0 && (m.without_volume || !m.pieces.empty())) {
          m.reused = false;
          keep[m.key] = std::move(m);
        }
      store->labels = std::move(keep);
    }
    if (band_cache && made) band_cache->impl_ = std::move(made);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInvalidArgument, "pieces: out of memory; use larger voxels than " + fmt_mm(h) + " mm");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInternal, std::string("pieces: OpenVDB failed: ") + e.what());
  }

  // Input -> pieces: every input triangle's corners and centroid to the nearest piece. One
  // piece's search tree at a time (memory); a probe asks a piece only when the piece's box is
  // nearer than the best distance so far, and its own label's piece first.
  {
    std::vector<int> piece_of(static_cast<std::size_t>(labels), -1);
    for (std::size_t i = 0; i < out.pieces.size(); ++i) piece_of[static_cast<std::size_t>(out.pieces[i].label)] = static_cast<int>(i);
    std::vector<Eigen::Vector3d> probes;
    std::vector<int> own;
    for (std::size_t f = 0; f < outer_mm.triangles.size(); ++f) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k : outer_mm.triangles[f]) {
        probes.push_back(outer_mm.vertices[static_cast<std::size_t>(k)]);
        c += outer_mm.vertices[static_cast<std::size_t>(k)] / 3;
      }
      probes.push_back(c);
      own.insert(own.end(), 4, piece_of[static_cast<std::size_t>(triangle_label[f])]);
    }
    std::vector<double> best(probes.size(), std::numeric_limits<double>::infinity());
    std::vector<std::size_t> order(out.pieces.size());
    std::iota(order.begin(), order.end(), 0);
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t i : order) {
        const TriangleMesh& pm = out.pieces[i].mesh;
        if (pm.triangles.empty()) continue;
        Eigen::AlignedBox3d box;
        for (const auto& v : pm.vertices) box.extend(v);
        std::vector<std::size_t> ask;
        for (std::size_t j = 0; j < probes.size(); ++j) {
          const bool mine = own[j] == static_cast<int>(i);
          if ((pass == 0) != mine) continue;  // pass 0: own piece; pass 1: the others
          if (pass == 1 && box.exteriorDistance(probes[j]) >= best[j]) continue;
          ask.push_back(j);
        }
        if (ask.empty()) continue;
        const SurfaceDistance piece(pm);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ask.size()), [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t k = r.begin(); k != r.end(); ++k) best[ask[k]] = std::min(best[ask[k]], piece.unsigned_distance(probes[ask[k]]));
        });
      }
    // Input points in the kerf (within a kerf and a voxel of a seam) are apart from the pieces by
    // design: their distance is the seam's, not the outer surface's.
    const double seam_band = kerf + h;
    for (std::size_t j = 0; j < best.size(); ++j) {
      if (!std::isfinite(best[j])) continue;
      const int label = triangle_label[j / 4];
      if (own[j] < 0 || sealed[j / 4]) {  // a sealed cavity's walls, filled on purpose
        out.sealed_cavity_hausdorff_mm = std::max(out.sealed_cavity_hausdorff_mm, best[j]);
        continue;
      }
      if (moved[j / 4]) {
        out.thin_feature_hausdorff_mm = std::max(out.thin_feature_hausdorff_mm, best[j]);
        continue;
      }
      const SeamIndex::Hit seam = seams->nearest((probes[j] - band_origin) / h, label);
      if (seam.label >= 0 && seam.distance * h <= seam_band) {
        out.seam_hausdorff_mm = std::max(out.seam_hausdorff_mm, best[j]);
      } else if (best[j] > out.outer_hausdorff_mm) {
        out.outer_hausdorff_mm = best[j];
        out.outer_hausdorff_at = probes[j];
        out.outer_hausdorff_on_input = true;
      }
    }
  }
  out.seconds.hausdorff = std::chrono::duration<double>(Clock::now() - hausdorff_start).count();
  return out;
}

}  // namespace zomefab
