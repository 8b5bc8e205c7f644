// Ray casting against the model (CGAL AABB tree over triangles): where a ball's hole axis meets
// the surface. One CGAL translation unit.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <boost/iterator/counting_iterator.hpp>

#include <array>
#include <limits>
#include <vector>

#include "zomefab/surface_query.hpp"

namespace zomefab {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;

// The points and corners a tree's primitives index (the tree's shared data).
struct Soup {
  std::vector<Point> points;
  std::vector<std::array<int, 3>> corners;
};

// A triangle by its index into a Soup: 4 bytes a primitive, the triangle made when a query asks
// for it. CGAL's AABB_triangle_primitive over a vector of Triangle_3 held 72 bytes a triangle
// for the copy and 8 for the iterator; with the tree's 64-byte nodes that was about 150 bytes
// a triangle, half of the order search's memory at 600 mm (tcmalloc's heap sample of spot at
// 600 mm: ray trees 1.68 of 3.38 GB). Its reference point is the first corner, as that
// primitive's was, so the tree is built the same and answers the same.
struct IndexedTriangle {
  using Id = int;
  using Point = K::Point_3;
  using Datum = K::Triangle_3;
  using Shared_data = const Soup*;
  Id index = 0;
  IndexedTriangle() = default;
  explicit IndexedTriangle(int i) : index(i) {}
  IndexedTriangle(boost::counting_iterator<int> it, const Soup*) : index(*it) {}
  Id id() const { return index; }
  Datum datum(const Soup* s) const {
    const auto& c = s->corners[static_cast<std::size_t>(index)];
    return Datum(s->points[static_cast<std::size_t>(c[0])], s->points[static_cast<std::size_t>(c[1])], s->points[static_cast<std::size_t>(c[2])]);
  }
  Point reference_point(const Soup* s) const { return s->points[static_cast<std::size_t>(s->corners[static_cast<std::size_t>(index)][0])]; }
  static Shared_data construct_shared_data(const Soup* s) { return s; }
};
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, IndexedTriangle>>;
}  // namespace

struct SurfaceRaycaster::Impl {
  Soup soup;  // the tree points into it: Impl is never moved (held by unique_ptr)
  Tree tree;
};

SurfaceRaycaster::SurfaceRaycaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  Soup& s = impl_->soup;
  s.points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) s.points.emplace_back(v.x(), v.y(), v.z());
  s.corners.assign(mesh.triangles.begin(), mesh.triangles.end());
  impl_->tree.insert(boost::counting_iterator<int>(0), boost::counting_iterator<int>(static_cast<int>(s.corners.size())), &s);
  impl_->tree.build();
}

SurfaceRaycaster::~SurfaceRaycaster() = default;
SurfaceRaycaster::SurfaceRaycaster(SurfaceRaycaster&&) noexcept = default;
SurfaceRaycaster& SurfaceRaycaster::operator=(SurfaceRaycaster&&) noexcept = default;

namespace {
template <class Skip>
std::optional<SurfaceRaycaster::Hit> first_hit_of(const Tree& tree, const Soup& soup, const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Skip& skip) {
  const K::Ray_3 ray(Point(o.x(), o.y(), o.z()), K::Vector_3(d.x(), d.y(), d.z()));
  const auto hit = tree.first_intersection(ray, skip);
  if (!hit) return std::nullopt;
  const Point* p = boost::get<Point>(&hit->first);
  if (!p) return std::nullopt;  // the ray runs inside a triangle's plane: no clean hit
  const Eigen::Vector3d q(p->x(), p->y(), p->z());
  const int index = hit->second;
  const Triangle tri = IndexedTriangle(index).datum(&soup);
  const K::Vector_3 n = CGAL::cross_product(tri[1] - tri[0], tri[2] - tri[0]);
  Eigen::Vector3d nn(n.x(), n.y(), n.z());
  if (nn.norm() > 0) nn.normalize();
  return SurfaceRaycaster::Hit{(q - o).dot(d), q, nn, index};
}
}  // namespace

std::optional<SurfaceRaycaster::Hit> SurfaceRaycaster::first_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  return first_hit_of(impl_->tree, impl_->soup, o, d, [](int) { return false; });
}

std::optional<SurfaceRaycaster::Hit> SurfaceRaycaster::first_hit_among(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int first, int end) const {
  return first_hit_of(impl_->tree, impl_->soup, o, d, [first, end](int id) { return id < first || id >= end; });
}

}  // namespace zomefab
