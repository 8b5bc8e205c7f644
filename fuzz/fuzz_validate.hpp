// The validate targets: `zomefab validate` (validate_folder) on a small fixed output folder of a
// B0 cube frame in a 200 mm box model, with two 20 mm box pieces, where one file is the fuzz
// input: pieces.json (fuzz_pieces_json) or assembly.json (fuzz_assembly_json, beside a fixed
// pieces.json). The folder is written once per process from the library's own writers.
#pragma once
#include <filesystem>
#include <string>

#include "../tests/shapes.hpp"
#include "fuzz_util.hpp"
#include "zomefab/io.hpp"
#include "zomefab/validate.hpp"

namespace zomefab::fuzz {

// pieces.json for the fixture's two pieces (identity orientations, volumes of the 20 mm boxes).
inline const char* fixture_pieces_json() {
  return R"({"format": "zomefab-pieces", "version": 1,
 "printer": {"name": "ultimaker3", "build_mm": [215, 215, 200]},
 "summary": {"pieces": 2, "shell_volume_mm3": 16000.0, "kerf_volume_mm3": 0.0, "pegs": 1},
 "pieces": [
  {"name": "piece_01", "file": "pieces/piece_01.stl", "volume_mm3": 8000.0,
   "orientation": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation_mm": [-40, -40, -40]}},
  {"name": "piece_02", "file": "pieces/piece_02.stl", "volume_mm3": 8000.0,
   "orientation": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation_mm": [-140, -40, -40]}}]})";
}

inline std::filesystem::path validate_fixture(bool with_pieces_json) {
  const std::filesystem::path dir = scratch_dir() / (with_pieces_json ? "folder-with-pieces" : "folder");
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return dir;
  std::filesystem::create_directories(dir / "pieces");
  const Frame f = test::make_cube_frame("B0", Eigen::Vector3d(60, 60, 60));
  write_file(dir / "frame.json", frame_to_json(f).dump(1));
  write_file(dir / "model.stl", stl_binary(test::make_cube(200)));
  write_file(dir / "frame.vZome", vzome_document(f));
  write_file(dir / "frame.vef", vef_document(f));
  const Bom bom = compute_bom(f);
  write_file(dir / "bom.csv", bom_csv(bom));
  write_file(dir / "bom.json", bom_json(bom).dump(1));
  write_file(dir / "preview.ply", preview_ply(f));
  write_file(dir / "report.json", std::string("{}"));
  // In print orientation (on the bed); pieces.json's translations put them back at x = 40 and 140.
  write_file(dir / "pieces" / "piece_01.stl", stl_binary(test::make_cube(20)));
  write_file(dir / "pieces" / "piece_02.stl", stl_binary(test::make_cube(20)));
  if (with_pieces_json) write_file(dir / "pieces.json", std::string(fixture_pieces_json()));
  return dir;
}

}  // namespace zomefab::fuzz
