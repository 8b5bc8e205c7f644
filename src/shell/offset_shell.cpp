// The shell's inner surface: OpenVDB signed-distance band, repaired, meshed at -thickness.
// One OpenVDB translation unit (besides src/mesh/vdb_distance.cpp).
//
// 1. meshToVolume (renormalization off) over a band of ceil(t/h) + 3 voxels inside and 2 outside,
//    keeping each voxel's closest triangle. Its magnitudes are distances to real triangles (never
//    too small), too large where the true closest triangle was missed (up to ~2 voxels deep
//    inside, see vdb_distance.cpp). As there, closest triangles are re-propagated between the 26
//    neighbours until nothing improves and every value is rewritten as the exact distance (double)
//    to its closest triangle. OpenVDB's sign slips are within ~0.85 voxel of the surface; with
//    voxel <= t/2 no edge crossing -t has an endpoint there (its endpoints' depths differ by at
//    most one voxel), so signs are kept as they are.
// 2. Inactive values are reset by a signed flood fill (inside: deeper than the band), so that
//    nothing but the band is seen by the mesher.
// 3. volumeToMesh at isovalue -t (VDB: negative inside); quads split along the shorter diagonal
//    (both halves keep the quad's winding), faces with a repeated vertex dropped; the whole mesh
//    reversed if needed so its signed volume is negative (faces into the hollow).
// 4. Checked: closed and manifold (analyze_mesh); measured: max | d(vertex, outer) - t | with
//    CGAL's exact distance, and triangles whose normal points toward the outer surface.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "zomefab/free_region.hpp"
#include "mesh/vdb_closest.hpp"
#include "zomefab/shell.hpp"

namespace zomefab {

namespace {

using detail::Int32Tree;

std::string fmt(double x, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

// The mesh in index space: voxel (i,j,k) has its centre at origin + h * (i,j,k).
struct IndexMesh {
  std::vector<Eigen::Vector3d> v;
  const std::vector<std::array<int, 3>>* t;
  std::size_t polygonCount() const { return t->size(); }
  std::size_t pointCount() const { return v.size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t k, openvdb::Vec3d& pos) const {
    const Eigen::Vector3d& q = v[static_cast<std::size_t>((*t)[n][k])];
    pos = openvdb::Vec3d(q.x(), q.y(), q.z());
  }
  // Squared distance from p to triangle f (Ericson, Real-Time Collision Detection 5.1.5).
  double dist2(const Eigen::Vector3d& p, std::size_t f) const {
    const Eigen::Vector3d& a = v[static_cast<std::size_t>((*t)[f][0])];
    const Eigen::Vector3d& b = v[static_cast<std::size_t>((*t)[f][1])];
    const Eigen::Vector3d& c = v[static_cast<std::size_t>((*t)[f][2])];
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + (d1 / (d1 - d3)) * ab)).squaredNorm();
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + (d2 / (d2 - d6)) * ac)).squaredNorm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b))).squaredNorm();
    const double den = 1 / (va + vb + vc);
    return (p - (a + ab * (vb * den) + ac * (vc * den))).squaredNorm();
  }
};

// Re-propagates closest triangles between the 26 neighbours until nothing improves, then
// rewrites every active value as the exact distance (index units * h) with OpenVDB's sign.
int repair(openvdb::FloatTree& dist, Int32Tree& index, const IndexMesh& mesh, double h) {
  using FloatLeaf = openvdb::FloatTree::LeafNodeType;
  using IndexLeaf = Int32Tree::LeafNodeType;
  std::vector<FloatLeaf*> dleaves;
  dist.getNodes(dleaves);
  std::vector<IndexLeaf*> ileaves(dleaves.size());
  for (std::size_t i = 0; i < dleaves.size(); ++i) ileaves[i] = index.probeLeaf(dleaves[i]->origin());
  const auto ntri = static_cast<openvdb::Int32>(mesh.t->size());
  const int sweeps = detail::propagate_closest_triangles(
      dist, index, ntri, [&](const Eigen::Vector3d& p, std::size_t k) { return mesh.dist2(p, k); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dleaves.size()), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (!ileaves[i]) continue;
      for (auto it = dleaves[i]->beginValueOn(); it; ++it) {
        const openvdb::Int32 k = ileaves[i]->getValue(it.pos());
        if (k < 0 || k >= ntri) continue;
        const openvdb::Coord ijk = it.getCoord();
        const double d = std::sqrt(mesh.dist2(Eigen::Vector3d(ijk.x(), ijk.y(), ijk.z()), static_cast<std::size_t>(k)));
        if (!std::isfinite(d)) continue;
        it.setValue(static_cast<float>((*it > 0 ? d : -d) * h));
      }
    }
  });
  return sweeps;
}

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[static_cast<std::size_t>(t[0])].dot(m.vertices[static_cast<std::size_t>(t[1])].cross(m.vertices[static_cast<std::size_t>(t[2])]));
  return v / 6;
}

