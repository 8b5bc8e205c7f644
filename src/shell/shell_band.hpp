// Shared by the shell's OpenVDB translation units (offset_shell.cpp: the inner surface;
// cut_pieces.cpp: the pieces): the model's signed-distance band with exact values and each
// voxel's closest triangle, and the meshing of a level set into triangles. Private.
//
// Band: meshToVolume (renormalization off) keeping each voxel's closest triangle. Its
// magnitudes are distances to real triangles (never too small), too large where the true
// closest triangle was missed (up to ~2 voxels deep inside, see vdb_distance.cpp). Closest
// triangles are re-propagated between the 26 neighbours until nothing improves and every value
// is rewritten as the exact distance (double) to its closest triangle. OpenVDB's sign slips are
// within ~0.85 voxel of the surface; with voxel <= t/2 no edge crossing -t has an endpoint there,
// so signs are kept as they are. Inactive values are reset by a signed flood fill.
#pragma once
#include "mesh/triangle_geometry.hpp"
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/vdb_closest.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab::detail {

inline std::string fmt_mm(double x, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

inline void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}


// Trilinear samples of a grid at world points, for one thread. It owns its accessor: OpenVDB's
// GridSampler keeps a pointer to the one it is given, and a temporary getConstAccessor() died at
// the end of the statement (AddressSanitizer: stack-use-after-scope in 17 tests).
class FieldSampler {
 public:
  explicit FieldSampler(const openvdb::FloatGrid& grid) : accessor_(grid.getConstAccessor()), sampler_(accessor_, grid.transform()) {}
  FieldSampler(const FieldSampler&) = delete;
  FieldSampler& operator=(const FieldSampler&) = delete;
  double operator()(const Eigen::Vector3d& x) const { return sampler_.wsSample(openvdb::Vec3d(x.x(), x.y(), x.z())); }

 private:
  openvdb::FloatGrid::ConstAccessor accessor_;
  openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler_;
};

inline double point_triangle_dist2(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (p - closest_point_on_triangle(p, a, b, c)).squaredNorm();
}

// The mesh in index space: voxel (i,j,k) has its centre at origin + h * (i,j,k).
struct IndexMesh {
  std::vector<Eigen::Vector3d> v;
  const std::vector<std::array<int, 3>>* t = nullptr;
  std::size_t polygonCount() const { return t->size(); }
  std::size_t pointCount() const { return v.size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t k, openvdb::Vec3d& pos) const {
    const Eigen::Vector3d& q = v[static_cast<std::size_t>((*t)[n][k])];
    pos = openvdb::Vec3d(q.x(), q.y(), q.z());
  }
  Eigen::Vector3d closest(const Eigen::Vector3d& p, std::size_t f) const {
    const auto& tri = (*t)[f];
    return closest_point_on_triangle(p, v[static_cast<std::size_t>(tri[0])], v[static_cast<std::size_t>(tri[1])], v[static_cast<std::size_t>(tri[2])]);
  }
  double dist2(const Eigen::Vector3d& p, std::size_t f) const { return (p - closest(p, f)).squaredNorm(); }
};

inline double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[static_cast<std::size_t>(t[0])].dot(m.vertices[static_cast<std::size_t>(t[1])].cross(m.vertices[static_cast<std::size_t>(t[2])]));
  return v / 6;
}

inline double surface_area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& p = m.vertices[static_cast<std::size_t>(t[0])];
    a += 0.5 * (m.vertices[static_cast<std::size_t>(t[1])] - p).cross(m.vertices[static_cast<std::size_t>(t[2])] - p).norm();
  }
  return a;
}

// Band layers stored per unit of surface area (in voxels): interior + exterior + the surface layer.
inline double band_layers(double t, double h) { return std::ceil(t / h) + 3 + 2 + 1; }

struct DistanceBand {
  openvdb::FloatGrid::Ptr dist;      // signed distance, mm, negative inside; exact on the band
  openvdb::Int32Grid::Ptr closest;   // closest triangle per band voxel
  IndexMesh mesh;                    // the model in index space
  Eigen::Vector3d origin;            // world position of voxel (0,0,0)
  double h = 0;
  float ex_band_mm = 0, in_band_mm = 0;  // inactive values: outside / inside
  int repair_sweeps = 0;
};

