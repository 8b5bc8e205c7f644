#include "mesh/cgal_cleanup.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

namespace zomefab {

bool remove_degenerate_triangles(TriangleMesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  Mesh sm;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles)
    if (sm.add_face(v[static_cast<std::size_t>(t[0])], v[static_cast<std::size_t>(t[1])], v[static_cast<std::size_t>(t[2])]) ==
        Mesh::null_face())
      return false;
  if (!CGAL::Polygon_mesh_processing::remove_degenerate_faces(sm)) return false;
  sm.collect_garbage();
  TriangleMesh out;
  out.vertices.reserve(sm.number_of_vertices());
  for (const auto vi : sm.vertices()) {
    const K::Point_3& p = sm.point(vi);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  out.triangles.reserve(sm.number_of_faces());
  for (const auto f : sm.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (const auto vi : CGAL::vertices_around_face(sm.halfedge(f), sm)) tri[static_cast<std::size_t>(k++)] = static_cast<int>(vi.idx());
    out.triangles.push_back(tri);
  }
  mesh = std::move(out);
  return true;
}

}  // namespace zomefab
