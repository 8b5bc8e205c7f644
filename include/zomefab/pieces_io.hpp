// The files the printed pieces go into (docs/outputs.md, "Pieces"): one binary STL per piece in
// its print orientation, pieces.json describing every piece and how it sits in the model and on
// the printer, and a 3MF of all pieces as assembled for viewing. Writers are pure functions that
// return bytes; the caller writes them through StagedOutput (io.hpp).
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zomefab/connect.hpp"
#include "zomefab/coverage.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/printer.hpp"

namespace zomefab {

struct PrintedPiece {
  std::string name;  // "piece_01", ... (two digits, three if there are more than 99 pieces)
  int label = -1;    // the partition label the piece was cut for
  // The partition's landing for its label (the hole whose axis its patch grew around): ball,
  // hole, landing point and normal on the outer surface, reach. Its pegs: `connectors`.
  PegLanding landing{-1, -1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0};
  TriangleMesh assembled;   // closed, outward, model millimetres, as assembled
  PrintOrientation print;   // assembled -> printer frame (printer.hpp)
  // What its STL holds: `assembled` in the print orientation with float32 corners, crossings
  // the rounding made removed. Empty: the STL is transformed(assembled, print).
  TriangleMesh printed;
  double volume_mm3 = 0;    // 0: computed from `assembled`
  double outer_area_mm2 = 0;  // of the model surface the piece carries
  PieceConnectors connectors;  // its direction and pegs (fused into `assembled`)
  // The pieces whose patches share a seam with its own (by partition label): what a piece
  // without pegs is glued to. Empty: a separate part of the model, whole in this piece.
  std::vector<std::string> neighbours;
  double pegs_volume_mm3 = 0;  // what the pegs add to the cut solid's volume
  // Angle between the pegs' tips and the printer's +z (0: standing up), degrees; -1 without pegs.
  double peg_angle_deg = -1;
  // Support area the pegs (and the engraved number) add in the print orientation: the printed
  // piece's support_area less the bare cut piece's, turned the same way.
  double pegs_support_area_mm2 = 0;
};

struct PiecesSummary {
  Printer printer;
  double thickness_mm = 0, kerf_mm = 0, voxel_mm = 0;
  double model_volume_mm3 = 0, shell_volume_mm3 = 0, outer_hausdorff_mm = 0;
  // The kerf's share of the shell, removed on purpose: kerf × thickness × seam length.
  double kerf_volume_mm3 = 0;
  double pegs_volume_mm3 = 0;  // all pieces' pegs: the pieces hold the shell's volume plus this
};

// "piece_01" for index 0 of `count` pieces ("piece_001" when count > 99).
std::string piece_name(int index, int count);
// "pieces/<name>.stl": where pieces_json says the STL of a piece is, relative to the folder.
std::string piece_file(const PrintedPiece& piece);

// Binary STL (io.hpp stl_binary, real normals) of the piece in its print orientation.
std::string piece_stl(const PrintedPiece& piece);

// pieces.json: format, printer, summary, and per piece: name, file, label, ball, hole, landing
// point / normal / reach, volume, outer area, surface area, triangles, bounding box (assembled,
// mm), extent in the printer frame, orientation (rotation 3x3 row-major + translation,
// assembled -> printer frame), support area, fits. Every field is in docs/outputs.md.
nlohmann::json pieces_json(const std::vector<PrintedPiece>& pieces, const PiecesSummary& summary);

// A 3MF written by lib3mf (three_mf.cpp: [Content_Types].xml, _rels/.rels, 3D/3dmodel.model,
// unit millimeter) with every piece as its own object with its own colour, placed as assembled
// (for viewing). The UUIDs are numbered, so the same pieces give the same bytes. Empty only when
// lib3mf fails.
std::string assembled_3mf(const std::vector<PrintedPiece>& pieces);

}  // namespace zomefab
