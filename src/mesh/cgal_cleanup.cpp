#include "mesh/cgal_cleanup.hpp"

#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include "mesh/cgal_surface_mesh.hpp"

namespace zomefab {

bool remove_degenerate_triangles(TriangleMesh& mesh) {
  cgal::SurfaceMesh sm;
  if (!cgal::to_surface_mesh(mesh, sm)) return false;
  if (!CGAL::Polygon_mesh_processing::remove_degenerate_faces(sm)) return false;
  return cgal::from_surface_mesh(sm, mesh);
}

}  // namespace zomefab
