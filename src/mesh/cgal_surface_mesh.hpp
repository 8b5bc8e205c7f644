// TriangleMesh <-> CGAL::Surface_mesh (Epick), for the CGAL translation units that repair or
// test meshes (cgal_cleanup.cpp, cgal_self_intersect.cpp). Private; include only from a CGAL TU.
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

// All vertices kept (indices unchanged); `triangle_of_face[f]` is the index in mesh.triangles of
// face f. Triangles with a repeated or invalid vertex index have no place in a halfedge mesh and
// are left out. False when CGAL refuses a face (non-manifold or inconsistently oriented).
inline bool to_surface_mesh(const TriangleMesh& mesh, SurfaceMesh& sm, std::vector<int>* triangle_of_face = nullptr) {
  const auto nv = static_cast<long long>(mesh.vertices.size());
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.push_back(sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
  if (triangle_of_face) triangle_of_face->clear(), triangle_of_face->reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    bool usable = tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2];
    for (int i : tri) usable = usable && i >= 0 && i < nv;
    if (!usable) continue;
    if (sm.add_face(v[static_cast<std::size_t>(tri[0])], v[static_cast<std::size_t>(tri[1])], v[static_cast<std::size_t>(tri[2])]) ==
        SurfaceMesh::null_face())
      return false;
    if (triangle_of_face) triangle_of_face->push_back(static_cast<int>(t));
  }
  return true;
}

// Garbage collected first; false (and `out` untouched) when a face is not a triangle.
inline bool from_surface_mesh(SurfaceMesh& sm, TriangleMesh& out) {
  sm.collect_garbage();
  TriangleMesh m;
  m.vertices.reserve(sm.number_of_vertices());
  for (const auto vi : sm.vertices()) {
    const Kernel::Point_3& p = sm.point(vi);
    m.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  m.triangles.reserve(sm.number_of_faces());
  for (const auto f : sm.faces()) {
    std::array<int, 3> tri{};
    std::size_t k = 0;
    for (const auto vi : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) tri[k] = static_cast<int>(vi.idx());
      ++k;
    }
    if (k != 3) return false;
    m.triangles.push_back(tri);
  }
  out = std::move(m);
  return true;
}

}  // namespace zomefab::cgal
