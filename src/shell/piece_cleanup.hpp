// Mesh-level clean-up of a cut piece (cut_pieces.cpp meshes it, these make it one closed
// manifold solid): specks dropped, crossing triangles and mesher faults repaired. No OpenVDB.
#pragma once
#include <cstddef>

#include "zomefab/mesh.hpp"
#include "zomefab/pieces.hpp"

namespace zomefab::detail {

// Removes components of `m` whose volume is below `min_volume` (voxel-sized specks the mesher
// leaves where a piece's field grazes zero); returns how many, adding their volume to *dropped.
std::size_t drop_specks(TriangleMesh& m, double min_volume, double* dropped);

// CGAL's self-intersection repair on a piece's crossing triangles (a few sub-voxel pairs, at
// creases and where the snap met the mesher's merging): repair_crossings. Moves the repaired
// count from self_intersections to repaired_self_intersections.
void remove_crossings(CutPiece& piece);

// A piece the mesher left open, non-manifold or with slivers (where two sheets of the surface
// pass through one voxel): the mesh repair's small steps, else an alpha wrap at one voxel. Kept
// only if the result is one closed manifold with the piece's volume within 1 %; `piece.repair`
// says what was done, or "failed: ..." with the faults left.
void repair_piece(CutPiece& piece, double voxel_mm);

}  // namespace zomefab::detail
