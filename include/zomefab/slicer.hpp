// Print estimates from a real slicer (PrusaSlicer, run headless as a separate program): the
// settings a print is sliced with, the PrusaSlicer configuration they become, and the figures
// read back from the G-code it writes. src/fab/slicer.cpp.
#pragma once
#include <filesystem>
#include <istream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "zomefab/printer.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

// What a print is sliced with. The same settings go to ZomeFab's pieces and to the baselines
// (which differ only in infill), so that the savings compare like with like.
struct PrintSettings {
  double layer_mm = 0.2;
  double infill = 0.20;                // 0..1, the pieces' sparse infill
  bool supports = true;                // support material where the slicer finds overhangs
  std::string support_style = "snug";  // PrusaSlicer's support_material_style: snug or grid (its default)
  int perimeters = 2;
  int top_layers = 4, bottom_layers = 3;
  double nozzle_mm = 0.4;
  double filament_diameter_mm = 0;     // 0: the printer's (Ultimaker 3 2.85 mm, others 1.75 mm)
  double filament_density = 1.24;      // g/cm³ (PLA)
  double filament_price_per_kg = 25;   // USD; slicers.md: retail PLA is 20-25 USD per kg
};

// The filament diameter the settings give on `printer`.
double filament_diameter(const PrintSettings& settings, const Printer& printer);

// The configuration a printer's prints start from: PrusaSlicer's vendor profile for it (printer,
// print and filament presets resolved into keys) where its bundles have one, else empty (the
// project's own: speeds and limits of a stock i3 MK3S).
struct SlicerProfile {
  std::string name;                         // "Creality Ender-3 (0.4 mm nozzle) / ... (Creality.ini)"; empty: ours
  std::map<std::string, std::string> keys;  // PrusaSlicer configuration keys
  bool vendor() const { return !keys.empty(); }
};

// A PrusaSlicer configuration (.ini, `--load`) for `printer` with `settings` at `infill` (0..1).
// Always set from the settings: bed shape and height, nozzle, filament, layers, perimeters,
// infill (rectilinear), supports (automatic detection), no skirt, relative E distances
// (read_gcode_figures counts extrusion per move). The rest (speeds, accelerations, retraction,
// G-code) from `profile` when it is a vendor's, else the project's stock-machine figures.
std::string slicer_config(const Printer& printer, const PrintSettings& settings, double infill, const SlicerProfile& profile = {});

// The settings as they are reported (estimates.json "settings"), with the profile's name.
nlohmann::json print_settings_json(const PrintSettings& settings, const Printer& printer, const SlicerProfile& profile = {});

// A PrusaSlicer vendor bundle (profiles/Creality.ini): its sections ("printer:Creality Ender-3
// (0.4 mm nozzle)", "print:*common*", ...) with their keys in file order. src/fab/vendor_profile.cpp.
struct VendorBundle {
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> sections;
};
Result<VendorBundle> parse_vendor_bundle(std::istream& in);

// A preset's keys with its inheritance resolved as PrusaSlicer does: each parent of "inherits =
// a; b" (same kind, resolved first) in order, later ones overriding, then its own keys. Keys that
// only relate presets (inherits, compatible_*, renamed_from, ...) are left out. An error for a
// missing preset or a loop.
Result<std::map<std::string, std::string>> resolve_preset(const VendorBundle& bundle, const std::string& section);

// Where `slicer`'s vendor bundles are (<prefix>/share/PrusaSlicer/profiles, else
// /usr/share/PrusaSlicer/profiles); empty when neither exists.
std::filesystem::path vendor_profiles_dir(const std::filesystem::path& slicer);

// `printer`'s vendor profile from the bundles in `profiles_dir`: ender3 (Creality Ender-3,
// 0.20 mm NORMAL, Generic PLA) and prusa-mk3s (Original Prusa i3 MK3S, 0.20mm QUALITY, Generic
// PLA). An error for a printer PrusaSlicer 2.5 has none for (ultimaker3, prusa-mk4, bambu-x1,
// files) or when the bundle is missing.
Result<SlicerProfile> vendor_profile(const Printer& printer, const std::filesystem::path& profiles_dir);

// What one slice costs, read from the G-code.
struct SliceFigures {
  double filament_g = 0;
  double filament_mm = 0;
  double support_g = 0;     // extruded as support material or support interface
  double hours = 0;         // the slicer's estimate (normal mode)
};

// Figures from PrusaSlicer's G-code: "; filament used [g]", "; filament used [mm]" and
// "; estimated printing time (normal mode) = 1d 2h 3m 4s" from the footer; support grams by
// summing the positive E of extruding moves (G1 with X or Y) under ";TYPE:Support material"
// and ";TYPE:Support material interface" (relative E), times the filament's section and density.
// An error when a footer figure is missing.
Result<SliceFigures> read_gcode_figures(std::string_view gcode, double filament_diameter_mm, double density);

// "8d 20h 14m 14s" -> hours; -1 when it is not such a duration.
double parse_slicer_duration(std::string_view text);

struct SlicerRun {
  std::filesystem::path executable = "prusa-slicer";
};

// The slicer's path if it can be run (found on PATH or at the path given), else an error that
// says how to get it.
Result<std::filesystem::path> find_slicer(const SlicerRun& slicer);

// Slices `model` (STL or 3MF) with the configuration file `config` into `gcode` and reads its
// figures; the G-code is deleted afterwards unless `keep_gcode`. The slicer's output goes to
// `gcode` + ".log". Errors carry the slicer's first error line. An empty `config`: the settings
// inside the model (a plate's 3MF). `as_placed`: the objects stay where the file puts them
// (--dont-arrange; PrusaSlicer's command line otherwise arranges them anew).
// PrusaSlicer's figures repeat from run to run only to about 0.2 % (its slicing is
// multi-threaded; measured: support grams in the 5th digit, a piece's 2.050 h against 2.046 h,
// also with the slicer pinned to one CPU).
Result<SliceFigures> slice_file(const std::filesystem::path& slicer, const std::filesystem::path& model,
                                const std::filesystem::path& config, const std::filesystem::path& gcode,
                                double filament_diameter_mm, double density, bool as_placed = false, bool keep_gcode = false);

// Runs `slicer` with `args`; stdout and stderr into `log`. The exit status (-1: could not start).
int run_slicer(const std::filesystem::path& slicer, const std::vector<std::string>& args, const std::filesystem::path& log);

}  // namespace zomefab
