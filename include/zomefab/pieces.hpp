// The printed shell cut into pieces (paper §5.1): each label of a surface partition becomes one
// closed 2-manifold solid, from the model's surface through the shell's thickness, with a kerf
// between neighbours. Volumetric (OpenVDB): the shell is {x : -t <= d(x) <= 0} for the model's
// signed distance d, and piece i is the part of it nearer to the triangles labelled i than to
// any other label's, by at least the kerf (a bisector, so neighbours cannot overlap and the cut
// runs straight through the thickness). src/shell/cut_pieces.cpp is its only translation unit.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/progress.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct PieceCutOptions {
  double thickness_mm = 2.5;  // the shell's; > 0
  // > 0, at most thickness / 2; 0 (the default) = 0.5 mm, or the finest voxel that fits
  // max_voxels when 0.5 mm does not (a 600 mm rocker-arm: 0.54 mm), so a usable model is not
  // refused for its size; a size given is kept or refused.
  double voxel_mm = 0;
  // Gap between neighbouring pieces, >= 0 and < thickness: the nominal gap at the surface;
  // below it the gap is between 1 and ~1.75 kerfs (see cut_pieces.cpp). 0.3 mm: a glue gap for
  // FDM pieces; measured on bunny at 400 mm with 0.5 mm voxels, no neighbours cross at 0.3 or
  // 0.5 mm (the validator checks every build).
  double kerf_mm = 0.3;
  // Refuse (or, with voxel_mm = 0, coarsen) when the stored band would exceed this many voxels.
  double max_voxels = 7e7;
  // volumeToMesh's adaptivity (0..1): merges voxel faces where the surface is flat. Measured on
  // spot at 400 mm (16 pieces, 0.5 mm voxels, kerf 0.2 mm): 0 -> 7.3 M triangles, Hausdorff
  // 0.41 mm; 0.05 -> 0.92 M, 0.43 mm; 0.1 -> 0.78 M, 0.57 mm. Closed and manifold in all three.
  double adaptivity = 0.05;
  // Thinnest wall and narrowest gap a piece keeps, mm (0 = off, at most the thickness). A level
  // set of 0.5 mm voxels loses what is thinner than a voxel: knife edges, fins, and cracks or
  // slits, which it fills (max-planck 1.15 mm, nefertiti 1.65, horse 2.38 mm from the input at
  // 400 mm). There the surface moves out (thin wall) or in (narrow gap) by half the difference,
  // so the piece keeps the feature at a printable width: two 0.4 mm extrusion lines.
  double min_feature_mm = 0.8;
  // Move the outer face's vertices onto the input's planes (sharp creases and corners kept;
  // cut_pieces.cpp, snap_to_input).
  bool snap_to_input = true;
  // Cuts that let pieces slide on (connect.hpp): per label, the unit direction its piece comes
  // off along (model frame, from the ball out; zero: none), and its place in the assembly order.
  // Where the piece that goes on later would drag over the other on its way (its direction leans
  // towards the other piece), the cut between them leans from the surface normal to follow that
  // direction (at most 60°), so it slides along the cut past the other. Empty: the cut is the
  // seam swept along the surface normal.
  std::vector<Eigen::Vector3d> label_direction;
  std::vector<int> label_rank;
  // Told each part of the cut as it goes ("cut: band", "cut: pieces" with the share of labels
  // meshed, ...); may be called from worker threads. Empty: silent.
  ProgressFn progress;
};

struct CutPiece {
  int label = -1;          // the partition label it was cut for
  TriangleMesh mesh;       // closed, outward, model millimetres (as assembled)
  double volume_mm3 = 0;
  double outer_area_mm2 = 0;  // of the label's triangles of the model surface
  std::size_t components = 0;  // edge-connected components of `mesh` (1 expected)
  bool closed_manifold = false;
  // Voxel-sized closed specks the mesher left apart from the piece (removed) and their volume.
  std::size_t dropped_specks = 0;
  double dropped_volume_mm3 = 0;
  // Solid islands apart from the piece, below a cube of the shell's thickness (removed).
  std::size_t dropped_islands = 0;
  double dropped_island_volume_mm3 = 0;
  // Closed voids inside the piece (bubbles of the inner offset under one label), filled.
  std::size_t filled_voids = 0;
  double filled_volume_mm3 = 0;
  // Pairs of its triangles that cross (CGAL), left by adaptive meshing and the snap (sub-voxel):
  // removed by CGAL's self-intersection repair (repaired_self_intersections); what is left
  // when that repair fails (0 on the shared models) stays here, and validate refuses it.
  std::size_t self_intersections = 0;
  std::size_t repaired_self_intersections = 0;
  // Outer-face vertices moved onto the input's planes (snap_to_input).
  std::size_t snapped_vertices = 0;
  // Zero-area triangles adaptive meshing left (T-junction fillers), removed by CGAL.
  std::size_t removed_degenerate = 0;
  // When the mesher's surface was not a closed manifold (two sheets of the surface through one
  // voxel: a slit or a touching limb narrower than a voxel), what repair_mesh did to make it one
  // (its steps, "; "-joined); empty when nothing was needed. A piece it could not repair keeps
  // closed_manifold false and the build stops (exit 3) with what was tried.
  std::string repair;
};

