// The sampled signed-distance volume (OpenVDB's meshToVolume): the only OpenVDB translation unit.
//
// Stored values. meshToVolume stores, at each voxel centre, the exact distance (computed in
// double, stored as float) to the closest of a set of candidate triangles: those that rasterize
// near the voxel, then, while the band grows layer by layer, the closest triangles of its
// neighbours. Renormalization is disabled (it would smooth values near the surface), so a stored
// magnitude is the distance to a real triangle: never smaller than the true distance, and larger
// only where the true closest triangle was not among the candidates. The sign comes from
// OpenVDB's flood fill and intersecting-voxel test.
//
// Measured (a driver outside the tree; models scaled to 400 mm height; stored value minus the
// exact CGAL SurfaceDistance at the nearest voxel centre of random points: uniform in the box
// and within 3 voxels of the surface; then bounds() against the exact value at random points):
//   raw OpenVDB (spot, 1 mm): depth over-estimated by up to 1.98 mm near the medial axis, 79 of
//     15k voxels with the wrong sign (|d| < 0.4 mm; up to 0.85 voxel at 2 mm) -> repaired below.
//   after repair, 1 mm voxels, 77k/77k/62k/62k voxels checked:
//     spot 3.8e-6 mm, nefertiti 0.013 mm, armadillo 0.0044 mm, horse 0.033 mm (max |error|),
//     no sign error; but the bounds at 40k-75k points per model came within 0.15 mm of the
//     margin on nefertiti: some voxels not sampled are off by ~0.15 voxel.
//   0.5 mm (nefertiti): 1.2e-4 mm. 2 mm: nefertiti 0.039 mm; horse 0.066 mm, and one voxel of
//     25k with the wrong sign at |d| = 0.88 voxel (a thin part; not covered by the margin, but
//     harmless to FreeRegion, whose need is >= 4.5 mm, far above such values).
// Margin kept: 0.5 voxel + 1e-4 mm, about 3x the largest error implied (0.15 voxel) and 15x the
// largest sampled. Cost: the bounds are 1 voxel wider (mean width 0.37 -> 1.37 voxel).
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>
#include <cmath>
#include <limits>
#include <mutex>
#include <new>
#include <sstream>
#include <string>

#include "mesh/vdb_closest.hpp"
#include "zomefab/distance_field.hpp"

namespace zomefab {

namespace {

constexpr double kValueMarginVoxels = 0.5;
constexpr double kValueMarginMm = 1e-4;

// Not registered with the tree (IsSafe = false): cheap to make per query; safe because the tree
// never changes after build().
using ConstAccessor = openvdb::tree::ValueAccessor<const openvdb::FloatTree, false>;

// The mesh in OpenVDB's index space: voxel (i,j,k) has its centre at origin + h * (i,j,k).
struct IndexSpaceMesh {
  const TriangleMesh* mesh;
  Eigen::Vector3d origin;
  double inv_h;
  std::size_t polygonCount() const { return mesh->triangles.size(); }
  std::size_t pointCount() const { return mesh->vertices.size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& pos) const {
    const Eigen::Vector3d q = (mesh->vertices[static_cast<std::size_t>(mesh->triangles[n][v])] - origin) * inv_h;
    pos = openvdb::Vec3d(q.x(), q.y(), q.z());
  }
};

std::string fmt_double(double x, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

// The mesh in index space with the angle-weighted pseudo-normals of Baerentzen and Aanaes:
// the sign of (p - q) . n at the closest point q, with n the pseudo-normal of the face, edge or
// vertex q lies on, is the exact inside/outside answer for a closed manifold mesh.
struct PseudoNormalMesh {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  std::vector<Eigen::Vector3d> face_n, vertex_n;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_n;  // per triangle: edges ab, bc, ca

  PseudoNormalMesh(const TriangleMesh& mesh, const Eigen::Vector3d& origin, double inv_h) : t(mesh.triangles) {
    v.reserve(mesh.vertices.size());
    for (const auto& p : mesh.vertices) v.push_back((p - origin) * inv_h);
    face_n.resize(t.size());
    vertex_n.assign(v.size(), Eigen::Vector3d::Zero());
    edge_n.resize(t.size());
    std::unordered_map<std::uint64_t, Eigen::Vector3d> edges;
    auto key = [](int a, int b) { return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b)); };
    for (std::size_t f = 0; f < t.size(); ++f) {
      const Eigen::Vector3d& a = v[static_cast<std::size_t>(t[f][0])];
      const Eigen::Vector3d& b = v[static_cast<std::size_t>(t[f][1])];
      const Eigen::Vector3d& c = v[static_cast<std::size_t>(t[f][2])];
      Eigen::Vector3d n = (b - a).cross(c - a);
      n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
      face_n[f] = n;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& p = v[static_cast<std::size_t>(t[f][k])];
        const Eigen::Vector3d e1 = v[static_cast<std::size_t>(t[f][(k + 1) % 3])] - p, e2 = v[static_cast<std::size_t>(t[f][(k + 2) % 3])] - p;
        const double l = e1.norm() * e2.norm();
        const double angle = l > 0 ? std::acos(std::clamp(e1.dot(e2) / l, -1.0, 1.0)) : 0.0;
        vertex_n[static_cast<std::size_t>(t[f][k])] += angle * n;
        edges.try_emplace(key(t[f][k], t[f][(k + 1) % 3]), Eigen::Vector3d::Zero()).first->second += n;
      }
    }
    for (std::size_t f = 0; f < t.size(); ++f)
      for (int k = 0; k < 3; ++k) edge_n[f][static_cast<std::size_t>(k)] = edges.at(key(t[f][k], t[f][(k + 1) % 3]));
  }

