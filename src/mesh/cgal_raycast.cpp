// Ray casting against the model (CGAL AABB tree over triangles): where a ball's hole axis meets
// the surface. One CGAL translation unit.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <limits>
#include <vector>

#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
}  // namespace

struct SurfaceRaycaster::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
};

SurfaceRaycaster::SurfaceRaycaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  const auto P = [&](int i) {
    const Eigen::Vector3d& v = mesh.vertices[static_cast<std::size_t>(i)];
    return Point(v.x(), v.y(), v.z());
  };
  impl_->triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) impl_->triangles.emplace_back(P(t[0]), P(t[1]), P(t[2]));
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
}

SurfaceRaycaster::~SurfaceRaycaster() = default;
SurfaceRaycaster::SurfaceRaycaster(SurfaceRaycaster&&) noexcept = default;
SurfaceRaycaster& SurfaceRaycaster::operator=(SurfaceRaycaster&&) noexcept = default;

std::optional<SurfaceRaycaster::Hit> SurfaceRaycaster::first_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  const K::Ray_3 ray(Point(o.x(), o.y(), o.z()), K::Vector_3(d.x(), d.y(), d.z()));
  const auto hit = impl_->tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  const Point* p = boost::get<Point>(&hit->first);
  if (!p) return std::nullopt;  // the ray runs inside a triangle's plane: no clean hit
  const Eigen::Vector3d q(p->x(), p->y(), p->z());
  const Triangle& tri = *hit->second;
  const K::Vector_3 n = CGAL::cross_product(tri[1] - tri[0], tri[2] - tri[0]);
  Eigen::Vector3d nn(n.x(), n.y(), n.z());
  if (nn.norm() > 0) nn.normalize();
  // The primitive's id is its iterator into `triangles`, which follows the mesh's order.
  const int index = static_cast<int>(hit->second - impl_->triangles.cbegin());
  return Hit{(q - o).dot(d), q, nn, index};
}

}  // namespace zomefab
