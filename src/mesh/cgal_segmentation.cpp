// SDF segmentation (paper §3.1) with CGAL's Surface_mesh_segmentation. One CGAL translation
// unit. Large meshes are decimated (CGAL edge collapse) for the SDF and the graph cut, and the
// labels are carried back to the input triangles by nearest decimated face (AABB tree). Then,
// on the input mesh, every label is split into edge-connected patches and patches below
// min_area_fraction of the area are merged into their longest-bordering neighbour.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/mesh_segmentation.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "zomefab/segmentation.hpp"

namespace zomefab {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Face = Mesh::Face_index;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
namespace SMS = CGAL::Surface_mesh_simplification;

// Edge neighbours of the input triangles: neighbour[f][k] is the triangle across the edge
// (t[k], t[k+1]) or -1 on a boundary; length[f][k] that edge's length.
struct Adjacency {
  std::vector<std::array<int, 3>> neighbour;
  std::vector<std::array<double, 3>> length;
};

Result<Adjacency> build_adjacency(const TriangleMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  Adjacency adj;
  adj.neighbour.assign(n, {-1, -1, -1});
  adj.length.assign(n, {0, 0, 0});
  std::unordered_map<std::uint64_t, std::int64_t> first;  // edge -> 3 f + k of its first use
  first.reserve(n * 2);
  for (std::size_t f = 0; f < n; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      adj.length[f][static_cast<std::size_t>(k)] =
          (mesh.vertices[static_cast<std::size_t>(a)] - mesh.vertices[static_cast<std::size_t>(b)]).norm();
      const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
      const std::uint64_t key = (lo << 32) | hi;
      const std::int64_t here = static_cast<std::int64_t>(3 * f) + k;
      auto [it, inserted] = first.try_emplace(key, here);
      if (inserted) continue;
      if (it->second < 0) {
        return make_error(ErrorCode::kInvalidMesh, "segmentation: edge " + std::to_string(a) + "-" + std::to_string(b) +
                                                       " is used by more than two triangles (non-manifold)");
      }
      const auto g = static_cast<std::size_t>(it->second / 3);
      const auto j = static_cast<std::size_t>(it->second % 3);
      adj.neighbour[f][static_cast<std::size_t>(k)] = static_cast<int>(g);
      adj.neighbour[g][j] = static_cast<int>(f);
      it->second = -1;  // both sides seen
    }
  }
  return adj;
}

double triangle_area(const TriangleMesh& mesh, std::size_t f) {
  const auto& t = mesh.triangles[f];
  const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
  const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
  const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
  return 0.5 * (b - a).cross(c - a).norm();
}

// Labels -> edge-connected patches (numbered in order of their lowest triangle).
std::vector<int> split_into_patches(const std::vector<int>& label, const Adjacency& adj, int& count) {
  const std::size_t n = label.size();
  std::vector<int> patch(n, -1);
  std::vector<std::size_t> stack;
  count = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (patch[seed] >= 0) continue;
    patch[seed] = count;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::size_t f = stack.back();
      stack.pop_back();
      for (int g : adj.neighbour[f]) {
        if (g < 0 || patch[static_cast<std::size_t>(g)] >= 0 || label[static_cast<std::size_t>(g)] != label[f]) continue;
        patch[static_cast<std::size_t>(g)] = count;
        stack.push_back(static_cast<std::size_t>(g));
      }
    }
    ++count;
  }
  return patch;
}

// Merges patches below `min_area` into the neighbour sharing the longest boundary with them,
// smallest first (ties: lowest id), until none is left that has a neighbour. Returns the
// surviving patch of each input patch.
std::vector<int> merge_small_patches(const std::vector<int>& patch, int count, const std::vector<double>& face_area,
                                     const Adjacency& adj, double min_area) {
  std::vector<double> area(static_cast<std::size_t>(count), 0.0);
  std::vector<std::map<int, double>> border(static_cast<std::size_t>(count));
  for (std::size_t f = 0; f < patch.size(); ++f) {
    area[static_cast<std::size_t>(patch[f])] += face_area[f];
    for (std::size_t k = 0; k < 3; ++k) {
      const int g = adj.neighbour[f][k];
      if (g < 0) continue;
      const int p = patch[f], q = patch[static_cast<std::size_t>(g)];
      if (p != q) border[static_cast<std::size_t>(p)][q] += adj.length[f][k];  // counted once from each side
    }
  }
  std::vector<int> parent(static_cast<std::size_t>(count));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> alive(static_cast<std::size_t>(count), 1);
  while (true) {
    int small = -1;
    for (int p = 0; p < count; ++p) {
      const auto up = static_cast<std::size_t>(p);
      if (!alive[up] || area[up] >= min_area || border[up].empty()) continue;
      if (small < 0 || area[up] < area[static_cast<std::size_t>(small)]) small = p;
    }
    if (small < 0) break;
    const auto us = static_cast<std::size_t>(small);
    int into = -1;
    double best = -1;
    for (const auto& [q, len] : border[us]) {
      if (len > best) {  // map order: the lowest id wins ties
        best = len;
        into = q;
      }
    }
    const auto ui = static_cast<std::size_t>(into);
    alive[us] = 0;
    parent[us] = into;
    area[ui] += area[us];
    border[ui].erase(small);
    for (const auto& [q, len] : border[us]) {
      if (q == into) continue;
      const auto uq = static_cast<std::size_t>(q);
      border[ui][q] += len;
      border[uq].erase(small);
      border[uq][into] += len;
    }
    border[us].clear();
  }
  std::vector<int> root(static_cast<std::size_t>(count));
  for (int p = 0; p < count; ++p) {
    int r = p;
    while (parent[static_cast<std::size_t>(r)] != r) r = parent[static_cast<std::size_t>(r)];
    root[static_cast<std::size_t>(p)] = r;
  }
  return root;
}

}  // namespace

