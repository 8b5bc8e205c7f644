// Mesh analysis without CGAL: edge-use counting, fans around vertices, components, volume (and
// the self-intersection figures, which come from CGAL in cgal_self_intersect.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mesh/cgal_self_intersect.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab {
namespace {

constexpr std::size_t kMaxExamples = 10;  // kept in the report
constexpr std::size_t kMessageExamples = 3;  // named in the one-line reason

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

bool finite(const Eigen::Vector3d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

std::string edge_list(const std::vector<std::array<int, 2>>& edges, std::size_t total) {
  std::string s;
  const std::size_t n = std::min(edges.size(), kMessageExamples);
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += ", ";
    s += fmt::format("{}-{}", edges[i][0], edges[i][1]);
  }
  if (total > n) s += ", ...";
  return s;
}

std::string vertex_list(const std::vector<int>& vs, std::size_t total) {
  std::string s;
  const std::size_t n = std::min(vs.size(), kMessageExamples);
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += ", ";
    s += std::to_string(vs[i]);
  }
  if (total > n) s += ", ...";
  return s;
}

const char* plural(std::size_t n, const char* one, const char* many) { return n == 1 ? one : many; }

}  // namespace

MeshReport analyze_mesh(const TriangleMesh& mesh) {
  MeshReport r;
  const int nv = static_cast<int>(mesh.vertices.size());
  const auto& V = mesh.vertices;
  r.triangles = mesh.triangles.size();

  for (const auto& p : V)
    if (!finite(p)) {
      r.has_nan = true;
      break;
    }

  // Triangles usable for topology: three distinct, valid vertex indices.
  std::vector<char> valid_tri(mesh.triangles.size(), 0);
  std::vector<char> referenced(V.size(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    bool in_range = true;
    for (int v : tri) {
      if (v < 0 || v >= nv)
        in_range = false;
      else
        referenced[v] = 1;
    }
    if (!in_range || tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++r.degenerate_triangles;
      continue;
    }
    valid_tri[t] = 1;
    const Eigen::Vector3d& a = V[tri[0]];
    const Eigen::Vector3d& b = V[tri[1]];
    const Eigen::Vector3d& c = V[tri[2]];
    // Divergence theorem: each triangle contributes the signed volume of its cone to the origin.
    r.signed_volume += a.dot(b.cross(c));  // divided by 6 at the end (exact for integer input)
    const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const double area2 = (b - a).cross(c - a).norm();
    if (!(area2 > 1e-12 * longest2)) ++r.degenerate_triangles;  // zero area (also catches NaN)
  }

  r.signed_volume /= 6.0;

  for (int v = 0; v < nv; ++v) {
    if (referenced[v]) {
      ++r.vertices;
      r.bbox.extend(V[v]);
    } else {
      ++r.unreferenced_vertices;
    }
  }

  // Triangles around each vertex (compressed rows). Every edge (v, w), v < w, is counted among
  // v's spokes: with a hash-map entry per edge this function was 12.7 % of a 400 mm build's
  // samples (the cut and the fuse check every piece with it), 2.9x what it is now.
  std::vector<int> offset(V.size() + 1, 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (valid_tri[t])
      for (int v : mesh.triangles[t]) ++offset[v + 1];
  for (std::size_t v = 0; v < V.size(); ++v) offset[v + 1] += offset[v];
  std::vector<int> incident(offset.back());
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      if (valid_tri[t])
        for (int v : mesh.triangles[t]) incident[fill[v]++] = static_cast<int>(t);
  }
  // Examples come out sorted (v ascending, then w): deterministic.
  std::vector<std::array<int, 2>> open, nonmanifold;
  UnionFind comps(mesh.triangles.size());
  struct Spoke {
    int w;        // the other vertex
    int local;    // the triangle, as an index among v's
    bool v_to_w;  // the triangle runs v -> w
    bool operator<(const Spoke& o) const { return w != o.w ? w < o.w : local < o.local; }
  };
  std::vector<Spoke> spokes;
  std::vector<int> local_parent;
  for (int v = 0; v < nv; ++v) {
    const int begin = offset[v], end = offset[v + 1];
    const int n = end - begin;
    if (n == 0) continue;
    spokes.clear();
    for (int i = 0; i < n; ++i) {
      const auto& tri = mesh.triangles[static_cast<std::size_t>(incident[begin + i])];
      const int at = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
      spokes.push_back({tri[(at + 1) % 3], i, true});
      spokes.push_back({tri[(at + 2) % 3], i, false});
    }
    std::sort(spokes.begin(), spokes.end());
    // Edge uses of (v, w), w > v: a run of spokes with the same w.
    for (std::size_t i = 0; i < spokes.size();) {
      std::size_t j = i + 1;
      while (j < spokes.size() && spokes[j].w == spokes[i].w) ++j;
      if (spokes[i].w > v) {
        const std::size_t count = j - i;
        int forward = 0;
        for (std::size_t k = i; k < j; ++k) {
          forward += spokes[k].v_to_w;
          if (k > i) comps.unite(incident[begin + spokes[i].local], incident[begin + spokes[k].local]);
        }
        if (count == 1)
          open.push_back({v, spokes[i].w});
        else if (count >= 3)
          nonmanifold.push_back({v, spokes[i].w});
        else if (forward != 1)
          ++r.misoriented_edges;
      }
      i = j;
    }
    // Fans: triangles at v that share an edge (v, w) are in the same fan.
    if (n <= 1) continue;
    local_parent.resize(n);
    std::iota(local_parent.begin(), local_parent.end(), 0);
    auto find = [&](int x) {
      while (local_parent[x] != x) x = local_parent[x] = local_parent[local_parent[x]];
      return x;
    };
    int fans = n;
    for (std::size_t i = 1; i < spokes.size(); ++i) {
      if (spokes[i].w != spokes[i - 1].w) continue;
      const int a = find(spokes[i].local), b = find(spokes[i - 1].local);
      if (a != b) {
        local_parent[std::max(a, b)] = std::min(a, b);
        --fans;
      }
    }
    if (fans > 1) {
      ++r.nonmanifold_vertices;
      if (r.nonmanifold_vertex_examples.size() < kMaxExamples) r.nonmanifold_vertex_examples.push_back(v);
    }
  }
  r.open_edges = open.size();
  r.nonmanifold_edges = nonmanifold.size();
  open.resize(std::min(open.size(), kMaxExamples));
  nonmanifold.resize(std::min(nonmanifold.size(), kMaxExamples));
  r.open_edge_examples = std::move(open);
  r.nonmanifold_edge_examples = std::move(nonmanifold);

  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (valid_tri[t] && comps.find(static_cast<int>(t)) == static_cast<int>(t)) ++r.components;
  return r;
}

void check_self_intersections(const TriangleMesh& mesh, MeshReport& r) {
  r.self_intersections_checked = false;
  r.self_intersecting_pairs = 0;
  r.self_intersection_examples.clear();
  r.self_intersection_points.clear();
  // CGAL's test needs a halfedge mesh (manifold, consistently oriented) with finite points; an
  // open mesh would do for CGAL, but the pipeline refuses it anyway.
  if (r.triangles == 0 || r.has_nan || !r.closed() || !r.manifold() || !r.consistently_oriented()) return;
  std::vector<SelfIntersection> examples;
  const std::optional<std::size_t> pairs = count_self_intersections(mesh, &examples, kMaxExamples);
  if (!pairs) return;
  r.self_intersections_checked = true;
  r.self_intersecting_pairs = *pairs;
  for (const auto& e : examples) {
    r.self_intersection_examples.push_back(e.triangles);
    r.self_intersection_points.push_back(e.at);
  }
}

Status check_usable(const MeshReport& r) {
  if (r.triangles == 0) return make_error(ErrorCode::kInvalidMesh, "mesh has no triangles");
  if (r.has_nan)
    return make_error(ErrorCode::kInvalidMesh,
                      "mesh has NaN or infinite vertex coordinates; fix or re-export the file");
  std::vector<std::string> faults;
  if (r.open_edges > 0)
    faults.push_back(fmt::format("open mesh: {} open {} (e.g. vertices {})", r.open_edges,
                                 plural(r.open_edges, "edge", "edges"),
                                 edge_list(r.open_edge_examples, r.open_edges)));
  if (r.nonmanifold_edges > 0)
    faults.push_back(fmt::format("{} non-manifold {} used by 3 or more triangles (e.g. vertices {})",
                                 r.nonmanifold_edges, plural(r.nonmanifold_edges, "edge", "edges"),
                                 edge_list(r.nonmanifold_edge_examples, r.nonmanifold_edges)));
  if (r.nonmanifold_vertices > 0)
    faults.push_back(fmt::format("{} non-manifold {} where separate surface sheets touch (e.g. {} {})",
                                 r.nonmanifold_vertices, plural(r.nonmanifold_vertices, "vertex", "vertices"),
                                 plural(r.nonmanifold_vertices, "vertex", "vertices"),
                                 vertex_list(r.nonmanifold_vertex_examples, r.nonmanifold_vertices)));
  if (r.misoriented_edges > 0)
    faults.push_back(fmt::format("inconsistent orientation: {} {} where neighbouring triangles are wound oppositely",
                                 r.misoriented_edges, plural(r.misoriented_edges, "edge", "edges")));
  if (!faults.empty()) {
    std::string msg;
    for (const auto& f : faults) msg += f + "; ";
    msg += "zomefab frame and build repair it (--repair auto, the default)";
    return make_error(ErrorCode::kInvalidMesh, msg);
  }
  // Volume relative to the size of the model, so that units do not matter.
  const double diag = r.bbox.isEmpty() ? 0.0 : r.bbox.diagonal().norm();
  const double scale = diag * diag * diag;
  if (!(std::abs(r.signed_volume) > 1e-9 * scale) || !std::isfinite(r.signed_volume))
    return make_error(ErrorCode::kInvalidMesh,
                      fmt::format("model has no volume (|signed volume| = {:.4g}); it must be a closed solid",
                                  std::abs(r.signed_volume)));
  return {};
}

std::vector<int> triangle_parts(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    parent[static_cast<std::size_t>(find(t[0]))] = find(t[1]);
    parent[static_cast<std::size_t>(find(t[1]))] = find(t[2]);
  }
  std::vector<int> part_of_root(mesh.vertices.size(), -1), part;
  part.reserve(mesh.triangles.size());
  int parts = 0;
  for (const auto& t : mesh.triangles) {
    int& p = part_of_root[static_cast<std::size_t>(find(t[0]))];
    if (p < 0) p = parts++;
    part.push_back(p);
  }
  return part;
}

}  // namespace zomefab
