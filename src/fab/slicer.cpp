// PrusaSlicer as the estimator: the configuration written for it, running it, and reading its
// G-code. PrusaSlicer's estimates are what users already trust (slicers.md); it runs as its own
// process, so a crash or a refusal of one model is an error for that model, not for the build.
#include "zomefab/slicer.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

extern char** environ;

namespace zomefab {

double filament_diameter(const PrintSettings& settings, const Printer& printer) {
  if (settings.filament_diameter_mm > 0) return settings.filament_diameter_mm;
  // The Ultimaker 3 feeds 2.85 mm filament; the other known printers 1.75 mm.
  return printer.name == "ultimaker3" ? 2.85 : 1.75;
}

std::string slicer_config(const Printer& printer, const PrintSettings& s, double infill, const SlicerProfile& profile) {
  const double x = printer.build_mm.x(), y = printer.build_mm.y(), z = printer.build_mm.z();
  std::map<std::string, std::string> cfg = profile.keys;
  const auto set = [&cfg](const std::string& key, const std::string& value) { cfg[key] = value; };
  if (!profile.vendor()) {
    set("gcode_flavor", "marlin2");
    // Speeds (mm/s) and machine limits of a stock consumer printer (PrusaSlicer's 0.20 mm
    // QUALITY profile for the i3 MK3S): the estimate counts accelerations, not only feed rates.
    for (const auto& [key, value] : std::initializer_list<std::pair<const char*, const char*>>{
             {"perimeter_speed", "45"}, {"small_perimeter_speed", "25"}, {"external_perimeter_speed", "25"}, {"infill_speed", "80"},
             {"solid_infill_speed", "80"}, {"top_solid_infill_speed", "40"}, {"support_material_speed", "50"},
             {"support_material_interface_speed", "100%"}, {"bridge_speed", "30"}, {"gap_fill_speed", "40"}, {"travel_speed", "180"},
             {"first_layer_speed", "20"}, {"machine_limits_usage", "time_estimate_only"},
             {"machine_max_acceleration_extruding", "1250,1250"}, {"machine_max_acceleration_retracting", "1250,1250"},
             {"machine_max_acceleration_travel", "1250,1250"}, {"machine_max_acceleration_x", "1000,960"},
             {"machine_max_acceleration_y", "1000,960"}, {"machine_max_acceleration_z", "200,200"}, {"machine_max_feedrate_x", "200,100"},
             {"machine_max_feedrate_y", "200,100"}, {"machine_max_feedrate_z", "12,12"}, {"machine_max_jerk_x", "8,8"},
             {"machine_max_jerk_y", "8,8"}, {"machine_max_jerk_z", "0.4,0.4"}})
      set(key, value);
  }
  // What the settings say, over any profile: the pieces and the baselines differ in nothing else.
  set("bed_shape", fmt::format("0x0,{}x0,{}x{},0x{}", x, x, y, y));
  set("max_print_height", fmt::format("{}", z));
  set("nozzle_diameter", fmt::format("{}", s.nozzle_mm));
  set("filament_diameter", fmt::format("{}", filament_diameter(s, printer)));
  set("filament_density", fmt::format("{}", s.filament_density));
  set("filament_cost", fmt::format("{}", s.filament_price_per_kg));
  set("layer_height", fmt::format("{}", s.layer_mm));
  set("first_layer_height", fmt::format("{}", s.layer_mm));
  set("perimeters", fmt::format("{}", s.perimeters));
  set("top_solid_layers", fmt::format("{}", s.top_layers));
  set("bottom_solid_layers", fmt::format("{}", s.bottom_layers));
  set("fill_density", fmt::format("{}%", std::lround(infill * 100)));
  // Rectilinear works at every density (PrusaSlicer's default pattern refuses 100 %), so the
  // solid baseline and the sparse prints use the same pattern.
  set("fill_pattern", "rectilinear");
  // No skirt: it runs 6 mm around everything on the bed, off the edge of a full plate.
  set("skirts", "0");
  set("support_material", s.supports ? "1" : "0");
  set("support_material_auto", "1");
  // 0: PrusaSlicer's own overhang detection (its default, and what its MK3S print profiles
  // use). On the bundled model's pieces it gave 7 % less support and time than a fixed 45°
  // (results.md), and the baselines are sliced with it too.
  set("support_material_threshold", "0");
  set("support_material_style", s.support_style);
  if (!profile.vendor()) set("support_material_contact_distance", "0.2");
  // Relative E: read_gcode_figures sums each move's extrusion. PrusaSlicer then demands a
  // "G92 E0" at every layer change (both vendor profiles used have it already).
  const auto get = [&cfg](const std::string& key) {
    const auto it = cfg.find(key);
    return it == cfg.end() ? std::string() : it->second;
  };
  if (get("use_relative_e_distances") != "1") {
    set("use_relative_e_distances", "1");
    if (get("layer_gcode").find("G92 E0") == std::string::npos && get("before_layer_gcode").find("G92 E0") == std::string::npos)
      set("layer_gcode", get("layer_gcode").empty() ? "G92 E0" : get("layer_gcode") + "\\nG92 E0");
  }
  std::string ini = fmt::format("# ZomeFab: {} ({} x {} x {} mm), for PrusaSlicer --load; base: {}\n", printer.name, x, y, z,
                                profile.vendor() ? profile.name : std::string("ZomeFab's stock-printer settings"));
  for (const auto& [key, value] : cfg) ini += fmt::format("{} = {}\n", key, value);
  return ini;
}

nlohmann::json print_settings_json(const PrintSettings& s, const Printer& printer, const SlicerProfile& profile) {
  return {{"slicer", "PrusaSlicer"},
          {"profile", profile.vendor() ? profile.name : "zomefab"},
          {"printer", printer.name},
          {"layer_mm", s.layer_mm},
          {"infill", s.infill},
          {"supports", s.supports},
          {"support_style", s.support_style},
          {"perimeters", s.perimeters},
          {"top_layers", s.top_layers},
          {"bottom_layers", s.bottom_layers},
          {"nozzle_mm", s.nozzle_mm},
          {"filament_diameter_mm", filament_diameter(s, printer)},
          {"filament_density_g_cm3", s.filament_density},
          {"filament_price_per_kg", s.filament_price_per_kg}};
}

double parse_slicer_duration(std::string_view text) {
  double hours = 0;
  bool any = false;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    if (i == text.size()) break;
    std::size_t j = i;
    while (j < text.size() && text[j] >= '0' && text[j] <= '9') ++j;
    if (j == i || j == text.size()) return -1;
    long n = 0;
    std::from_chars(text.data() + i, text.data() + j, n);
    switch (text[j]) {
      case 'd': hours += 24.0 * n; break;
      case 'h': hours += n; break;
      case 'm': hours += n / 60.0; break;
      case 's': hours += n / 3600.0; break;
      default: return -1;
    }
    any = true;
    i = j + 1;
  }
  return any ? hours : -1;
}

