// Edge-collapse simplification for views (simplify.hpp).
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include "mesh/cgal_surface_mesh.hpp"
#include "zomefab/simplify.hpp"

namespace zomefab {

namespace SMS = CGAL::Surface_mesh_simplification;

TriangleMesh simplified_for_view(const TriangleMesh& mesh, std::size_t target_triangles) {
  if (mesh.triangles.size() <= target_triangles) return mesh;
  cgal::SurfaceMesh sm;
  if (!cgal::to_surface_mesh(mesh, sm)) return mesh;
  // A closed triangle mesh has 3/2 edges per triangle; the predicate counts edges.
  const SMS::Count_stop_predicate<cgal::SurfaceMesh> stop(target_triangles * 3 / 2);
  try {
    SMS::edge_collapse(sm, stop);
  } catch (const std::exception&) {
    return mesh;
  }
  TriangleMesh out;
  if (!cgal::from_surface_mesh(sm, out)) return mesh;
  return out;
}

}  // namespace zomefab
