// PrusaSlicer's bundled vendor profiles as the base of a slicer configuration. A vendor bundle
// (/usr/share/PrusaSlicer/profiles/Creality.ini, ...) holds presets in sections
// "[printer:NAME]", "[print:NAME]", "[filament:NAME]", each inheriting from others
// ("inherits = *common*; *0.4nozzle*"); PrusaSlicer resolves them when it loads the bundle in its
// GUI, its command line cannot name them. Resolved here the way PresetBundle::load_configbundle
// does: the parents applied in the order listed (each resolved first), then the section's own keys.
#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "zomefab/slicer.hpp"

namespace zomefab {

namespace {

struct VendorChoice {
  const char* printer;  // our name
  const char* bundle;   // file in the profiles folder
  const char* printer_preset;
  const char* print_preset;
  const char* filament_preset;
};

// The stock printers whose PrusaSlicer 2.5 bundles have a profile. Debian 12's PrusaSlicer (2.5)
// has no MK4 (it came with 2.6); the Ultimaker 3 and the Bambu X1 have none in any version, so
// those use the configuration written by the project.
constexpr VendorChoice kVendorChoices[] = {
    {"ender3", "Creality.ini", "Creality Ender-3 (0.4 mm nozzle)", "0.20 mm NORMAL (0.4 mm nozzle) @CREALITY", "Generic PLA @CREALITY"},
    {"prusa-mk3s", "PrusaResearch.ini", "Original Prusa i3 MK3S & MK3S+", "0.20mm QUALITY @MK3", "Generic PLA"},
};

std::string trimmed(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Keys that say how presets relate, not how to print: PrusaSlicer's --load warns about them.
bool is_bundle_key(const std::string& key) {
  static const std::set<std::string> keys = {"inherits", "renamed_from", "alias", "compatible_printers", "compatible_printers_condition",
                                             "compatible_prints", "compatible_prints_condition", "default_print_profile",
                                             "default_filament_profile", "default_materials", "thumbnails"};
  return keys.count(key) > 0;
}

}  // namespace

Result<VendorBundle> parse_vendor_bundle(std::istream& in) {
  VendorBundle bundle;
  std::string line, section;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trimmed(line);
    if (t.empty() || t[0] == '#' || t[0] == ';') continue;
    if (t.front() == '[') {
      if (t.back() != ']') return make_error(ErrorCode::kFormat, fmt::format("line {}: a section without its ']'", number));
      section = t.substr(1, t.size() - 2);
      bundle.sections[section];  // an empty section is still a preset
      continue;
    }
    const auto eq = t.find('=');
    if (eq == std::string::npos) return make_error(ErrorCode::kFormat, fmt::format("line {}: expected 'key = value'", number));
    if (section.empty()) continue;  // nothing outside a section is a setting
    bundle.sections[section].emplace_back(trimmed(t.substr(0, eq)), trimmed(t.substr(eq + 1)));
  }
  return bundle;
}

Result<std::map<std::string, std::string>> resolve_preset(const VendorBundle& bundle, const std::string& section) {
  std::map<std::string, std::string> out;
  std::vector<std::string> chain;  // sections being resolved: an inheritance loop is an error
  std::function<Status(const std::string&)> apply = [&](const std::string& name) -> Status {
    const auto it = bundle.sections.find(name);
    if (it == bundle.sections.end()) return make_error(ErrorCode::kIo, fmt::format("no preset [{}]", name));
    if (std::find(chain.begin(), chain.end(), name) != chain.end()) return make_error(ErrorCode::kFormat, fmt::format("[{}] inherits from itself", name));
    chain.push_back(name);
    const std::string kind = name.substr(0, name.find(':') + 1);  // "print:"
    for (const auto& [key, value] : it->second) {
      if (key != "inherits") continue;
      std::stringstream parents(value);
      std::string parent;
      while (std::getline(parents, parent, ';')) {
        parent = trimmed(parent);
        if (parent.size() >= 2 && parent.front() == '"' && parent.back() == '"') parent = parent.substr(1, parent.size() - 2);
        if (parent.empty()) continue;
        if (Status s = apply(kind + parent); !s) return s;
      }
    }
    for (const auto& [key, value] : it->second)
      if (!is_bundle_key(key)) out[key] = value;
    chain.pop_back();
    return {};
  };
  if (Status s = apply(section); !s) return s.error();
  return out;
}

std::filesystem::path vendor_profiles_dir(const std::filesystem::path& slicer) {
  std::error_code ec;
  // /usr/bin/prusa-slicer -> /usr/share/PrusaSlicer/profiles (a build installed under a prefix alike).
  if (!slicer.empty()) {
    const auto real = std::filesystem::canonical(slicer, ec);
    if (!ec) {
      const auto dir = real.parent_path().parent_path() / "share" / "PrusaSlicer" / "profiles";
      if (std::filesystem::is_directory(dir, ec)) return dir;
    }
  }
  const std::filesystem::path system = "/usr/share/PrusaSlicer/profiles";
  return std::filesystem::is_directory(system, ec) ? system : std::filesystem::path{};
}

Result<SlicerProfile> vendor_profile(const Printer& printer, const std::filesystem::path& profiles_dir) {
  for (const VendorChoice& c : kVendorChoices) {
    if (printer.name != c.printer) continue;
    const auto path = profiles_dir / c.bundle;
    std::ifstream in(path);
    if (!in) return make_error(ErrorCode::kIo, fmt::format("no PrusaSlicer vendor bundle {}", path.string()));
    auto bundle = parse_vendor_bundle(in);
    if (!bundle) return make_error(bundle.error().code, fmt::format("{}: {}", path.string(), bundle.error().message));
    SlicerProfile profile;
    profile.name = fmt::format("{} / {} / {} ({})", c.printer_preset, c.print_preset, c.filament_preset, c.bundle);
    for (const auto& [kind, name] : {std::pair{"printer:", c.printer_preset}, std::pair{"print:", c.print_preset}, std::pair{"filament:", c.filament_preset}}) {
      auto keys = resolve_preset(*bundle, std::string(kind) + name);
      if (!keys) return make_error(keys.error().code, fmt::format("{}: {}", path.string(), keys.error().message));
      for (auto& [k, v] : *keys) profile.keys[k] = std::move(v);
    }
    return profile;
  }
  return make_error(ErrorCode::kIo, fmt::format("PrusaSlicer bundles no profile for {}", printer.name));
}

}  // namespace zomefab