// Band layers stored per unit of surface area (in voxels): interior + exterior + the surface layer.
double band_layers(double t, double h) { return std::ceil(t / h) + 3 + 2 + 1; }

}  // namespace

Result<Shell> make_shell(const TriangleMesh& outer_mm, const ShellOptions& options) {
  const double t = options.thickness_mm, h = options.voxel_mm;
  if (!std::isfinite(t) || t <= 0)
    return make_error(ErrorCode::kInvalidArgument, "shell: the thickness must be a positive number of millimetres (got " + fmt(t) + ")");
  if (!std::isfinite(h) || h <= 0)
    return make_error(ErrorCode::kInvalidArgument, "shell: the voxel size must be a positive number of millimetres (got " + fmt(h) + ")");
  if (h > t / 2)
    return make_error(ErrorCode::kInvalidArgument, "shell: the voxel size (" + fmt(h) + " mm) must be at most half the thickness (" + fmt(t / 2) + " mm)");
  if (!std::isfinite(options.adaptivity) || options.adaptivity < 0 || options.adaptivity > 1)
    return make_error(ErrorCode::kInvalidArgument, "shell: the adaptivity must be in [0, 1] (got " + fmt(options.adaptivity) + ")");
  if (outer_mm.triangles.empty()) return make_error(ErrorCode::kInvalidMesh, "shell: the mesh has no triangles");
  Eigen::AlignedBox3d box;
  for (const auto& v : outer_mm.vertices) {
    if (!v.allFinite()) return make_error(ErrorCode::kInvalidMesh, "shell: the mesh has a non-finite coordinate");
    box.extend(v);
  }
  double area = 0;
  for (const auto& tri : outer_mm.triangles) {
    for (int i : tri)
      if (i < 0 || static_cast<std::size_t>(i) >= outer_mm.vertices.size())
        return make_error(ErrorCode::kInvalidMesh, "shell: a triangle refers to a missing vertex");
    const Eigen::Vector3d& a = outer_mm.vertices[static_cast<std::size_t>(tri[0])];
    area += 0.5 * (outer_mm.vertices[static_cast<std::size_t>(tri[1])] - a).cross(outer_mm.vertices[static_cast<std::size_t>(tri[2])] - a).norm();
  }
  // Memory guard on the stored band (not the bounding box: only a band is stored).
  const auto estimate = [&](double size) { return area / (size * size) * band_layers(t, size); };
  if (!(estimate(h) <= options.max_voxels)) {
    double ok = h * std::sqrt(estimate(h) / options.max_voxels);
    while (estimate(ok) > options.max_voxels) ok *= 1.01;
    std::string advice = ok <= t / 2 ? "use voxels of at least " + fmt(std::ceil(ok * 100) / 100) + " mm"
                                     : "no voxel size of at most half the thickness fits; raise the limit or scale the model down";
    return make_error(ErrorCode::kInvalidArgument, "shell: about " + fmt(estimate(h)) + " voxels of " + fmt(h) +
                                                       " mm exceed the limit of " + fmt(options.max_voxels) + "; " + advice);
  }

  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });

  Shell shell;
  shell.outer = outer_mm;
  shell.outer_volume_mm3 = signed_volume(outer_mm);

  const double in_band = std::ceil(t / h) + 3, ex_band = 2;
  const Eigen::Vector3d origin = box.min() - Eigen::Vector3d::Constant((ex_band + 2) * h);
  IndexMesh mesh;
  mesh.t = &outer_mm.triangles;
  mesh.v.reserve(outer_mm.vertices.size());
  for (const auto& p : outer_mm.vertices) mesh.v.push_back((p - origin) / h);

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  TriangleMesh& inner = shell.inner;
  try {
    openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(h);
    xform->postTranslate(openvdb::Vec3d(origin.x(), origin.y(), origin.z()));
    openvdb::FloatGrid::Ptr grid;
    {
      openvdb::Int32Grid closest;
      grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(mesh, *xform, static_cast<float>(ex_band), static_cast<float>(in_band),
                                                              openvdb::tools::DISABLE_RENORMALIZATION, &closest);
      if (!grid || grid->tree().activeVoxelCount() == 0)
        return make_error(ErrorCode::kInvalidMesh, "shell: the mesh gave an empty volume (not closed at " + fmt(h) + " mm voxels?)");
      shell.repair_sweeps = repair(grid->tree(), closest.tree(), mesh, h);
    }
    shell.stored_voxels = static_cast<std::size_t>(grid->tree().activeVoxelCount());
    // Inactive values: outside = +band, inside = deeper than the band (never mistaken for the iso).
    openvdb::tools::signedFloodFillWithValues(grid->tree(), static_cast<float>(ex_band * h), static_cast<float>(-(in_band + 1) * h));
    openvdb::tools::volumeToMesh(*grid, points, tris, quads, -t, options.adaptivity, true);

    inner.vertices.reserve(points.size());
    for (const auto& p : points) inner.vertices.emplace_back(p.x(), p.y(), p.z());
    points = {};
    // The winding OpenVDB gives, as a sign: +1 if its output is already wound into the hollow
    // (negative signed volume), -1 if it must be reversed.
    double vol = 0;
    const auto& V = inner.vertices;
    for (const auto& q : quads) vol += V[q[0]].dot(V[q[1]].cross(V[q[2]])) + V[q[0]].dot(V[q[2]].cross(V[q[3]]));
    for (const auto& tr : tris) vol += V[tr[0]].dot(V[tr[1]].cross(V[tr[2]]));
    const double sigma = vol > 0 ? -1.0 : 1.0;
    // Each quad is split along the diagonal whose two triangles both face the hollow (the
    // direction of decreasing distance, -grad phi, sampled at the triangle's centroid), the
    // shorter one if both do; faces with a repeated corner are dropped.
    std::vector<std::array<int, 6>> split(quads.size());
    tbb::combinable<std::size_t> dropped([] { return std::size_t{0}; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, quads.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler(grid->getConstAccessor(), grid->transform());
      const auto phi = [&](const Eigen::Vector3d& x) { return static_cast<double>(sampler.wsSample(openvdb::Vec3d(x.x(), x.y(), x.z()))); };
      const auto facing = [&](unsigned a, unsigned b, unsigned c) {  // cos(normal, -grad phi); +1: into the hollow
        const Eigen::Vector3d n = sigma * (V[b] - V[a]).cross(V[c] - V[a]);
        const Eigen::Vector3d m = (V[a] + V[b] + V[c]) / 3;
        Eigen::Vector3d g;
        for (int k = 0; k < 3; ++k) {
          Eigen::Vector3d e = Eigen::Vector3d::Zero();
          e[k] = h;
          g[k] = phi(m - e) - phi(m + e);
        }
        const double l = n.norm() * g.norm();
        return l > 0 ? n.dot(g) / l : -1.0;
      };
      std::size_t& drop = dropped.local();
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const auto& q = quads[i];
        std::array<int, 6>& out = split[i];
        out.fill(-1);
        std::array<unsigned, 4> u{};
        int n = 0;
        for (int k = 0; k < 4; ++k)
          if (q[k] != q[(k + 3) % 4]) u[static_cast<std::size_t>(n++)] = q[k];
        if (n == 3 && u[0] != u[2]) {
          out = {static_cast<int>(u[0]), static_cast<int>(u[1]), static_cast<int>(u[2]), -1, -1, -1};
          continue;
        }
        if (n != 4 || q[0] == q[2] || q[1] == q[3]) {
          ++drop;
          continue;
        }
        const bool short02 = (V[q[0]] - V[q[2]]).squaredNorm() <= (V[q[1]] - V[q[3]]).squaredNorm();
        const auto quality = [&](bool d02) {
          return d02 ? std::min(facing(q[0], q[1], q[2]), facing(q[0], q[2], q[3])) : std::min(facing(q[0], q[1], q[3]), facing(q[1], q[2], q[3]));
        };
        bool d02 = short02;
        if (quality(short02) <= 0 && quality(!short02) > quality(short02)) d02 = !short02;
        if (d02) {
          out = {static_cast<int>(q[0]), static_cast<int>(q[1]), static_cast<int>(q[2]), static_cast<int>(q[0]), static_cast<int>(q[2]), static_cast<int>(q[3])};
        } else {
          out = {static_cast<int>(q[0]), static_cast<int>(q[1]), static_cast<int>(q[3]), static_cast<int>(q[1]), static_cast<int>(q[2]), static_cast<int>(q[3])};
        }
      }
    });
    shell.dropped_degenerate = dropped.combine([](std::size_t a, std::size_t b) { return a + b; });
    inner.triangles.reserve(2 * quads.size() + tris.size());
    for (const auto& o : split) {
      if (o[0] >= 0) inner.triangles.push_back({o[0], o[1], o[2]});
      if (o[3] >= 0) inner.triangles.push_back({o[3], o[4], o[5]});
    }
    for (const auto& tr : tris) {
      if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2]) {
        ++shell.dropped_degenerate;
        continue;
      }
      inner.triangles.push_back({static_cast<int>(tr[0]), static_cast<int>(tr[1]), static_cast<int>(tr[2])});
    }
    if (sigma < 0)
      for (auto& tr : inner.triangles) std::swap(tr[1], tr[2]);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInvalidArgument, "shell: out of memory; use larger voxels than " + fmt(h) + " mm");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInvalidMesh, std::string("shell: OpenVDB failed: ") + e.what());
  }
  quads = {};
  tris = {};
  // Vertices no triangle uses are removed.
  {
    std::vector<int> remap(inner.vertices.size(), -1);
    std::vector<Eigen::Vector3d> kept;
    kept.reserve(inner.vertices.size());
    for (auto& tr : inner.triangles)
      for (int& i : tr) {
        if (remap[static_cast<std::size_t>(i)] < 0) {
          remap[static_cast<std::size_t>(i)] = static_cast<int>(kept.size());
          kept.push_back(inner.vertices[static_cast<std::size_t>(i)]);
        }
        i = remap[static_cast<std::size_t>(i)];
      }
    inner.vertices = std::move(kept);
  }

  if (!inner.triangles.empty()) {
    const MeshReport report = analyze_mesh(inner);
    if (!report.closed() || !report.manifold() || !report.consistently_oriented())
      return make_error(ErrorCode::kInvalidMesh, "shell: the inner surface at " + fmt(h) + " mm voxels is not a closed consistent manifold (" +
                                                     std::to_string(report.open_edges) + " open edges, " +
                                                     std::to_string(report.nonmanifold_edges) + " non-manifold edges, " +
                                                     std::to_string(report.nonmanifold_vertices) + " non-manifold vertices, " +
                                                     std::to_string(report.misoriented_edges) + " misoriented edges)");
    shell.inner_components = report.components;
    shell.inner_volume_mm3 = -signed_volume(inner);

    // Measured offset error and flipped triangles, against the exact surface.
    const SurfaceDistance exact(outer_mm);
    (void)exact.unsigned_distance(inner.vertices.front());  // builds any lazy search structure once
    tbb::combinable<double> worst([] { return 0.0; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, inner.vertices.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      double& w = worst.local();
      for (std::size_t i = r.begin(); i != r.end(); ++i) w = std::max(w, std::abs(exact.unsigned_distance(inner.vertices[i]) - t));
    });
    shell.inner_offset_error_mm = worst.combine([](double a, double b) { return std::max(a, b); });
    tbb::combinable<std::size_t> flipped([] { return std::size_t{0}; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, inner.triangles.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      std::size_t& f = flipped.local();
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const auto& tr = inner.triangles[i];
        const Eigen::Vector3d& a = inner.vertices[static_cast<std::size_t>(tr[0])];
        const Eigen::Vector3d& b = inner.vertices[static_cast<std::size_t>(tr[1])];
        const Eigen::Vector3d& c = inner.vertices[static_cast<std::size_t>(tr[2])];
        const Eigen::Vector3d centroid = (a + b + c) / 3, n = (b - a).cross(c - a);
        // Facing the hollow: away from the outer surface.
        if ((exact.closest_point(centroid) - centroid).dot(n) > 0) ++f;
      }
    });
    shell.flipped_triangles = flipped.combine([](std::size_t a, std::size_t b) { return a + b; });
  }
  shell.shell_volume_mm3 = shell.outer_volume_mm3 - shell.inner_volume_mm3;
  return shell;
}

}  // namespace zomefab
