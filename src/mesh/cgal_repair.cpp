// The CGAL steps of mesh repair: polygon-soup repair and orientation, hole filling, 3D alpha
// wrapping and point-to-soup distances. One CGAL translation unit.
#include "mesh/cgal_repair.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/alpha_wrap_3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

#include "mesh/cgal_surface_mesh.hpp"

namespace zomefab {

namespace {
namespace PMP = CGAL::Polygon_mesh_processing;
using K = cgal::Kernel;
using Point = K::Point_3;
using Mesh = cgal::SurfaceMesh;
using Polygon = std::vector<std::size_t>;

void to_soup(const TriangleMesh& mesh, std::vector<Point>& points, std::vector<Polygon>& polygons) {
  points.clear();
  polygons.clear();
  points.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) points.emplace_back(p.x(), p.y(), p.z());
  polygons.reserve(mesh.triangles.size());
  const auto nv = static_cast<long long>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    bool valid = true;
    for (int i : t) valid = valid && i >= 0 && i < nv;
    if (valid) polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
  }
}

TriangleMesh from_soup(const std::vector<Point>& points, const std::vector<Polygon>& polygons) {
  TriangleMesh m;
  m.vertices.reserve(points.size());
  for (const auto& p : points) m.vertices.emplace_back(p.x(), p.y(), p.z());
  for (const auto& poly : polygons)
    if (poly.size() == 3) m.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[1]), static_cast<int>(poly[2])});
  return m;
}

double cycle_length(const Mesh& sm, Mesh::Halfedge_index start) {
  double length = 0;
  for (const auto h : CGAL::halfedges_around_face(start, sm))
    length += std::sqrt(CGAL::to_double(CGAL::squared_distance(sm.point(sm.source(h)), sm.point(sm.target(h)))));
  return length;
}
}  // namespace

std::optional<TriangleMesh> repair_soup(const TriangleMesh& soup, SoupRepairStats& stats) {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  to_soup(soup, points, polygons);
  const std::size_t points_before = points.size(), polygons_before = soup.triangles.size();
  // Also merges points that coincide exactly (an STL-like soup, or a mesh exported per part).
  PMP::repair_polygon_soup(points, polygons);
  stats.removed_triangles = polygons_before - polygons.size();
  const std::size_t points_cleaned = points.size();
  stats.merged_vertices = points_before > points_cleaned ? points_before - points_cleaned : 0;
  PMP::orient_polygon_soup(points, polygons);
  stats.split_vertices = points.size() - points_cleaned;
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) return std::nullopt;
  return from_soup(points, polygons);
}

bool fill_holes(TriangleMesh& mesh, double max_perimeter_mm, HoleFillStats& stats) {
  Mesh sm;
  if (!cgal::to_surface_mesh(mesh, sm)) return false;
  std::vector<Mesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
  // Shortest first: a small hole's patch cannot block a larger one's, and the lengths are
  // measured before any patch changes them.
  std::vector<std::pair<double, Mesh::Halfedge_index>> by_length;
  for (const auto h : cycles) by_length.push_back({cycle_length(sm, h), h});
  std::sort(by_length.begin(), by_length.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [length, h] : by_length) {
    if (length > max_perimeter_mm || !sm.is_border(h)) {
      if (stats.left == 0) stats.shortest_left_mm = length;
      ++stats.left;
      continue;
    }
    std::vector<Mesh::Face_index> faces;
    std::vector<Mesh::Vertex_index> vertices;
    const std::size_t faces_before = sm.number_of_faces();
    // Whether fairing succeeded is not asked: an unfaired refined patch still closes the hole,
    // and the result's distance from the input is measured afterwards.
    PMP::triangulate_refine_and_fair_hole(sm, h, std::back_inserter(faces), std::back_inserter(vertices));
    if (sm.number_of_faces() == faces_before || sm.is_border(h)) {
      if (stats.left == 0) stats.shortest_left_mm = length;
      ++stats.left;
      continue;
    }
    ++stats.filled;
    stats.largest_filled_mm = std::max(stats.largest_filled_mm, length);
  }
  return cgal::from_surface_mesh(sm, mesh);
}

std::optional<TriangleMesh> alpha_wrap(const TriangleMesh& soup, double alpha_mm, double offset_mm) {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  to_soup(soup, points, polygons);
  std::erase_if(polygons, [](const Polygon& p) { return p[0] == p[1] || p[1] == p[2] || p[0] == p[2]; });
  if (polygons.empty()) return std::nullopt;
  Mesh wrap;
  CGAL::alpha_wrap_3(points, polygons, alpha_mm, offset_mm, wrap);
  if (wrap.is_empty()) return std::nullopt;
  TriangleMesh out;
  if (!cgal::from_surface_mesh(wrap, out)) return std::nullopt;
  return out;
}

std::vector<double> distances_to_triangles(const TriangleMesh& soup, const std::vector<Eigen::Vector3d>& points) {
  using Triangle = K::Triangle_3;
  using Iterator = std::vector<Triangle>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  std::vector<Triangle> triangles;
  triangles.reserve(soup.triangles.size());
  const auto nv = static_cast<long long>(soup.vertices.size());
  const auto at = [&](int i) { return Point(soup.vertices[static_cast<std::size_t>(i)].x(), soup.vertices[static_cast<std::size_t>(i)].y(), soup.vertices[static_cast<std::size_t>(i)].z()); };
  for (const auto& t : soup.triangles) {
    bool valid = true;
    for (int i : t) valid = valid && i >= 0 && i < nv;
    if (!valid) continue;
    const Triangle tri(at(t[0]), at(t[1]), at(t[2]));
    if (!tri.is_degenerate()) triangles.push_back(tri);
  }
  std::vector<double> out(points.size(), 0.0);
  if (triangles.empty()) return out;
  Tree tree(triangles.cbegin(), triangles.cend());
  tree.accelerate_distance_queries();
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = std::sqrt(CGAL::to_double(tree.squared_distance(Point(points[i].x(), points[i].y(), points[i].z()))));
  return out;
}

}  // namespace zomefab
