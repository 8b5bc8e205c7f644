// An independent check of a frame and of an output folder. It shares only the kernel's facts
// (holes, parts) with the code that builds frames: collisions are tested pair by pair, not
// through the spatial index, and every file is read back from disk.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh_parts.hpp"
#include "zomefab/progress.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct ValidationReport {
  std::vector<std::string> problems;  // one line each; empty means valid
  // What the folder declares it could not do (assembly.json: pieces without a place in the order
  // or without pegs, with the reason): valid, but the user must know.
  std::vector<std::string> warnings;
  int balls = 0, struts = 0;
  int checked_pairs = 0;  // part pairs tested for collision
  // Printed pieces (when the folder has pieces.json).
  int pieces = 0;
  int checked_piece_pairs = 0;   // piece pairs whose boxes overlap, tested solid against solid
  int checked_frame_parts = 0;   // (piece, ball or strut) pairs whose boxes overlap, tested
  int pegs = 0;                  // pegs listed in assembly.json
  int checked_sweeps = 0;        // (piece, frame or earlier piece) pairs swept in the order's replay
  double pieces_seconds = 0;     // time the pieces' checks took
  bool ok() const { return problems.empty(); }
};

struct FrameChecks {
  bool free_region = true;  // needs a surface
  bool connected = true;
  // The model's separate parts: each may hold one connected piece of the frame (no strut can
  // cross the outside between two). nullptr: the frame must be one connected piece.
  const PartLocator* parts = nullptr;
  int max_listed = 50;      // problems listed per kind before "... and N more"
};

// Parts are real, in the holes their vectors say, no hole used twice, no duplicate balls,
// no collisions, inside the free region (if `surface` is given), one connected frame (or one per
// separate part of the model, given `checks.parts`).
ValidationReport validate_frame(const Frame& frame, const SurfaceDistance* surface, const FrameChecks& checks = {});

// Reads DIR/frame.json, model.stl, frame.vZome, frame.vef, bom.csv, bom.json and checks the
// frame as above plus: the vZome and VEF files hold the same balls and struts, the parts list
// equals the frame. When DIR has pieces.json (docs/outputs.md, "Pieces"), also every piece: its
// STL exists, reads, is one closed, manifold, outward solid of the listed volume (0.5 %) inside
// the printer's build volume; the volumes add up to the shell's (1 %); no two pieces overlap as
// assembled, and no piece comes nearer a ball centre than the ball radius or a strut axis than
// the strut radius (a ball a peg of the piece plugs into excepted, and its struts within 15 mm
// of it). When pieces.json lists pegs, assembly.json too (docs/outputs.md): pegs in free holes of
// their colour, used once, parallel per piece, each nub inside its hole's outline with the
// clearance and to its depth (points tested in the piece's mesh), and the order replayed by
// sweeping every piece in against the frame and the pieces before it; what assembly.json declares
// it could not do goes to `warnings`. An unreadable folder is an error; a readable but wrong one
// is a report. `progress` is told the pieces' checks as they go ("validating: pieces", "...: piece
// pairs", "...: pieces against the frame"), from worker threads.
Result<ValidationReport> validate_folder(const std::filesystem::path& dir, const ProgressFn& progress = {});

}  // namespace zomefab