  // Squared distance from p to triangle f; q = the closest point, n = the pseudo-normal there
  // (Ericson, Real-Time Collision Detection 5.1.5, with the feature kept).
  double closest(const Eigen::Vector3d& p, std::size_t f, Eigen::Vector3d* q = nullptr, Eigen::Vector3d* n = nullptr) const {
    const Eigen::Vector3d& a = v[static_cast<std::size_t>(t[f][0])];
    const Eigen::Vector3d& b = v[static_cast<std::size_t>(t[f][1])];
    const Eigen::Vector3d& c = v[static_cast<std::size_t>(t[f][2])];
    Eigen::Vector3d r;
    const Eigen::Vector3d* normal;
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d1 <= 0 && d2 <= 0) {
      r = a, normal = &vertex_n[static_cast<std::size_t>(t[f][0])];
    } else if (d3 >= 0 && d4 <= d3) {
      r = b, normal = &vertex_n[static_cast<std::size_t>(t[f][1])];
    } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
      r = a + (d1 / (d1 - d3)) * ab, normal = &edge_n[f][0];
    } else if (d6 >= 0 && d5 <= d6) {
      r = c, normal = &vertex_n[static_cast<std::size_t>(t[f][2])];
    } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
      r = a + (d2 / (d2 - d6)) * ac, normal = &edge_n[f][2];
    } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
      r = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), normal = &edge_n[f][1];
    } else {
      const double den = 1 / (va + vb + vc);
      r = a + ab * (vb * den) + ac * (vc * den), normal = &face_n[f];
    }
    if (q) *q = r;
    if (n) *n = *normal;
    return (p - r).squaredNorm();
  }
};

using detail::Int32Tree;

