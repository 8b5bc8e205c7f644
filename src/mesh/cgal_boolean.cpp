// Corefinement booleans (CGAL Polygon_mesh_processing, exact predicates): see boolean.hpp.
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <exception>

#include "mesh/cgal_surface_mesh.hpp"
#include "zomefab/boolean.hpp"

namespace zomefab {

namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

Eigen::AlignedBox3d box_of(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

void append(TriangleMesh& to, const TriangleMesh& from) {
  const int base = static_cast<int>(to.vertices.size());
  to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
  for (const auto& t : from.triangles) to.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

Status check_solid(const TriangleMesh& m, const char* what) {
  const MeshReport r = analyze_mesh(m);
  if (r.triangles == 0) return make_error(ErrorCode::kInvalidMesh, fmt::format("{}: no triangles", what));
  if (!r.closed() || !r.manifold() || !r.consistently_oriented())
    return make_error(ErrorCode::kInvalidMesh, fmt::format("{}: not a closed, manifold, consistently oriented mesh ({} open edges, {} "
                                                           "non-manifold edges, {} non-manifold vertices)",
                                                           what, r.open_edges, r.nonmanifold_edges, r.nonmanifold_vertices));
  return {};
}

enum class Op { kUnion, kDifference, kIntersection };

Result<TriangleMesh> corefine(const TriangleMesh& a, const TriangleMesh& b, Op op) {
  cgal::SurfaceMesh sa, sb, out;
  if (!cgal::to_surface_mesh(a, sa) || !cgal::to_surface_mesh(b, sb))
    return make_error(ErrorCode::kInvalidMesh, "boolean: an operand is not a valid halfedge mesh");
  bool ok = false;
  try {
    const auto np = CGAL::parameters::throw_on_self_intersection(true);
    ok = op == Op::kUnion          ? PMP::corefine_and_compute_union(sa, sb, out, np, np)
         : op == Op::kDifference ? PMP::corefine_and_compute_difference(sa, sb, out, np, np)
                                 : PMP::corefine_and_compute_intersection(sa, sb, out, np, np);
  } catch (const PMP::Corefinement::Self_intersection_exception&) {
    return make_error(ErrorCode::kInvalidMesh, "boolean: an operand intersects itself where the two meet");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInvalidMesh, fmt::format("boolean: CGAL failed: {}", e.what()));
  }
  if (!ok) return make_error(ErrorCode::kInvalidMesh, "boolean: CGAL could not make a closed result (non-manifold output)");
  TriangleMesh m;
  if (!cgal::from_surface_mesh(out, m)) return make_error(ErrorCode::kInvalidMesh, "boolean: a face of the result is not a triangle");
  if (op == Op::kIntersection && m.triangles.empty()) return m;  // the operands do not overlap
  if (Status s = check_solid(m, "boolean result"); !s) return s.error();
  return m;
}

}  // namespace

Result<TriangleMesh> mesh_union(const std::vector<TriangleMesh>& meshes) {
  if (meshes.empty()) return make_error(ErrorCode::kInvalidArgument, "union of no meshes");
  for (std::size_t i = 0; i < meshes.size(); ++i)
    if (Status s = check_solid(meshes[i], "union operand"); !s) return s.error();
  TriangleMesh acc = meshes.front();
  std::size_t next = 1;
  while (next < meshes.size()) {
    // A batch of operands whose boxes are apart from each other: one mesh of several components,
    // one corefinement with what is joined so far.
    TriangleMesh batch;
    std::vector<Eigen::AlignedBox3d> boxes;
    while (next < meshes.size()) {
      const Eigen::AlignedBox3d b = box_of(meshes[next]);
      bool apart = true;
      for (const auto& o : boxes) apart = apart && !o.intersects(b);
      if (!apart) break;
      boxes.push_back(b);
      append(batch, meshes[next]);
      ++next;
    }
    auto joined = corefine(acc, batch, Op::kUnion);
    if (!joined) return joined.error();
    acc = std::move(*joined);
  }
  return acc;
}

Result<TriangleMesh> mesh_difference(const TriangleMesh& solid, const TriangleMesh& tool) {
  if (Status s = check_solid(solid, "difference operand"); !s) return s.error();
  if (Status s = check_solid(tool, "difference tool"); !s) return s.error();
  return corefine(solid, tool, Op::kDifference);
}

Result<TriangleMesh> mesh_intersection(const TriangleMesh& solid, const TriangleMesh& tool) {
  if (Status s = check_solid(solid, "intersection operand"); !s) return s.error();
  if (Status s = check_solid(tool, "intersection tool"); !s) return s.error();
  return corefine(solid, tool, Op::kIntersection);
}

}  // namespace zomefab
