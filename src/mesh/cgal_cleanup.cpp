#include "mesh/cgal_cleanup.hpp"

#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/cgal_surface_mesh.hpp"

namespace zomefab {

bool remove_degenerate_triangles(TriangleMesh& mesh) {
  cgal::SurfaceMesh sm;
  if (!cgal::to_surface_mesh(mesh, sm)) return false;
  if (!CGAL::Polygon_mesh_processing::remove_degenerate_faces(sm)) return false;
  return cgal::from_surface_mesh(sm, mesh);
}

namespace {

// analyze_mesh's test (mesh_check.cpp): twice the area at most 1e-12 of the longest edge squared.
bool sliver(const cgal::SurfaceMesh& sm, cgal::SurfaceMesh::Face_index f) {
  std::vector<Eigen::Vector3d> p;
  for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
    const auto& q = sm.point(v);
    p.emplace_back(q.x(), q.y(), q.z());
  }
  if (p.size() != 3) return false;
  const double longest2 = std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(), (p[0] - p[2]).squaredNorm()});
  return !((p[1] - p[0]).cross(p[2] - p[0]).norm() > 1e-12 * longest2);
}

}  // namespace

bool remove_almost_degenerate_triangles(TriangleMesh& mesh) {
  cgal::SurfaceMesh sm;
  if (!cgal::to_surface_mesh(mesh, sm)) return false;
  std::vector<cgal::SurfaceMesh::Face_index> slivers;
  for (auto f : sm.faces())
    if (sliver(sm, f)) slivers.push_back(f);
  if (slivers.empty()) return true;
  // A cap: an angle over 179°; a needle: the longest edge 100 times the shortest; any length
  // may collapse (the slivers are what is left after exact degenerate faces are gone).
  const double cap = std::cos(179.0 * 3.14159265358979323846 / 180.0);
  CGAL::Polygon_mesh_processing::experimental::remove_almost_degenerate_faces(slivers, sm, cap, 100.0, 0.0);
  for (auto f : sm.faces())
    if (sliver(sm, f)) return false;
  return cgal::from_surface_mesh(sm, mesh);
}

}  // namespace zomefab