// OpenVDB grows the band from the surface by giving each new voxel the closest of its
// neighbours' closest triangles, within a Manhattan limit; near the medial axis the true closest
// triangle can be missed (measured: stored depths up to 2 voxels too large deep inside spot).
// This propagates closest triangles again between the 26 neighbours until nothing improves, then
// rewrites every stored value as the exact distance (double, then float) to its closest
// triangle, and the sign of every value within 2 voxels of the surface from the pseudo-normals
// (OpenVDB's sign test flips some voxels the surface passes through). Returns the sweeps made.
int correct_values(openvdb::FloatTree& dist, Int32Tree& index, const PseudoNormalMesh& mesh, double h) {
  using FloatLeaf = openvdb::FloatTree::LeafNodeType;
  std::vector<FloatLeaf*> dleaves;
  dist.getNodes(dleaves);
  const auto ntri = static_cast<openvdb::Int32>(mesh.t.size());
  const int sweeps = detail::propagate_closest_triangles(
      dist, index, ntri, [&](const Eigen::Vector3d& p, std::size_t k) { return mesh.closest(p, k); });
  // OpenVDB trims exterior voxels whose (over-estimated) value is beyond the band; some are
  // truly within it. Grow the band again from its outer layer with the same exact propagation,
  // so that "not stored" means "at least the band outside" (the bound relies on it).
  {
    const double band = static_cast<double>(dist.background()) / h;  // in voxels
    openvdb::tree::ValueAccessor<openvdb::FloatTree> dacc(dist);
    openvdb::tree::ValueAccessor<Int32Tree> iacc(index);
    openvdb::BoolTree visited(false);
    openvdb::tree::ValueAccessor<openvdb::BoolTree> vacc(visited);
    std::vector<openvdb::Coord> frontier, next;
    for (std::size_t i = 0; i < dleaves.size(); ++i)
      for (auto it = dleaves[i]->cbeginValueOn(); it; ++it)
        if (*it > 0 && *it > static_cast<float>((band - 2) * h)) frontier.push_back(it.getCoord());
    std::vector<openvdb::Int32> cand;
    while (!frontier.empty()) {
      next.clear();
      for (const openvdb::Coord& u : frontier)
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) {
              const openvdb::Coord w = u.offsetBy(dx, dy, dz);
              if (dacc.isValueOn(w) || dacc.getValue(w) < 0 || vacc.isValueOn(w)) continue;
              vacc.setValueOn(w);  // each voxel is tried once
              const Eigen::Vector3d p(w.x(), w.y(), w.z());
              cand.clear();
              double best_d2 = std::numeric_limits<double>::infinity();
              openvdb::Int32 best = -1;
              for (int ex = -1; ex <= 1; ++ex)
                for (int ey = -1; ey <= 1; ++ey)
                  for (int ez = -1; ez <= 1; ++ez) {
                    const openvdb::Coord n = w.offsetBy(ex, ey, ez);
                    openvdb::Int32 k;
                    if (!dacc.isValueOn(n) || !iacc.probeValue(n, k) || k < 0 || k >= ntri) continue;
                    if (std::find(cand.begin(), cand.end(), k) != cand.end()) continue;
                    cand.push_back(k);
                    const double d2 = mesh.closest(p, static_cast<std::size_t>(k));
                    if (d2 < best_d2) best_d2 = d2, best = k;
                  }
              if (best < 0 || std::sqrt(best_d2) >= band) continue;
              dacc.setValueOn(w, static_cast<float>(std::sqrt(best_d2) * h));  // sign fixed below
              iacc.setValueOn(w, best);
              next.push_back(w);
            }
      frontier.swap(next);
    }
  }
  // The grown band's voxels too (for_each_closest_voxel lists the leaves afresh).
  detail::for_each_closest_voxel(dist, index, ntri, [&](auto& it, openvdb::Int32 k, const openvdb::Coord& ijk) {
    const Eigen::Vector3d p(ijk.x(), ijk.y(), ijk.z());
    Eigen::Vector3d q, n;
    const double d = std::sqrt(mesh.closest(p, static_cast<std::size_t>(k), &q, &n));
    if (!std::isfinite(d)) return;
    bool outside = *it > 0;
    if (d < 2) {
      const double side = (p - q).dot(n);
      if (std::isfinite(side) && side != 0) outside = side > 0;  // degenerate faces: no normal
    }
    it.setValue(static_cast<float>((outside ? d : -d) * h));
  });
  return sweeps;
}

}  // namespace

struct DistanceField::Impl {
  openvdb::FloatGrid::Ptr grid;
  double h = 1;
  double inv_h = 1;
  Eigen::Vector3d origin;
  Eigen::AlignedBox3d mesh_box;
  Eigen::Vector3d qlo, qhi;   // index-space box where the 8 voxels are looked up
  float exterior_threshold;   // stored (OpenVDB sign: + outside) at or above this: beyond the band
  double band_mm;             // the exterior band: a value beyond it is at least this far outside
  double margin;              // value_margin_mm
  int sweeps = 0;             // of correct_values

  // Bounds for points where no voxel is looked up: the model lies within mesh_box.
  DistanceField::Bounds far_bounds(const Eigen::Vector3d& p) const {
    double far = 0;  // the unsigned distance is at most that to any vertex, so to the farthest box corner
    for (int c = 0; c < 8; ++c) far = std::max(far, (p - mesh_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c))).norm());
    const double out = mesh_box.exteriorDistance(p);
    if (out > 0 || !std::isfinite(out)) return {-far, std::isfinite(out) ? -out : -far};
    // Inside the box: the way out to the nearest box face crosses the surface.
    const double to_face = std::min((p - mesh_box.min()).minCoeff(), (mesh_box.max() - p).minCoeff());
    return {-far, to_face};
  }
};