namespace {

// The value after "= " on a footer line starting with `key`, or empty.
std::string_view footer_value(std::string_view line, std::string_view key) {
  if (line.substr(0, key.size()) != key) return {};
  const auto eq = line.find("= ", key.size());
  return eq == std::string_view::npos ? std::string_view{} : line.substr(eq + 2);
}

bool to_double(std::string_view s, double& out) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

Result<SliceFigures> read_gcode_figures(std::string_view gcode, double filament_diameter_mm, double density) {
  SliceFigures f;
  bool have_g = false, have_mm = false, have_time = false, in_support = false;
  double support_mm = 0;
  std::size_t start = 0;
  while (start < gcode.size()) {
    std::size_t end = gcode.find('\n', start);
    if (end == std::string_view::npos) end = gcode.size();
    std::string_view line = gcode.substr(start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    if (line[0] == ';') {
      if (line.substr(0, 6) == ";TYPE:") {
        const auto role = line.substr(6);
        in_support = role.substr(0, 16) == "Support material";
      } else if (auto v = footer_value(line, "; filament used [g]"); !v.empty()) {
        have_g = to_double(v, f.filament_g);
      } else if (auto w = footer_value(line, "; filament used [mm]"); !w.empty()) {
        have_mm = to_double(w, f.filament_mm);
      } else if (auto t = footer_value(line, "; estimated printing time (normal mode)"); !t.empty()) {
        f.hours = parse_slicer_duration(t);
        have_time = f.hours >= 0;
      }
      continue;
    }
    if (!in_support || line.size() < 3 || line[0] != 'G' || line[1] != '1' || line[2] != ' ') continue;
    // An extruding move: G1 with X or Y and a positive E (relative distances).
    const auto comment = line.find(';');
    const std::string_view code = line.substr(0, comment);
    if (code.find('X') == std::string_view::npos && code.find('Y') == std::string_view::npos) continue;
    const auto e = code.find(" E");
    if (e == std::string_view::npos) continue;
    std::size_t k = e + 2;
    std::size_t stop = code.find(' ', k);
    double amount = 0;
    if (to_double(code.substr(k, stop == std::string_view::npos ? std::string_view::npos : stop - k), amount) && amount > 0)
      support_mm += amount;
  }
  if (!have_g || !have_mm || !have_time)
    return make_error(ErrorCode::kFormat, fmt::format("the G-code has no {} in its footer",
                                                      !have_g ? "\"filament used [g]\"" : !have_mm ? "\"filament used [mm]\"" : "\"estimated printing time\""));
  const double section_mm2 = std::numbers::pi * filament_diameter_mm * filament_diameter_mm / 4;
  f.support_g = support_mm * section_mm2 / 1000.0 * density;
  return f;
}

Result<std::filesystem::path> find_slicer(const SlicerRun& slicer) {
  const auto& exe = slicer.executable;
  const auto runnable = [](const std::filesystem::path& p) { return ::access(p.c_str(), X_OK) == 0 && !std::filesystem::is_directory(p); };
  if (exe.has_parent_path()) {
    if (runnable(exe)) return exe;
  } else if (const char* path = std::getenv("PATH")) {
    std::string_view rest(path);
    while (true) {
      const auto colon = rest.find(':');
      const std::filesystem::path dir(std::string(rest.substr(0, colon)));
      if (!dir.empty() && runnable(dir / exe)) return dir / exe;
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  return make_error(ErrorCode::kInvalidArgument,
                    fmt::format("PrusaSlicer ('{}') was not found: install it (Debian: apt-get install prusa-slicer, or bash "
                                "scripts/setup.sh) or give its path with --slicer; --no-estimate skips the print estimates",
                                exe.string()));
}

int run_slicer(const std::filesystem::path& slicer, const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv_s;
  argv_s.push_back(slicer.string());
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, slicer.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

namespace {

// The slicer's first line that says "error" (its own words), for the message.
std::string first_error_line(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("error") != std::string::npos || line.find("Error") != std::string::npos) {
      const auto tag = line.find("error:");
      return tag != std::string::npos ? line.substr(tag + 7) : line;
    }
    if (!line.empty()) last = line;
  }
  return last;
}

}  // namespace

Result<SliceFigures> slice_file(const std::filesystem::path& slicer, const std::filesystem::path& model,
                                const std::filesystem::path& config, const std::filesystem::path& gcode,
                                double filament_diameter_mm, double density, bool as_placed, bool keep_gcode) {
  const std::filesystem::path log = gcode.string() + ".log";
  std::error_code ec;
  std::filesystem::remove(gcode, ec);
  // Without a configuration file the slicer uses the one inside the model (a plate's 3MF).
  std::vector<std::string> args;
  if (!config.empty()) args = {"--load", config.string()};
  if (as_placed) args.push_back("--dont-arrange");
  for (const auto& a : {std::string("--export-gcode"), std::string("-o"), gcode.string(), model.string()}) args.push_back(a);
  const int rc = run_slicer(slicer, args, log);
  if (rc != 0 || !std::filesystem::exists(gcode)) {
    const std::string why = rc == -1 ? "could not be started" : fmt::format("failed (exit {}): {}", rc, first_error_line(log));
    return make_error(ErrorCode::kInternal, fmt::format("PrusaSlicer {} on {}", why, model.filename().string()));
  }
  std::ifstream in(gcode, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  in.close();
  if (!keep_gcode) std::filesystem::remove(gcode, ec);
  auto figures = read_gcode_figures(text.str(), filament_diameter_mm, density);
  if (!figures) return make_error(figures.error().code, fmt::format("{}: {}", model.filename().string(), figures.error().message));
  return figures;
}

}  // namespace zomefab
