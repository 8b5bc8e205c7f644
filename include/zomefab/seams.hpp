// Seams between shell pieces: the boundaries of a surface partition, measured and made smooth.
// A seam follows triangle edges, so on a coarse mesh it zigzags with teeth the size of the
// triangles (5-10 mm on spot at 400 mm): visible on the finished object, and teeth that
// interlock stand in the way of sliding a piece on along its peg. Here:
//  - the tortuosity of each seam: its length over the length of a smoothed copy (a Gaussian of
//    sigma_mm along the polyline), 1 for a straight or gently curved seam, sqrt(2) for a
//    staircase of steps much shorter than sigma;
//  - a refinement of the surface that keeps it exactly (edges longer than max_edge_mm bisected
//    at their midpoints, longest first) so the partition has finer edges to follow;
//  - seam smoothing: the vertices along each seam slid on the surface toward the midpoint of
//    their seam neighbours (a discrete curvature flow of the seam polyline), each move kept
//    only if the surface stays within max_deviation_mm of the unsmoothed one and no triangle
//    flips or degenerates;
//  - partition_with_smooth_seams: refinement, partition_surface, smoothing and the constraints
//    re-checked, in one call (what `zomefab build` runs).
// Deterministic: same input, same output.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "zomefab/coverage.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/partition.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct SeamTortuosityOptions {
  // The smoothed seam: the polyline resampled every ~step_mm, then 2 sigma² / step² rounds of
  // x_i <- (x_{i-1} + 2 x_i + x_{i+1}) / 4 (each adds step²/2 of variance: a Gaussian of
  // sigma_mm along the curve), the ends of an open seam held. 5 mm removes teeth of 10 mm
  // period (to 0.7 % of their amplitude) and keeps bends of 20 mm radius and more (a circle
  // of radius R shrinks by a factor exp(-sigma²/2R²): 3.1 % at R = 20 mm, 0.5 % at 50 mm).
  double sigma_mm = 5.0;
  double step_mm = 0.5;
};

// One seam: a maximal chain of mesh edges between the triangles of two labels, from a junction
// (a vertex where three or more labels meet) to a junction, or a closed loop.
struct SeamCurve {
  int label_a = -1, label_b = -1;  // label_a < label_b
  bool closed = false;
  std::vector<Eigen::Vector3d> points;  // the chain's vertices in order (closed: first not repeated)
  double length_mm = 0, smoothed_length_mm = 0;
  double tortuosity = 1;  // length / smoothed length, >= 1 up to rounding
};

struct SeamTortuosity {
  std::vector<SeamCurve> seams;  // by (label_a, label_b), then by lowest first vertex
  double median = 1, max = 1;    // over the seams (1 when there are none)
  double length_weighted_mean = 1;
  double total_length_mm = 0;
};

// The tortuosity of one polyline (length / length smoothed as above). Fewer than 3 points or
// zero length: 1.
double polyline_tortuosity(const std::vector<Eigen::Vector3d>& points, bool closed, const SeamTortuosityOptions& options = {});

// Every seam of the labelling. Error if the labels do not match the triangles or the options
// are not positive.
Result<SeamTortuosity> measure_seam_tortuosity(const TriangleMesh& mesh, const std::vector<int>& triangle_label,
                                               const SeamTortuosityOptions& options = {});

// The mesh with every edge longer than max_edge_mm bisected at its midpoint, longest edge
// first (each split halves the edge in both its triangles, joining the midpoint to the
// opposite corners; longest-edge bisection keeps the smallest angle above half the input's).
// New vertices lie on the input's edges, so the surface is the same point set; a mesh whose
// edges are all at most max_edge_mm comes back identical. `parent[t]` is the input triangle
// that triangle t of the output lies in.
struct RefinedMesh {
  TriangleMesh mesh;
  std::vector<int> parent;
  std::size_t split_edges = 0;
};
Result<RefinedMesh> refine_long_edges(const TriangleMesh& mesh, double max_edge_mm);