// The band of `outer_mm` at voxel h: in_band voxels inside, ex_band outside. Throws what
// OpenVDB throws (std::bad_alloc, openvdb exceptions); an empty grid gives dist == nullptr.
inline DistanceBand make_distance_band(const TriangleMesh& outer_mm, double h, double in_band, double ex_band) {
  init_openvdb();
  DistanceBand band;
  band.h = h;
  Eigen::AlignedBox3d box;
  for (const auto& v : outer_mm.vertices) box.extend(v);
  band.origin = box.min() - Eigen::Vector3d::Constant((ex_band + 2) * h);
  band.mesh.t = &outer_mm.triangles;
  band.mesh.v.reserve(outer_mm.vertices.size());
  for (const auto& p : outer_mm.vertices) band.mesh.v.push_back((p - band.origin) / h);
  openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(h);
  xform->postTranslate(openvdb::Vec3d(band.origin.x(), band.origin.y(), band.origin.z()));
  band.closest = openvdb::Int32Grid::create(-1);
  band.dist = openvdb::tools::meshToVolume<openvdb::FloatGrid>(band.mesh, *xform, static_cast<float>(ex_band), static_cast<float>(in_band),
                                                               openvdb::tools::DISABLE_RENORMALIZATION, band.closest.get());
  if (!band.dist || band.dist->tree().activeVoxelCount() == 0) {
    band.dist = nullptr;
    return band;
  }
  // Re-propagate closest triangles, then rewrite every value as the exact distance.
  openvdb::FloatTree& dist = band.dist->tree();
  Int32Tree& index = band.closest->tree();
  const IndexMesh& mesh = band.mesh;
  const auto ntri = static_cast<openvdb::Int32>(mesh.t->size());
  band.repair_sweeps = propagate_closest_triangles(dist, index, ntri, [&](const Eigen::Vector3d& p, std::size_t k) { return mesh.dist2(p, k); });
  for_each_closest_voxel(dist, index, ntri, [&](auto& it, openvdb::Int32 k, const openvdb::Coord& ijk) {
    const double d = std::sqrt(mesh.dist2(Eigen::Vector3d(ijk.x(), ijk.y(), ijk.z()), static_cast<std::size_t>(k)));
    if (std::isfinite(d)) it.setValue(static_cast<float>((*it > 0 ? d : -d) * h));
  });
  band.ex_band_mm = static_cast<float>(ex_band * h);
  band.in_band_mm = static_cast<float>(-(in_band + 1) * h);
  // Inactive values: outside = +band, inside = deeper than the band (never mistaken for an iso).
  openvdb::tools::signedFloodFillWithValues(dist, band.ex_band_mm, band.in_band_mm);
  return band;
}

