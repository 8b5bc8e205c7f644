// Solid against solid overlap, the way CGAL's Polygon_mesh_processing::do_intersect does it with
// its bounded-side test, but cheaper for the validator's case (large meshes whose boxes overlap
// only in part): triangle pairs come from CGAL's box_intersection_d over the triangles that reach
// the common box of the two meshes, each pair is tested with the kernel's exact (filtered)
// triangle-triangle predicate, and only when no surfaces meet and one mesh's box lies within the
// other's is a vertex tested for containment (Side_of_triangle_mesh through SurfaceDistance).
// PMP::do_intersect itself took 0.15 s per pair of 30k-triangle pieces, mostly building trees for
// the bounded-side test of every pair; this takes a few milliseconds. One CGAL translation unit.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <Eigen/Geometry>
#include <vector>

#include "mesh/cgal_intersect.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;

Eigen::AlignedBox3d bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& t : m.triangles)
    for (int i : t) b.extend(m.vertices[static_cast<std::size_t>(i)]);
  return b;
}

bool valid(const TriangleMesh& m, const std::array<int, 3>& t) {
  const auto n = static_cast<long long>(m.vertices.size());
  return t[0] >= 0 && t[1] >= 0 && t[2] >= 0 && t[0] < n && t[1] < n && t[2] < n;
}

// A triangle as the kernel sees it; a degenerate one (float rounding can flatten a sliver) is
// tested as its longest edge, so that it is neither skipped nor fed to a predicate that assumes
// a proper triangle.
struct Tri {
  K::Point_3 p[3];
  bool degenerate;
};

Tri make_tri(const TriangleMesh& m, const std::array<int, 3>& t) {
  Tri out{};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& v = m.vertices[static_cast<std::size_t>(t[i])];
    out.p[i] = K::Point_3(v.x(), v.y(), v.z());
  }
  out.degenerate = CGAL::collinear(out.p[0], out.p[1], out.p[2]);
  if (out.degenerate) {  // longest edge first: p[0]-p[1]
    double best = -1;
    int k = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = CGAL::to_double(CGAL::squared_distance(out.p[i], out.p[(i + 1) % 3]));
      if (d > best) best = d, k = i;
    }
    const K::Point_3 a = out.p[k], b = out.p[(k + 1) % 3];
    out.p[0] = a, out.p[1] = b;
  }
  return out;
}

bool meet(const Tri& a, const Tri& b) {
  if (!a.degenerate && !b.degenerate) return CGAL::do_intersect(K::Triangle_3(a.p[0], a.p[1], a.p[2]), K::Triangle_3(b.p[0], b.p[1], b.p[2]));
  if (a.degenerate && b.degenerate) {
    if (a.p[0] == a.p[1] || b.p[0] == b.p[1]) {
      if (a.p[0] == a.p[1] && b.p[0] == b.p[1]) return a.p[0] == b.p[0];
      const K::Point_3& q = a.p[0] == a.p[1] ? a.p[0] : b.p[0];
      const Tri& s = a.p[0] == a.p[1] ? b : a;
      return K::Segment_3(s.p[0], s.p[1]).has_on(q);
    }
    return CGAL::do_intersect(K::Segment_3(a.p[0], a.p[1]), K::Segment_3(b.p[0], b.p[1]));
  }
  const Tri& s = a.degenerate ? a : b;
  const Tri& t = a.degenerate ? b : a;
  const K::Triangle_3 tri(t.p[0], t.p[1], t.p[2]);
  if (s.p[0] == s.p[1]) return tri.has_on(s.p[0]);
  return CGAL::do_intersect(K::Segment_3(s.p[0], s.p[1]), tri);
}

// Boxes of the triangles of `m` that reach `common` (only those can meet the other surface).
std::vector<Box> boxes_in(const TriangleMesh& m, const Eigen::AlignedBox3d& common) {
  std::vector<Box> out;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    if (!valid(m, t)) continue;
    Eigen::AlignedBox3d b;
    for (int v : t) b.extend(m.vertices[static_cast<std::size_t>(v)]);
    if (!b.intersects(common)) continue;
    out.emplace_back(CGAL::Bbox_3(b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()), i);
  }
  return out;
}