DistanceField::DistanceField(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DistanceField::~DistanceField() = default;
DistanceField::DistanceField(DistanceField&&) noexcept = default;
DistanceField& DistanceField::operator=(DistanceField&&) noexcept = default;

Result<DistanceField> DistanceField::build(const TriangleMesh& mesh, double voxel_mm) {
  DistanceFieldOptions options;
  options.voxel_mm = voxel_mm;
  return build(mesh, options);
}

Result<DistanceField> DistanceField::build(const TriangleMesh& mesh, const DistanceFieldOptions& options) {
  const double h = options.voxel_mm;
  if (!std::isfinite(h) || h <= 0)
    return make_error(ErrorCode::kInvalidArgument, "distance field: the voxel size must be a positive number of millimetres (got " + fmt_double(h) + ")");
  const double band = options.exterior_band_voxels;
  if (!std::isfinite(band) || band < 1 || band > 100)
    return make_error(ErrorCode::kInvalidArgument, "distance field: the exterior band must be 1 to 100 voxels (got " + fmt_double(band) + ")");
  if (mesh.triangles.empty()) return make_error(ErrorCode::kInvalidMesh, "distance field: the mesh has no triangles");
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) return make_error(ErrorCode::kInvalidMesh, "distance field: the mesh has a non-finite coordinate");
    box.extend(v);
  }
  for (const auto& t : mesh.triangles)
    for (int i : t)
      if (i < 0 || static_cast<std::size_t>(i) >= mesh.vertices.size())
        return make_error(ErrorCode::kInvalidMesh, "distance field: a triangle refers to a missing vertex");

  // Memory guard: the voxels of the bounding box padded by the band (what a filled model may
  // touch; the build's peak is about 13 bytes a stored voxel, docs/design.md).
  const double pad = band + 2;
  auto box_voxels = [&](double size) {
    const Eigen::Vector3d n = (box.sizes() / size).array().ceil() + 2 * pad + 1;
    return n.x() * n.y() * n.z();
  };
  const double voxels = box_voxels(h);
  if (!(voxels <= options.max_voxels)) {
    double ok = h * std::cbrt(voxels / options.max_voxels);
    while (box_voxels(ok) > options.max_voxels) ok *= 1.01;
    const Eigen::Vector3d n = (box.sizes() / h).array().ceil() + 2 * pad + 1;
    return make_error(ErrorCode::kInvalidArgument,
                      "distance field: " + fmt_double(n.x(), 6) + " x " + fmt_double(n.y(), 6) + " x " + fmt_double(n.z(), 6) +
                          " voxels of " + fmt_double(h) + " mm (" + fmt_double(voxels) + ") exceed the limit of " +
                          fmt_double(options.max_voxels) + "; use voxels of at least " + fmt_double(std::ceil(ok * 100) / 100) + " mm");
  }

  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });

  auto impl = std::make_unique<Impl>();
  impl->h = h;
  impl->inv_h = 1 / h;
  impl->mesh_box = box;
  // Voxel centres on a grid anchored at the box corner, minus the padding: small index values.
  impl->origin = box.min() - Eigen::Vector3d::Constant(pad * h);
  impl->margin = kValueMarginVoxels * h + kValueMarginMm;

  const IndexSpaceMesh adapter{&mesh, impl->origin, impl->inv_h};
  openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(h);
  xform->postTranslate(openvdb::Vec3d(impl->origin.x(), impl->origin.y(), impl->origin.z()));
  try {
    // The interior band is infinite: every voxel inside gets its distance, however deep.
    openvdb::Int32Grid closest_triangle;
    impl->grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *xform, static_cast<float>(band),
                                                                   std::numeric_limits<float>::max(),
                                                                   openvdb::tools::DISABLE_RENORMALIZATION, &closest_triangle);
    if (impl->grid) {
      const PseudoNormalMesh exact(mesh, impl->origin, impl->inv_h);
      impl->sweeps = correct_values(impl->grid->tree(), closest_triangle.tree(), exact, h);
    }
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInvalidArgument, "distance field: out of memory; use larger voxels than " + fmt_double(h) + " mm");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInternal, std::string("distance field: OpenVDB failed: ") + e.what());
  }
  if (!impl->grid || impl->grid->tree().activeVoxelCount() == 0)
    return make_error(ErrorCode::kInvalidMesh, "distance field: the mesh gave an empty volume (no closed surface at " + fmt_double(h) + " mm voxels?)");

  const float bg = impl->grid->background();  // OpenVDB's exterior value: band * h
  impl->band_mm = static_cast<double>(bg);
  // Active exterior values are < bg (the rest is trimmed to bg); anything this close to bg is
  // taken as "beyond the band" (only an upper bound), which is conservative.
  impl->exterior_threshold = bg * (1 - 1e-5f);
  const openvdb::CoordBBox active = impl->grid->evalActiveVoxelBoundingBox();
  impl->qlo = Eigen::Vector3d(active.min().x(), active.min().y(), active.min().z()).array() - 1;
  impl->qhi = Eigen::Vector3d(active.max().x(), active.max().y(), active.max().z()).array() + 1;
  return DistanceField(std::move(impl));
}