// Relabels the seams' single-triangle teeth: a triangle with two edge-neighbours of another
// label (and at most one of its own) joins that label, until none is left. Each such move
// shortens the seams (two of the triangle's edges leave them, at most the third joins: the
// triangle inequality), keeps both pieces edge-connected (the triangle was a leaf of its own
// piece) and never moves one of `fixed_triangles` nor takes a label's area below
// `min_label_area_mm2` (the partition's minimum piece area). Returns the triangles relabelled;
// error if the labels do not match the triangles.
Result<std::size_t> remove_seam_teeth(const TriangleMesh& mesh, std::vector<int>& triangle_label,
                                      const std::vector<int>& fixed_triangles, double min_label_area_mm2 = 0);

struct SeamSmoothingOptions {
  int rounds = 40;         // passes over the seam vertices (0: off)
  double step = 0.5;       // of the way to the midpoint of the two seam neighbours per pass
  // A move is kept only if the moved vertex's triangles stay within this of the surface before
  // smoothing (the moved vertex is put back onto that surface; their centroids and the
  // midpoints of its edges are checked), keep their orientation (normal within 60° of the
  // unsmoothed one) and keep a smallest angle of at least min_angle_deg (or do not shrink it).
  double max_deviation_mm = 0.05;
  double min_angle_deg = 10.0;
  // Nor one that takes a label's area below this (the partition's minimum piece area: the
  // flow shrinks a convex piece, and a piece just above the minimum would then fail it).
  double min_label_area_mm2 = 0;
  // A seam vertex whose two seam edges both lie on a crease sharper than this stays: the seam
  // is where it shows least.
  double crease_angle_deg = 30.0;
};

struct SeamSmoothingResult {
  std::size_t seam_vertices = 0;  // vertices inside a seam (two labels, two seam edges)
  std::size_t moved_vertices = 0;
  double largest_move_mm = 0;
  double largest_deviation_mm = 0;  // of the checked points from the unsmoothed surface
};

// Slides the vertices inside seams (not junctions, not corners of `fixed_triangles`) along the
// surface; triangles and labels are unchanged. Error if the labels do not match the triangles.
Result<SeamSmoothingResult> smooth_seams(TriangleMesh& mesh, const std::vector<int>& triangle_label,
                                         const std::vector<int>& fixed_triangles, const SeamSmoothingOptions& options = {});

struct SeamOptions {
  // Edges longer than this are bisected before the partition (0: the input's triangles).
  // 5 mm: the shared models with fine triangles (armadillo, nefertiti at 400 mm) stay
  // almost as they are; spot's 11 mm edges are halved (docs/design.md).
  double max_edge_mm = 5.0;
  bool remove_teeth = true;        // remove_seam_teeth after the partition
  SeamSmoothingOptions smoothing;  // rounds = 0: no smoothing
  SeamTortuosityOptions measure;
};

struct SmoothSeamPartition {
  TriangleMesh mesh;  // the surface the labels are on: refined, seams smoothed
  std::vector<int> parent;  // per triangle of `mesh`: the input triangle it lies in
  // Of `mesh`: labels after the teeth removal; seam length, piece triangles and areas of the
  // smoothed surface; piece orientations (and support) as partition_surface found them, except
  // where the re-check had to run the full search.
  SurfacePartition partition;
  std::size_t split_edges = 0;
  std::size_t teeth_removed = 0;  // triangles relabelled by remove_seam_teeth (and kept)
  SeamSmoothingResult smoothing;
  SeamTortuosity tortuosity;  // of the final seams
  // Smoothed-seam vertices put back where they were because a piece no longer met the
  // printer fit or minimum area once they moved (the partition's hard constraints, re-checked).
  std::size_t reverted_vertices = 0;
  double seconds_refine = 0, seconds_partition = 0, seconds_smooth = 0;
};

// Refines `mesh` (options.max_edge_mm), maps each landing's triangle onto the refined mesh,
// partitions it (partition_surface), smooths the seams and re-checks the constraints the
// smoothing can change (every piece fits the printer and keeps the minimum area; the teeth
// removal keeps connectivity and the landing triangles, the vertex moves change no label),
// then measures the seams. Errors from
// partition_surface are passed on.
Result<SmoothSeamPartition> partition_with_smooth_seams(const TriangleMesh& mesh, const std::vector<PegLanding>& landings,
                                                        const PartitionOptions& partition, const SeamOptions& options = {});

}  // namespace zomefab