struct Found {};  // thrown out of box_intersection_d at the first meeting pair

// Whether a triangle of `a` (boxed in ba) meets one of `b` (bb).
bool boxed_meet(const TriangleMesh& a, std::vector<Box>& ba, const TriangleMesh& b, std::vector<Box>& bb) {
  if (ba.empty() || bb.empty()) return false;
  try {
    CGAL::box_intersection_d(ba.begin(), ba.end(), bb.begin(), bb.end(), [&](const Box& x, const Box& y) {
      if (meet(make_tri(a, a.triangles[x.info()]), make_tri(b, b.triangles[y.info()]))) throw Found{};
    });
  } catch (const Found&) {
    return true;
  }
  return false;
}

bool surfaces_meet(const TriangleMesh& a, const TriangleMesh& b, const Eigen::AlignedBox3d& common) {
  std::vector<Box> ba = boxes_in(a, common), bb = boxes_in(b, common);
  return boxed_meet(a, ba, b, bb);
}

bool contains(const Eigen::AlignedBox3d& outer, const Eigen::AlignedBox3d& inner) {
  return (inner.min().array() >= outer.min().array()).all() && (inner.max().array() <= outer.max().array()).all();
}

// A vertex of `inner` used by a triangle (unreferenced vertices say nothing).
Eigen::Vector3d some_vertex(const TriangleMesh& m) {
  for (const auto& t : m.triangles)
    if (valid(m, t)) return m.vertices[static_cast<std::size_t>(t[0])];
  return Eigen::Vector3d::Zero();
}
}  // namespace

bool surfaces_intersect(const TriangleMesh& a, const TriangleMesh& b) {
  const Eigen::AlignedBox3d box_a = bounds(a), box_b = bounds(b);
  if (box_a.isEmpty() || box_b.isEmpty() || !box_a.intersects(box_b)) return false;
  return surfaces_meet(a, b, box_a.intersection(box_b));
}

TriangleBoxes::TriangleBoxes(const TriangleMesh& mesh) : mesh_(&mesh) {
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    if (!valid(mesh, t)) continue;
    Eigen::AlignedBox3d b;
    for (int v : t) b.extend(mesh.vertices[static_cast<std::size_t>(v)]);
    boxes_.push_back(b), index_.push_back(i), bounds_.extend(b);
  }
}

bool TriangleBoxes::meets(const TriangleMesh& other) const {
  const Eigen::AlignedBox3d box_o = zomefab::bounds(other);
  if (bounds_.isEmpty() || box_o.isEmpty() || !bounds_.intersects(box_o)) return false;
  const Eigen::AlignedBox3d common = bounds_.intersection(box_o);
  std::vector<Box> bo = boxes_in(other, common), bm;
  if (bo.empty()) return false;
  for (std::size_t k = 0; k < boxes_.size(); ++k) {
    const Eigen::AlignedBox3d& b = boxes_[k];
    if (!b.intersects(common)) continue;
    bm.emplace_back(CGAL::Bbox_3(b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()), index_[k]);
  }
  return boxed_meet(other, bo, *mesh_, bm);
}

bool solids_intersect(const TriangleMesh& a, const TriangleMesh& b) {
  const Eigen::AlignedBox3d box_a = bounds(a), box_b = bounds(b);
  if (box_a.isEmpty() || box_b.isEmpty() || !box_a.intersects(box_b)) return false;
  if (surfaces_meet(a, b, box_a.intersection(box_b))) return true;
  // The surfaces are apart: the solids overlap only if one holds the other, and then all of it,
  // so one vertex decides. A solid can hold another only if its box holds the other's box.
  if (contains(box_b, box_a) && SurfaceDistance(b).inside(some_vertex(a))) return true;
  if (contains(box_a, box_b) && SurfaceDistance(a).inside(some_vertex(b))) return true;
  return false;
}

}  // namespace zomefab
