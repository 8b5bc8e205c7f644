// Mesh-level clean-up of a cut piece (cut_pieces.cpp meshes it, these make it one closed
// manifold solid): specks dropped, crossing triangles and mesher faults repaired. No OpenVDB.
#pragma once
#include <cstddef>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/pieces.hpp"

namespace zomefab::detail {

// Removes components of `m` whose volume is below `min_volume` (voxel-sized specks the mesher
// leaves where a piece's field grazes zero); returns how many, adding their volume to *dropped.
std::size_t drop_specks(TriangleMesh& m, double min_volume, double* dropped);

// Removes the solid components of `m` other than its largest whose volume is below
// `max_volume`: islands of a piece's field cut off from it, too small to print or place as a
// piece of their own (ogre at 400 mm: 3.6 mm³ beside a 2,400 mm³ piece, at the lips of its
// sealed mouth). Returns how many, adding their volume to *dropped.
std::size_t drop_islands(TriangleMesh& m, double max_volume, double* dropped);

// Takes the solid components of `m` other than its largest out of it and returns them (largest
// first), when every component of `m` is solid (no void left). A label's patch is connected on
// the surface, but its solid need not be: where the patch narrows below the kerf, the kerf cuts
// it through. Each part is printed and placed as a piece of its own (same label).
std::vector<TriangleMesh> split_off_parts(TriangleMesh& m);

// Fills the closed voids inside `m` (its inward-facing components) when it has a solid one.
// Where a part of the model is a little thicker than twice the shell but joined to the rest by
// a thinner neck, the inner offset leaves a bubble; under one piece it is out of the frame's
// reach (ogre at 400 mm: 15.8 and 2.0 mm³ inside a 3,079 mm³ piece of the face). Filled, the piece
// is one component and the slicer prints the bubble as infill. A piece filled round the frame
// itself would need one piece round the whole inside: the cut fills only with two or more, and
// validate's frame-overlap check would refuse it. Returns how many, adding their volume to
// *filled.
std::size_t fill_voids(TriangleMesh& m, double* filled);

// CGAL's self-intersection repair on a piece's crossing triangles (a few sub-voxel pairs, at
// creases and where the snap met the mesher's merging): repair_crossings. `pairs` must be the
// crossing pairs just counted on the piece's mesh (crossing_pairs; the repair does not count
// them again, and CGAL's repair is told their triangles). Sets self_intersections to the pairs
// left and repaired_self_intersections to those removed.
void remove_crossings(CutPiece& piece, const std::vector<std::array<int, 2>>& pairs);

// A piece the mesher left open, non-manifold or with slivers (where two sheets of the surface
// pass through one voxel): the mesh repair's small steps, else an alpha wrap at one voxel. Kept
// only if the result is one closed manifold with the piece's volume within 1 %; `piece.repair`
// says what was done, or "failed: ..." with the faults left.
void repair_piece(CutPiece& piece, double voxel_mm);

}  // namespace zomefab::detail
