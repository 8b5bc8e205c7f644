// Distance queries against the model surface: CGAL's AABB tree (exact closest points on
// triangles) and Side_of_triangle_mesh for inside/outside. One CGAL translation unit.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>

#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;
}  // namespace

struct SurfaceDistance::Impl {
  Mesh mesh;
  Tree tree;
  std::unique_ptr<Side> side;
};

SurfaceDistance::SurfaceDistance(const TriangleMesh& input) : impl_(std::make_unique<Impl>()) {
  Mesh& m = impl_->mesh;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(input.vertices.size());
  for (const auto& p : input.vertices) v.push_back(m.add_vertex(Point(p.x(), p.y(), p.z())));
  // The tree and the ray-cast inside test only need triangles, not a valid halfedge structure,
  // but Surface_mesh wants one: faces that would break it (the mesh was checked before) are skipped.
  for (const auto& t : input.triangles) {
    m.add_face(v[static_cast<std::size_t>(t[0])], v[static_cast<std::size_t>(t[1])], v[static_cast<std::size_t>(t[2])]);
  }
  impl_->tree.insert(faces(m).first, faces(m).second, m);
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->side = std::make_unique<Side>(impl_->tree);
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

double SurfaceDistance::unsigned_distance(const Eigen::Vector3d& p) const {
  return std::sqrt(CGAL::to_double(impl_->tree.squared_distance(Point(p.x(), p.y(), p.z()))));
}

bool SurfaceDistance::inside(const Eigen::Vector3d& p) const {
  return (*impl_->side)(Point(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE;
}

double SurfaceDistance::signed_distance(const Eigen::Vector3d& p) const {
  const double d = unsigned_distance(p);
  return inside(p) ? d : -d;
}

Eigen::Vector3d SurfaceDistance::closest_point(const Eigen::Vector3d& p) const {
  const Point c = impl_->tree.closest_point(Point(p.x(), p.y(), p.z()));
  return {c.x(), c.y(), c.z()};
}

}  // namespace zomefab
