// Mesh intake: read a triangle mesh, check it, orient it outward, scale it to millimetres.
// The mesh type is plain data (no CGAL in this header); algorithms are free functions.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/status.hpp"

namespace zomefab {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Everything `zomefab info` reports about a mesh, computed without changing it.
struct MeshReport {
  std::size_t vertices = 0;            // referenced vertices
  std::size_t unreferenced_vertices = 0;
  std::size_t triangles = 0;
  std::size_t degenerate_triangles = 0;  // zero area or a repeated vertex
  std::size_t components = 0;            // connected through shared edges
  std::size_t open_edges = 0;            // used by one triangle
  std::size_t nonmanifold_edges = 0;     // used by three or more triangles
  std::size_t nonmanifold_vertices = 0;  // whose triangles form more than one fan
  std::size_t misoriented_edges = 0;     // manifold edges used twice in the same direction
  bool has_nan = false;                  // a NaN or infinite coordinate
  double signed_volume = 0;              // > 0: wound outward
  Eigen::AlignedBox3d bbox;
  // Up to 10 examples of each fault, as vertex index pairs / vertex indices (0-based).
  std::vector<std::array<int, 2>> open_edge_examples, nonmanifold_edge_examples;
  std::vector<int> nonmanifold_vertex_examples;
  // Pairs of triangles that meet other than in the edge or vertex they share (CGAL, exact
  // predicates). analyze_mesh leaves these alone (it also checks the pipeline's generated meshes
  // of a million triangles, where the test would take about 1.5 s each): check_self_intersections
  // fills them, and only for a closed, manifold, consistently oriented mesh with finite
  // coordinates. Otherwise self_intersections_checked is false and the count 0.
  bool self_intersections_checked = false;
  std::size_t self_intersecting_pairs = 0;
  std::vector<std::array<int, 2>> self_intersection_examples;  // up to 10 triangle index pairs (0-based)
  std::vector<Eigen::Vector3d> self_intersection_points;       // a point where each example pair meets

  bool closed() const { return open_edges == 0; }
  bool manifold() const { return nonmanifold_edges == 0 && nonmanifold_vertices == 0; }
  bool consistently_oriented() const { return misoriented_edges == 0; }
  bool outward() const { return signed_volume > 0; }
};

// Reads OBJ, STL (ASCII or binary), PLY or OFF by extension (case-insensitive). Coincident
// vertices of STL files are merged (STL stores each triangle's corners separately).
// The file is never modified.
// `warnings` (when given) gets what was skipped: lines of an OBJ whose statement is unknown
// (other readers skip them too).
Result<TriangleMesh> read_mesh(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

MeshReport analyze_mesh(const TriangleMesh& mesh);

// Adds the self-intersection figures to `report`, analyze_mesh's report of `mesh` (which it
// needs to know whether the mesh can be tested). Measured: 0.11 s on nefertiti.obj (70k
// triangles), 0.14 s on horse.ply (97k), one core.
void check_self_intersections(const TriangleMesh& mesh, MeshReport& report);

// Why the mesh cannot be used as it is (one line naming the faults, with example edges),
// or OK. Checks: triangles present, finite coordinates, closed, manifold, consistently
// oriented, non-zero volume.
Status check_usable(const MeshReport& report);

// Reverses every triangle if the mesh is wound inward (negative volume).
TriangleMesh oriented_outward(TriangleMesh mesh, const MeshReport& report);

enum class Axis { kX = 0, kY = 1, kZ = 2 };
std::optional<Axis> parse_axis(std::string_view name);  // "x", "y", "z"
const char* axis_name(Axis a);

struct ScaleRequest {
  std::optional<double> height_mm;  // extent along `up`
  std::optional<double> size_mm;    // largest extent
  Axis up = Axis::kY;
};

// The uniform factor from file units to millimetres; error if the request is not
// exactly one of height/size, not positive, or the model has no extent.
Result<double> scale_factor(const MeshReport& report, const ScaleRequest& request);

// Every vertex multiplied by `factor` (about the origin: the input's coordinates, scaled).
TriangleMesh scaled(TriangleMesh mesh, double factor);

// A mesh ready for the pipeline: read, checked, oriented outward, scaled to millimetres, free of
// self-intersections (repaired with CGAL if needed; an error if the repair does not leave a
// closed, manifold, consistently oriented mesh without them).
struct PreparedModel {
  TriangleMesh mesh;  // millimetres, outward
  MeshReport input_report;  // of the file; self-intersections of `mesh` before repair, points in file units
  double scale = 1;   // millimetres per file unit
  bool flipped = false;
  std::size_t repaired_self_intersections = 0;  // triangle pairs of the input the repair removed
  Axis up = Axis::kY;
  std::vector<std::string> read_warnings;  // what the reader skipped (read_mesh)
};
Result<PreparedModel> prepare_model(const std::filesystem::path& path, const ScaleRequest& request);

// Human-readable multi-line text of a report (for `zomefab info`).
std::string format_report(const MeshReport& report);

}  // namespace zomefab