struct CutResult {
  std::vector<CutPiece> pieces;  // one per label that has triangles and a volume (more: parts_split_off), in label order
  // Labels with triangles whose field is empty (a cavity sealed off below a voxel, filled as
  // solid by the volume): no piece, and the model area they hold.
  std::size_t labels_without_volume = 0;
  double area_without_volume_mm2 = 0;
  // Pieces beyond one per label: a label's solid in several parts, each at least a cube of the
  // shell's thickness (the kerf cut it through where its patch narrows below the kerf), gives a
  // piece per part, with the same label.
  std::size_t parts_split_off = 0;
  // Model triangles on a wall thinner than min_feature (the inward ray from the centroid meets
  // the surface sooner: thickened) or beside a narrower gap (the outward ray: widened).
  std::size_t thin_wall_triangles = 0, thin_gap_triangles = 0;
  double thin_wall_area_mm2 = 0, thin_gap_area_mm2 = 0;
  double shell_volume_mm3 = 0;   // the uncut shell, meshed from the same field, and the voids filled
  double voxel_mm = 0;           // used
  std::size_t stored_voxels = 0;
  // Two-sided distance between the pieces' outer faces and the input surface, mm (sampled:
  // every piece vertex within 0.5 voxel of the surface to the input; every input triangle's
  // corners and centroid to the nearest piece), except input points in the kerf (within a kerf
  // and a voxel of a seam), whose largest distance is seam_hausdorff_mm, and the thin features
  // moved on purpose by min_feature (model triangles with a vertex shifted, and piece vertices
  // nearest to them): thin_feature_hausdorff_mm.
  double outer_hausdorff_mm = 0;
  double seam_hausdorff_mm = 0;
  double thin_feature_hausdorff_mm = 0;
  // Input points on the walls of a cavity closed off below a voxel, which the volume fills as
  // solid (the field at a triangle's centroid is over 2 voxels from zero, or its label has no
  // volume): kept out of outer_hausdorff_mm.
  double sealed_cavity_hausdorff_mm = 0;
  // Where it is reached (model millimetres) and on which side: true when an input point is that
  // far from every piece (a feature the pieces lost), false when a piece vertex is that far
  // from the input.
  Eigen::Vector3d outer_hausdorff_at = Eigen::Vector3d::Zero();
  bool outer_hausdorff_on_input = false;
  struct Seconds {
    double band = 0, other_label = 0, fields = 0, meshing = 0, shell = 0, hausdorff = 0;
  } seconds;
  bool band_reused = false;  // the band came from a CutBandCache
  // Labels whose field came out as in the CutBandCache's last cut: their pieces taken as made there.
  int labels_reused = 0;
};

// A cut's distance band (with its thin-feature shift), kept for another cut of the same surface
// at the same voxel, thickness and min_feature: a build's joining of interlocked pieces cuts the
// shell again with fewer labels, and the band does not depend on the labels (a quarter to a
// third of a cut; the joined cuts were 19-56 s of the piece-heavy models' builds at 400 mm). It
// also keeps the last cut's pieces by label, keyed by the label's field and no-merge mask: a
// label of the next cut whose key comes out the same takes its pieces as they were (a label away
// from the pair joined; cut_pieces' labels_reused). It holds the band's voxels and those pieces
// until cleared.
class CutBandCache {
 public:
  CutBandCache();
  ~CutBandCache();
  CutBandCache(const CutBandCache&) = delete;
  CutBandCache& operator=(const CutBandCache&) = delete;
  void clear();
  bool holds_band() const;
  std::size_t bytes() const;  // what it holds takes (the band's grids, the surface's copy, the pieces)
  std::size_t reuses() const { return reuses_; }  // cuts that used the band as it was
  struct Impl;

 private:
  friend Result<CutResult> cut_pieces(const TriangleMesh&, const std::vector<int>&, int, const PieceCutOptions&, CutBandCache*);
  std::unique_ptr<Impl> impl_;
  std::size_t reuses_ = 0;
};

// `outer_mm` closed and outward; `triangle_label[t]` in [0, labels) for each triangle. With
// `band_cache`, the band is taken from it when it was made for this surface and these options,
// else made and left in it; the pieces are the same either way.
Result<CutResult> cut_pieces(const TriangleMesh& outer_mm, const std::vector<int>& triangle_label, int labels,
                             const PieceCutOptions& options = {}, CutBandCache* band_cache = nullptr);

// The voxel a model of this largest extent is cut at by default (voxel_mm = 0) before any
// memory limit: 0.5 mm up to 650 mm, 1/1300 of the extent above (0.77 mm at 1 m: the band of a
// 1 m bust then fits 4 GB; at 2 m the cap), at most half the shell's thickness. What a voxel
// loses (the outer surface within about a voxel of the model) stays below 0.1 % of the size.
double default_piece_voxel_mm(double largest_extent_mm, double thickness_mm);
constexpr double kVoxelPerExtent = 1.0 / 1300;

// The voxel cut_pieces would use for voxel_mm = 0: default_piece_voxel_mm for the mesh's box,
// coarser where the band would exceed max_voxels.
double auto_piece_voxel_mm(const TriangleMesh& outer_mm, const PieceCutOptions& options);

// The band voxels the cut stores for a surface of `area_mm2` (the estimate cut_pieces checks
// against max_voxels), and the peak memory per stored voxel: about 96 bytes from issue 12's report
// (max-planck at 1 m with --voxel 0 peaked at 6.7 GB, the cut then at its 7.0e7-voxel limit),
// taken as 100; since the cut's memory changes its peaks are 62-82 bytes a voxel (spot and
// max-planck, 300 mm to 1 m: docs/benchmarks.md), so 100 is kept as the margin.
double piece_band_voxels(double area_mm2, double thickness_mm, double voxel_mm);
constexpr double kCutBytesPerVoxel = 100;
// What a build holds beside the band, per mm² of the model's surface (the refined surface, the
// pieces and their fused solids, the order search's ray trees and caches): it does not shrink
// with a coarser voxel. Fitted with the band term to the builds' peaks at 300 mm to 2 m
// (docs/benchmarks.md, issue 12), rounded up.
constexpr double kBuildBytesPerSurfaceMm2 = 1000;

}  // namespace zomefab