double DistanceField::voxel_mm() const { return impl_->h; }
double DistanceField::value_margin_mm() const { return impl_->margin; }
const Eigen::AlignedBox3d& DistanceField::mesh_box() const { return impl_->mesh_box; }
std::size_t DistanceField::stored_voxels() const { return static_cast<std::size_t>(impl_->grid->tree().activeVoxelCount()); }
std::size_t DistanceField::memory_bytes() const { return static_cast<std::size_t>(impl_->grid->tree().memUsage()); }

DistanceField::Bounds DistanceField::bounds(const Eigen::Vector3d& p) const {
  const Impl& f = *impl_;
  const Eigen::Vector3d q = (p - f.origin) * f.inv_h;
  // Outside the looked-up box (or NaN): every voxel there is beyond the band.
  if (!(q.x() >= f.qlo.x() && q.y() >= f.qlo.y() && q.z() >= f.qlo.z() && q.x() <= f.qhi.x() && q.y() <= f.qhi.y() &&
        q.z() <= f.qhi.z())) {
    return f.far_bounds(p);
  }
  const int ix = static_cast<int>(std::floor(q.x())), iy = static_cast<int>(std::floor(q.y())), iz = static_cast<int>(std::floor(q.z()));
  const double tx = q.x() - ix, ty = q.y() - iy, tz = q.z() - iz;
  ConstAccessor acc(f.grid->constTree());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lower = -kInf, upper = kInf;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const float v = acc.getValue(openvdb::Coord(ix + dx, iy + dy, iz + dz));
    const double ex = dx ? 1 - tx : tx, ey = dy ? 1 - ty : ty, ez = dz ? 1 - tz : tz;
    const double d = f.h * std::sqrt(ex * ex + ey * ey + ez * ez);  // |p - c_i|
    if (v >= f.exterior_threshold) {
      // Beyond the band: the true signed distance there is at most -band.
      upper = std::min(upper, -f.band_mm + d);
      continue;
    }
    if (!(v > -1e30f)) continue;  // an interior value OpenVDB never filled: no information
    const double s = -static_cast<double>(v);  // positive inside
    lower = std::max(lower, s - d);
    upper = std::min(upper, s + d);
  }
  if (lower == -kInf || upper == kInf) {
    const Bounds far = f.far_bounds(p);
    if (lower == -kInf) lower = far.lower + f.margin;
    if (upper == kInf) upper = far.upper - f.margin;
  }
  return {lower - f.margin, upper + f.margin};
}

double DistanceField::estimate(const Eigen::Vector3d& p) const {
  const Impl& f = *impl_;
  const Eigen::Vector3d q = (p - f.origin) * f.inv_h;
  if (!(q.x() >= f.qlo.x() && q.y() >= f.qlo.y() && q.z() >= f.qlo.z() && q.x() <= f.qhi.x() && q.y() <= f.qhi.y() &&
        q.z() <= f.qhi.z())) {
    const Bounds far = f.far_bounds(p);
    return far.upper;
  }
  const int ix = static_cast<int>(std::floor(q.x())), iy = static_cast<int>(std::floor(q.y())), iz = static_cast<int>(std::floor(q.z()));
  const double tx = q.x() - ix, ty = q.y() - iy, tz = q.z() - iz;
  ConstAccessor acc(f.grid->constTree());
  double sum = 0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
    sum += w * -static_cast<double>(acc.getValue(openvdb::Coord(ix + dx, iy + dy, iz + dz)));
  }
  return sum;
}

DistanceField::Voxel DistanceField::nearest_voxel(const Eigen::Vector3d& p) const {
  const Impl& f = *impl_;
  const Eigen::Vector3d q = ((p - f.origin) * f.inv_h).array().round();
  const Eigen::Vector3d lo = f.qlo.array() - 1, hi = f.qhi.array() + 1;
  const Eigen::Vector3d qc = q.cwiseMax(lo).cwiseMin(hi);
  const openvdb::Coord ijk(static_cast<int>(qc.x()), static_cast<int>(qc.y()), static_cast<int>(qc.z()));
  ConstAccessor acc(f.grid->constTree());
  const float v = acc.getValue(ijk);
  return {f.origin + f.h * qc, -static_cast<double>(v), acc.isValueOn(ijk)};
}

}  // namespace zomefab
