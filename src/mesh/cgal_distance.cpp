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

#include "zomefab/distance_field.hpp"
#include "zomefab/free_region.hpp"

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

bool FreeRegion::holds_sphere(const Eigen::Vector3d& c, double radius) const {
  const double need = radius + spec_.depth_mm();
  if (field_) {
    // Guaranteed bounds decide unless the true distance may be on either side of `need`.
    const DistanceField::Bounds d = field_->bounds(c);
    if (d.lower >= need) return true;
    if (d.upper < need) return false;
  }
  return surface_->signed_distance(c) >= need;
}

bool FreeRegion::holds_capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const {
  const double need = radius + spec_.depth_mm();
  // The signed distance is 1-Lipschitz: if it is >= need + h at the midpoint of a piece of
  // half-length h, the whole piece is fine. Bisect until that holds or a point fails.
  // With a field, its bounds are tried first at every midpoint: lower >= need + h proves the
  // piece (the exact test would pass it too), upper < need disproves the capsule (the exact
  // distance there is < need). Undecided pieces are split while h >= one voxel; shorter ones
  // ask the exact distance, as the exact-only version does. The pieces are the same binary tree
  // as the exact-only version's, so the answers agree except where the exact version accepts a
  // piece of h < 0.05 mm by its midpoint (the documented slack).
  const double field_split = field_ ? std::max(field_->voxel_mm(), 0.05) : 0.0;
  struct Piece {
    Eigen::Vector3d a, b;
  };
  std::vector<Piece> stack{{a, b}};
  int budget = 1 << 16;
  while (!stack.empty()) {
    if (--budget < 0) return false;  // cannot prove it: treat as outside
    const Piece piece = stack.back();
    stack.pop_back();
    const Eigen::Vector3d m = 0.5 * (piece.a + piece.b);
    const double h = 0.5 * (piece.b - piece.a).norm();
    if (field_) {
      const DistanceField::Bounds fb = field_->bounds(m);
      if (fb.upper < need) return false;
      if (fb.lower >= need + h) continue;
      if (h >= field_split) {
        stack.push_back({piece.a, m});
        stack.push_back({m, piece.b});
        continue;
      }
    }
    const double d = surface_->signed_distance(m);
    if (d < need) return false;
    // Pieces shorter than 0.1 mm are judged by their midpoint: at most 0.05 mm of slack.
    if (d >= need + h || h < 0.05) continue;
    stack.push_back({piece.a, m});
    stack.push_back({m, piece.b});
  }
  return true;
}

}  // namespace zomefab
