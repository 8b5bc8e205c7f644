// Mesh intake: read a triangle mesh, check it, orient it outward, scale it to millimetres.
// The mesh type is plain data (no CGAL in this header); algorithms are free functions.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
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

// Triangles of a closed, manifold mesh that cross others (CGAL, exact predicates) removed by
// CGAL's self-intersection repair (then zero-area triangles collapsed), kept only when the result
// is closed, manifold, as many components and crosses nowhere; else the mesh is left as it was.
// Returns the crossing pairs found; `left` (if given) the pairs the mesh still has.
std::size_t repair_crossings(TriangleMesh& mesh, std::size_t* left = nullptr);

// Each triangle's part: triangles joined through shared vertices are one part; parts are
// numbered 0, 1, ... in the order of their first triangle. Deterministic.
std::vector<int> triangle_parts(const TriangleMesh& mesh);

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

// What to do with a mesh that cannot be used as it is (check_usable fails, or it intersects
// itself and CGAL's self-intersection repair fails).
enum class RepairMode {
  kAuto,  // the least change that works: soup clean-up, non-manifold splits, hole filling, union
          // of overlapping parts, self-intersection removal; the alpha wrap when those fail
  kWrap,  // always rebuild the surface with CGAL's 3D alpha wrapping
  kNone,  // refuse a mesh that is not usable as it is (self-intersections are still repaired)
};
std::optional<RepairMode> parse_repair_mode(std::string_view name);  // "auto", "wrap", "none"
const char* repair_mode_name(RepairMode mode);

struct RepairOptions {
  RepairMode mode = RepairMode::kAuto;
  // A boundary cycle (hole) is filled when its perimeter is at most this many times the model's
  // bounding-box diagonal (4: any hole short of the model's whole outline; a box without its lid
  // has 2.3). A longer one makes auto wrap. Filling beats wrapping an opening wider than alpha:
  // the wrap would go round both sides of the sheet and make a hollow, two-sided model.
  double max_hole_fraction = 4.0;
  // The alpha wrap's alpha (openings and gaps narrower than about this are bridged) and offset
  // (the wrap's distance outside the input), in millimetres; 0 = chosen from the model's size
  // (alpha_mm: diagonal / 250, within 1-4 mm; offset_mm: alpha / 10). Both well under the
  // 2.5 mm shell.
  double alpha_mm = 0;
  double offset_mm = 0;
};

// What the repair did, for the report and `zomefab info`.
struct RepairReport {
  RepairMode mode = RepairMode::kAuto;
  bool changed = false;                 // the pipeline's mesh is not the input's (scaled) triangles
  std::vector<std::string> steps;       // one line per step taken, in order
  std::size_t merged_vertices = 0, removed_triangles = 0, split_vertices = 0;
  std::size_t holes_filled = 0;
  double largest_hole_filled_mm = 0;
  std::size_t parts = 1;                // closed parts after clean-up and hole filling
  std::size_t parts_dropped = 0;        // parts without volume (flaps, single triangles)
  std::size_t parts_joined = 0;         // parts merged by the union
  bool wrapped = false;
  double alpha_mm = 0, offset_mm = 0;   // of the wrap, when wrapped
  // Measured on the result: how far its surface lies from the input's triangles (max, mean; at
  // its vertices and triangle centroids), in millimetres. 0 when nothing changed.
  double max_deviation_mm = 0, mean_deviation_mm = 0;
};

// Makes a closed, 2-manifold, consistently oriented mesh (millimetres) out of `mesh`, a soup
// whose faults analyze_mesh found, as RepairOptions says. Self-intersections are not looked
// for here (prepare_model does that on the result). An error naming what was tried when no
// step gives a usable mesh.
Result<TriangleMesh> repair_mesh(const TriangleMesh& mesh, const RepairOptions& options, RepairReport& report);

// The alpha wrap alone (RepairMode::kWrap, and auto's last resort): fills `report`'s wrap fields.
Result<TriangleMesh> wrap_mesh(const TriangleMesh& mesh, const RepairOptions& options, RepairReport& report);

// A mesh ready for the pipeline: read, checked, repaired if needed (RepairOptions), oriented
// outward, scaled to millimetres, free of self-intersections (repaired with CGAL if needed; an
// error if no repair leaves a closed, manifold, consistently oriented mesh without them).
struct PreparedModel {
  TriangleMesh mesh;  // millimetres, outward
  MeshReport input_report;  // of the file; self-intersections of `mesh` before repair, points in file units
  double scale = 1;   // millimetres per file unit
  bool flipped = false;
  std::size_t repaired_self_intersections = 0;  // triangle pairs of the input the repair removed
  Axis up = Axis::kY;
  std::vector<std::string> read_warnings;  // what the reader skipped (read_mesh)
  RepairReport repair;                     // what was done to make the mesh usable
};
Result<PreparedModel> prepare_model(const std::filesystem::path& path, const ScaleRequest& request,
                                    const RepairOptions& repair = {});

// Human-readable multi-line text of a report (for `zomefab info`).
std::string format_report(const MeshReport& report);

}  // namespace zomefab
