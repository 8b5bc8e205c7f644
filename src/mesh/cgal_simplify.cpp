// Edge-collapse simplification for views (simplify.hpp).
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include "mesh/cgal_surface_mesh.hpp"
#include "zomefab/simplify.hpp"

namespace zomefab {

namespace SMS = CGAL::Surface_mesh_simplification;

TriangleMesh simplified_for_view(const TriangleMesh& mesh, std::size_t target_triangles) {
  if (mesh.triangles.size() <= target_triangles) return mesh;
  cgal::SurfaceMesh sm;
  if (!cgal::to_surface_mesh(mesh, sm)) return mesh;
  // A closed triangle mesh has 3/2 edges per triangle; the predicates count edges.
  const SMS::Count_stop_predicate<cgal::SurfaceMesh> stop(target_triangles * 3 / 2);
  try {
    // First the shortest edges, each to its midpoint, down to kCoarse times the target: a cut
    // piece's triangles are about a voxel across, so these collapses are cheap and nearly free
    // of error; then Lindstrom-Turk (the error-minimising collapse, some four times dearer a
    // step) for the rest. On spot's pieces at 400 mm (80k, 42k, 33k, 20k triangles to 6,000):
    // 736 -> 371 ms for the largest, 1.0-1.5x faster for the others; the mean distance of the
    // view to the piece 0.017 -> 0.021 mm, the largest from a piece's vertex to the view 0.26 ->
    // 0.80 mm (bench BM_SimplifyForView; docs/design.md).
    constexpr std::size_t kCoarse = 4;
    if (sm.number_of_faces() > kCoarse * target_triangles) {
      const SMS::Count_stop_predicate<cgal::SurfaceMesh> coarse(kCoarse * target_triangles * 3 / 2);
      SMS::edge_collapse(sm, coarse,
                         CGAL::parameters::get_cost(SMS::Edge_length_cost<cgal::SurfaceMesh>()).get_placement(SMS::Midpoint_placement<cgal::SurfaceMesh>()));
    }
    SMS::edge_collapse(sm, stop);
  } catch (const std::exception&) {
    return mesh;
  }
  TriangleMesh out;
  if (!cgal::from_surface_mesh(sm, out)) return mesh;
  return out;
}

}  // namespace zomefab
