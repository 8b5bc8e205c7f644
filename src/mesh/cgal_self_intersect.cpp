// Self-intersection test and repair of a triangle mesh with CGAL's Polygon_mesh_processing, on a
// Surface_mesh with the filtered exact predicates of Epick. One CGAL translation unit.
#include "mesh/cgal_self_intersect.hpp"

// The repair's containment check against a polyhedral envelope runs only for a non-zero
// polyhedral_envelope_epsilon, which is not used here; leaving it out of the build changes
// nothing and takes this TU from 54 to 45 s and 2.3 to 2.0 GB (GCC 12, -O3).
#define CGAL_PMP_REMOVE_SELF_INTERSECTION_NO_POLYHEDRAL_ENVELOPE_CHECK
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/intersections.h>

#include "mesh/cgal_surface_mesh.hpp"

#include <algorithm>
#include <iterator>
#include <utility>
#include <vector>

namespace zomefab {

namespace {
namespace PMP = CGAL::Polygon_mesh_processing;
using K = cgal::Kernel;
using Mesh = cgal::SurfaceMesh;
using Face = Mesh::Face_index;

// The centroid of the corners of the intersection of two triangles (a point, segment, triangle
// or convex polygon; the centroid of a convex set's corners lies in it).
Eigen::Vector3d meeting_point(const Mesh& sm, Face a, Face b) {
  const auto triangle = [&](Face f) {
    const auto h = sm.halfedge(f);
    return K::Triangle_3(sm.point(sm.source(h)), sm.point(sm.target(h)), sm.point(sm.target(sm.next(h))));
  };
  const K::Triangle_3 ta = triangle(a), tb = triangle(b);
  std::vector<K::Point_3> corners;
  if (const auto x = CGAL::intersection(ta, tb)) {
    if (const auto* p = boost::get<K::Point_3>(&*x)) {
      corners = {*p};
    } else if (const auto* s = boost::get<K::Segment_3>(&*x)) {
      corners = {s->source(), s->target()};
    } else if (const auto* t = boost::get<K::Triangle_3>(&*x)) {
      corners = {t->vertex(0), t->vertex(1), t->vertex(2)};
    } else if (const auto* poly = boost::get<std::vector<K::Point_3>>(&*x)) {
      corners = *poly;
    }
  }
  if (corners.empty())  // the exact predicate says they meet; inexact construction lost it
    for (int i = 0; i < 3; ++i) corners.push_back(ta.vertex(i)), corners.push_back(tb.vertex(i));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : corners) sum += Eigen::Vector3d(p.x(), p.y(), p.z());
  return sum / static_cast<double>(corners.size());
}
// CGAL's crossing face pairs of `mesh` (converted into `sm`), without the (f, f) of a zero-area
// face: that is a degeneracy, not an intersection. Nothing when it is not a halfedge mesh.
std::optional<std::vector<std::pair<Face, Face>>> face_pairs(const TriangleMesh& mesh, Mesh& sm, std::vector<int>& triangle_of_face) {
  if (!cgal::to_surface_mesh(mesh, sm, &triangle_of_face)) return std::nullopt;
  std::vector<std::pair<Face, Face>> pairs;
  PMP::self_intersections(sm, std::back_inserter(pairs));
  std::erase_if(pairs, [](const std::pair<Face, Face>& p) { return p.first == p.second; });
  return pairs;
}
}  // namespace

std::optional<std::size_t> count_self_intersections(const TriangleMesh& mesh, std::vector<SelfIntersection>* examples,
                                                    std::size_t max_examples) {
  if (examples) examples->clear();
  Mesh sm;
  std::vector<int> triangle_of_face;
  const auto found = face_pairs(mesh, sm, triangle_of_face);
  if (!found) return std::nullopt;
  const std::vector<std::pair<Face, Face>>& pairs = *found;
  if (examples) {
    std::vector<std::pair<std::array<int, 2>, std::pair<Face, Face>>> indexed;
    indexed.reserve(pairs.size());
    for (const auto& [a, b] : pairs) {
      const int ta = triangle_of_face[a.idx()], tb = triangle_of_face[b.idx()];
      indexed.push_back({{std::min(ta, tb), std::max(ta, tb)}, {a, b}});
    }
    const std::size_t n = std::min(max_examples, indexed.size());
    std::partial_sort(indexed.begin(), indexed.begin() + static_cast<std::ptrdiff_t>(n), indexed.end(),
                      [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < n; ++i)
      examples->push_back({indexed[i].first, meeting_point(sm, indexed[i].second.first, indexed[i].second.second)});
  }
  return pairs.size();
}

std::optional<std::size_t> crossing_pairs(const TriangleMesh& mesh, std::vector<std::array<int, 2>>& pairs) {
  pairs.clear();
  Mesh sm;
  std::vector<int> triangle_of_face;
  const auto faces = face_pairs(mesh, sm, triangle_of_face);
  if (!faces) return std::nullopt;
  for (const auto& [a, b] : *faces) {
    const int ta = triangle_of_face[a.idx()], tb = triangle_of_face[b.idx()];
    pairs.push_back({std::min(ta, tb), std::max(ta, tb)});
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs.size();
}

bool remove_self_intersections_among(TriangleMesh& mesh, const std::vector<int>& triangles) {
  Mesh sm;
  std::vector<int> triangle_of_face;
  if (!cgal::to_surface_mesh(mesh, sm, &triangle_of_face)) return false;
  std::vector<int> face_of_triangle(mesh.triangles.size(), -1);
  for (std::size_t f = 0; f < triangle_of_face.size(); ++f)
    if (triangle_of_face[f] >= 0) face_of_triangle[static_cast<std::size_t>(triangle_of_face[f])] = static_cast<int>(f);
  std::vector<Face> range;
  for (int t : triangles)
    if (t >= 0 && static_cast<std::size_t>(t) < face_of_triangle.size() && face_of_triangle[static_cast<std::size_t>(t)] >= 0)
      range.emplace_back(static_cast<Mesh::size_type>(face_of_triangle[static_cast<std::size_t>(t)]));
  PMP::experimental::remove_self_intersections(range, sm);
  return cgal::from_surface_mesh(sm, mesh);
}

bool remove_self_intersections(TriangleMesh& mesh) {
  Mesh sm;
  if (!cgal::to_surface_mesh(mesh, sm)) return false;
  PMP::experimental::remove_self_intersections(sm);
  // CGAL fills holes with triangles; anything else is not ours to guess.
  return cgal::from_surface_mesh(sm, mesh);
}

}  // namespace zomefab
