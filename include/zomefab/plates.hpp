// Print plates: the pieces packed onto as few build plates as possible, each plate a 3MF that
// PrusaSlicer opens and prints as it is. src/fab/plates.cpp (packing), src/io/plate_3mf.cpp.
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/printer.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

// A piece on a plate: its footprint's lower corner at (x, y) on the bed, turned a quarter turn
// about the vertical first when `turned`.
struct PlateItem {
  int piece = -1;
  double x = 0, y = 0;
  bool turned = false;
};
struct Plate {
  std::vector<PlateItem> items;
};

// Rectangles `footprints` (x, y sizes of each piece standing as it prints) packed onto plates of
// the printer's bed, `spacing_mm` apart and `margin_mm` from the bed's edges: largest first,
// each into the first plate with room (MaxRects, best short side fit, a quarter turn allowed),
// a new plate when none has. A footprint larger than the bed gets a plate of its own at the
// margin. Deterministic.
std::vector<Plate> pack_plates(const std::vector<Eigen::Vector2d>& footprints, const Printer& printer, double spacing_mm = 6.0,
                               double margin_mm = 3.0);

// The mesh as `item` puts it on the bed: turned about +z if asked, then moved so its box's lower
// corner is at (x, y, 0).
TriangleMesh placed_on_plate(const TriangleMesh& printed, const PlateItem& item);

// "plates/plate_01.3mf" for index 0.
std::string plate_file(int index);

// One plate as a 3MF: each placed piece an object named as the piece, and PrusaSlicer's settings
// (`prusaslicer_config`: the `; key = value` lines of Metadata/Slic3r_PE.config) inside, so that
// PrusaSlicer slices it with them. `object_settings` (empty, or one list per placed piece):
// settings of that object alone over the plate's (PrusaSlicer's per-object settings, in
// Metadata/Slic3r_PE_model.config), e.g. supports for the one piece that cannot print without.
// Deterministic bytes.
using ObjectSettings = std::vector<std::pair<std::string, std::string>>;
Result<std::string> plate_3mf(const std::vector<std::pair<std::string, TriangleMesh>>& placed, const std::string& prusaslicer_config,
                              const std::vector<ObjectSettings>& object_settings = {});

// The objects of a 3MF (name and mesh, build transforms applied): what validate checks a plate by.
Result<std::vector<std::pair<std::string, TriangleMesh>>> read_3mf_objects(const std::string& bytes);

}  // namespace zomefab