Result<Segmentation> segment_by_sdf(const TriangleMesh& input, const SegmentationOptions& options) {
  if (options.clusters < 1) return make_error(ErrorCode::kInvalidArgument, "segmentation: clusters must be at least 1");
  if (options.rays < 1) return make_error(ErrorCode::kInvalidArgument, "segmentation: rays must be at least 1");
  if (!(options.smoothing >= 0) || !std::isfinite(options.smoothing))
    return make_error(ErrorCode::kInvalidArgument, "segmentation: smoothing must be a finite number >= 0");
  if (!(options.cone_angle > 0 && options.cone_angle < M_PI))
    return make_error(ErrorCode::kInvalidArgument, "segmentation: cone_angle must be in (0, pi) radians");
  if (!(options.min_area_fraction >= 0 && options.min_area_fraction < 1))
    return make_error(ErrorCode::kInvalidArgument, "segmentation: min_area_fraction must be in [0, 1)");
  const std::size_t n = input.triangles.size();
  if (n == 0) return make_error(ErrorCode::kInvalidMesh, "segmentation: the mesh has no triangles");
  for (const auto& t : input.triangles) {
    for (int v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= input.vertices.size())
        return make_error(ErrorCode::kInvalidMesh, "segmentation: a triangle refers to a missing vertex");
    }
  }

  auto adjacency = build_adjacency(input);
  if (!adjacency) return adjacency.error();
  const Adjacency& adj = *adjacency;

  // The input as a CGAL surface: face i is triangle i (referenced vertices only).
  Mesh full;
  {
    std::vector<Mesh::Vertex_index> vmap(input.vertices.size(), Mesh::null_vertex());
    for (const auto& t : input.triangles) {
      for (int v : t) {
        auto& slot = vmap[static_cast<std::size_t>(v)];
        if (slot == Mesh::null_vertex()) {
          const Eigen::Vector3d& p = input.vertices[static_cast<std::size_t>(v)];
          slot = full.add_vertex(Point(p.x(), p.y(), p.z()));
        }
      }
    }
    for (std::size_t f = 0; f < n; ++f) {
      const auto& t = input.triangles[f];
      const Face added = full.add_face(vmap[static_cast<std::size_t>(t[0])], vmap[static_cast<std::size_t>(t[1])],
                                       vmap[static_cast<std::size_t>(t[2])]);
      if (added == Mesh::null_face()) {
        return make_error(ErrorCode::kInvalidMesh, "segmentation: triangle " + std::to_string(f) +
                                                       " breaks the surface (non-manifold, misoriented or repeated)");
      }
    }
  }

  // Work on a decimated copy if the mesh is large.
  const bool decimate = options.max_faces > 0 && n > options.max_faces;
  Mesh reduced;
  if (decimate) {
    reduced = full;
    // A closed triangle mesh has 3/2 edges per face.
    SMS::Count_stop_predicate<Mesh> stop(options.max_faces * 3 / 2);
    // Shortest edge first, so the triangles stay of similar size: CGAL's clustering and graph
    // cut weigh every face alike, and a decimation that keeps flat regions coarse (Lindstrom-
    // Turk cost) leaves thin parts too few faces to hold their own label. The Lindstrom-Turk
    // placement keeps the volume, hence the thickness the SDF measures.
    SMS::edge_collapse(reduced, stop,
                       CGAL::parameters::get_cost(SMS::Edge_length_cost<Mesh>())
                           .get_placement(SMS::LindstromTurk_placement<Mesh>()));
    reduced.collect_garbage();
  }
  Mesh& work = decimate ? reduced : full;

  auto raw_map = work.add_property_map<Face, double>("f:zomefab_raw_sdf", -1.0).first;
  auto sdf_map = work.add_property_map<Face, double>("f:zomefab_sdf", 0.0).first;
  auto seg_map = work.add_property_map<Face, std::size_t>("f:zomefab_segment", 0).first;
  // CGAL's SDF is deterministic: rays come from a fixed disk sampling around each normal.
  CGAL::sdf_values(work, raw_map, options.cone_angle, static_cast<std::size_t>(options.rays), false);
  bool any_valid = false;
  for (Face f : faces(work)) {
    sdf_map[f] = raw_map[f];
    any_valid = any_valid || raw_map[f] >= 0;
  }
  if (!any_valid) return make_error(ErrorCode::kInvalidMesh, "segmentation: no SDF ray met the far side (not a closed surface?)");
  const auto [sdf_min, sdf_max] = CGAL::sdf_values_postprocessing(work, sdf_map);
  std::vector<int> label(n, 0);
  std::vector<double> raw_sdf(n, -1.0);
  // Constant SDF (e.g. a sphere): one cluster; CGAL's normalization would divide by zero.
  const bool flat = !(sdf_max - sdf_min > 1e-12 * std::max(1.0, std::abs(sdf_max)));
  if (!flat) {
    // K-means cannot place more centres than there are faces.
    const auto clusters = std::min<std::size_t>(static_cast<std::size_t>(options.clusters), work.number_of_faces());
    CGAL::segmentation_from_sdf_values(work, sdf_map, seg_map, clusters, options.smoothing);
  }

  if (decimate) {
    Tree tree(faces(work).first, faces(work).second, work);
    tree.build();
    tree.accelerate_distance_queries();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) {
        const auto& t = input.triangles[f];
        const Eigen::Vector3d c = (input.vertices[static_cast<std::size_t>(t[0])] +
                                   input.vertices[static_cast<std::size_t>(t[1])] +
                                   input.vertices[static_cast<std::size_t>(t[2])]) /
                                  3.0;
        const Face nearest = tree.closest_point_and_primitive(Point(c.x(), c.y(), c.z())).second;
        label[f] = flat ? 0 : static_cast<int>(seg_map[nearest]);
        raw_sdf[f] = raw_map[nearest];
      }
    });
  } else {
    for (std::size_t f = 0; f < n; ++f) {
      const Face face(static_cast<Mesh::size_type>(f));
      label[f] = flat ? 0 : static_cast<int>(seg_map[face]);
      raw_sdf[f] = raw_map[face];
    }
  }

  // One segment per edge-connected patch, slivers merged away.
  std::vector<double> face_area(n);
  double total_area = 0;
  for (std::size_t f = 0; f < n; ++f) {
    face_area[f] = triangle_area(input, f);
    total_area += face_area[f];
  }
  int patch_count = 0;
  const std::vector<int> patch = split_into_patches(label, adj, patch_count);
  const std::vector<int> root =
      merge_small_patches(patch, patch_count, face_area, adj, options.min_area_fraction * total_area);

  // Number the surviving patches by decreasing area, ties by lowest triangle.
  std::vector<double> root_area(static_cast<std::size_t>(patch_count), 0.0);
  std::vector<std::size_t> root_first(static_cast<std::size_t>(patch_count), n);
  for (std::size_t f = 0; f < n; ++f) {
    const auto r = static_cast<std::size_t>(root[static_cast<std::size_t>(patch[f])]);
    root_area[r] += face_area[f];
    root_first[r] = std::min(root_first[r], f);
  }
  std::vector<int> roots;
  for (int p = 0; p < patch_count; ++p) {
    if (root[static_cast<std::size_t>(p)] == p) roots.push_back(p);
  }
  std::sort(roots.begin(), roots.end(), [&](int a, int b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (root_area[ua] != root_area[ub]) return root_area[ua] > root_area[ub];
    return root_first[ua] < root_first[ub];
  });
  std::vector<int> number(static_cast<std::size_t>(patch_count), -1);
  Segmentation out;
  out.count = static_cast<int>(roots.size());
  out.area.resize(roots.size());
  for (std::size_t i = 0; i < roots.size(); ++i) {
    number[static_cast<std::size_t>(roots[i])] = static_cast<int>(i);
    out.area[i] = root_area[static_cast<std::size_t>(roots[i])];
  }
  out.face_segment.resize(n);
  for (std::size_t f = 0; f < n; ++f)
    out.face_segment[f] = number[static_cast<std::size_t>(root[static_cast<std::size_t>(patch[f])])];
  out.sdf = std::move(raw_sdf);
  return out;
}

}  // namespace zomefab