// The level set {phi = iso} of `grid` as triangles whose normals point toward increasing phi
// (so the region phi < iso has positive signed volume). Each quad of volumeToMesh is split along
// the diagonal whose two triangles both agree with grad phi (sampled at their centroids), the
// shorter one if both do; faces with a repeated corner are dropped (counted in *dropped); vertices
// no triangle uses are removed. `no_merge` (optional, the grid's tree layout): voxels where
// adaptivity merges no faces (volumeToMesh's adaptivity mask).
inline TriangleMesh mesh_level_set(const openvdb::FloatGrid& grid, double iso, double adaptivity, std::size_t* dropped_out = nullptr,
                                   openvdb::BoolTree::ConstPtr no_merge = nullptr) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  {
    openvdb::tools::VolumeToMesh mesher(iso, adaptivity, true);
    if (no_merge) mesher.setAdaptivityMask(no_merge);
    mesher(grid);
    points.resize(mesher.pointListSize());
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = mesher.pointList()[i];
    mesher.pointList().reset(nullptr);
    openvdb::tools::PolygonPoolList& pools = mesher.polygonPoolList();
    for (std::size_t n = 0; n < mesher.polygonPoolListSize(); ++n) {
      for (std::size_t i = 0; i < pools[n].numQuads(); ++i) quads.push_back(pools[n].quad(i));
      for (std::size_t i = 0; i < pools[n].numTriangles(); ++i) tris.push_back(pools[n].triangle(i));
    }
  }
  const double h = grid.voxelSize()[0];
  TriangleMesh out;
  out.vertices.reserve(points.size());
  for (const auto& p : points) out.vertices.emplace_back(p.x(), p.y(), p.z());
  points = {};
  const auto& V = out.vertices;
  double vol = 0;
  for (const auto& q : quads) vol += V[q[0]].dot(V[q[1]].cross(V[q[2]])) + V[q[0]].dot(V[q[2]].cross(V[q[3]]));
  for (const auto& tr : tris) vol += V[tr[0]].dot(V[tr[1]].cross(V[tr[2]]));
  // +1 if OpenVDB's winding already bounds {phi < iso} positively, -1 if it must be reversed.
  const double sigma = vol >= 0 ? 1.0 : -1.0;
  std::vector<std::array<int, 6>> split(quads.size());
  tbb::combinable<std::size_t> dropped([] { return std::size_t{0}; });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, quads.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    const FieldSampler phi(grid);
    const auto agreement = [&](unsigned a, unsigned b, unsigned c) {  // cos(normal, grad phi)
      const Eigen::Vector3d n = sigma * (V[b] - V[a]).cross(V[c] - V[a]);
      const Eigen::Vector3d m = (V[a] + V[b] + V[c]) / 3;
      Eigen::Vector3d g;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[k] = h;
        g[k] = phi(m + e) - phi(m - e);
      }
      const double l = n.norm() * g.norm();
      return l > 0 ? n.dot(g) / l : -1.0;
    };
    std::size_t& drop = dropped.local();
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto& q = quads[i];
      std::array<int, 6>& o = split[i];
      o.fill(-1);
      std::array<unsigned, 4> u{};
      int n = 0;
      for (int k = 0; k < 4; ++k)
        if (q[k] != q[(k + 3) % 4]) u[static_cast<std::size_t>(n++)] = q[k];
      if (n == 3 && u[0] != u[2]) {
        o = {static_cast<int>(u[0]), static_cast<int>(u[1]), static_cast<int>(u[2]), -1, -1, -1};
        continue;
      }
      if (n != 4 || q[0] == q[2] || q[1] == q[3]) {
        ++drop;
        continue;
      }
      const bool short02 = (V[q[0]] - V[q[2]]).squaredNorm() <= (V[q[1]] - V[q[3]]).squaredNorm();
      const auto quality = [&](bool d02) {
        return d02 ? std::min(agreement(q[0], q[1], q[2]), agreement(q[0], q[2], q[3])) : std::min(agreement(q[0], q[1], q[3]), agreement(q[1], q[2], q[3]));
      };
      bool d02 = short02;
      if (quality(short02) <= 0 && quality(!short02) > quality(short02)) d02 = !short02;
      const int a = static_cast<int>(q[0]), b = static_cast<int>(q[1]), c = static_cast<int>(q[2]), d = static_cast<int>(q[3]);
      o = d02 ? std::array<int, 6>{a, b, c, a, c, d} : std::array<int, 6>{a, b, d, b, c, d};
    }
  });
  std::size_t drop = dropped.combine([](std::size_t x, std::size_t y) { return x + y; });
  out.triangles.reserve(2 * quads.size() + tris.size());
  for (const auto& o : split) {
    if (o[0] >= 0) out.triangles.push_back({o[0], o[1], o[2]});
    if (o[3] >= 0) out.triangles.push_back({o[3], o[4], o[5]});
  }
  for (const auto& tr : tris) {
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2]) {
      ++drop;
      continue;
    }
    out.triangles.push_back({static_cast<int>(tr[0]), static_cast<int>(tr[1]), static_cast<int>(tr[2])});
  }
  if (sigma < 0)
    for (auto& tr : out.triangles) std::swap(tr[1], tr[2]);
  std::vector<int> remap(out.vertices.size(), -1);
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(out.vertices.size());
  for (auto& tr : out.triangles)
    for (int& i : tr) {
      if (remap[static_cast<std::size_t>(i)] < 0) {
        remap[static_cast<std::size_t>(i)] = static_cast<int>(kept.size());
        kept.push_back(out.vertices[static_cast<std::size_t>(i)]);
      }
      i = remap[static_cast<std::size_t>(i)];
    }
  out.vertices = std::move(kept);
  if (dropped_out) *dropped_out = drop;
  return out;
}

}  // namespace zomefab::detail
