// Plates and estimates (plate_checks.hpp). Each plate is read back with lib3mf, as a slicer
// would read it; an object is matched to its piece by name and by volume.
#include "validate/plate_checks.hpp"

#include <fmt/format.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "zomefab/mesh.hpp"
#include "zomefab/output_folder.hpp"
#include "zomefab/plates.hpp"

namespace zomefab {

namespace fs = std::filesystem;

namespace {

double volume_of(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6.0;
}

// A relative path inside the folder (no "..", not absolute).
bool inside_folder(const std::string& rel) {
  const fs::path p(rel);
  if (rel.empty() || p.is_absolute()) return false;
  return std::none_of(p.begin(), p.end(), [](const fs::path& part) { return part == ".."; });
}

}  // namespace

void check_plates(const fs::path& dir, const std::map<std::string, double>& stl_volumes, std::vector<std::string>& problems,
                  std::vector<std::string>& warnings) {
  std::error_code ec;
  if (!fs::exists(dir / "plates.json", ec)) {
    warnings.push_back("no plates.json: the pieces are not laid out on print plates (zomefab estimate DIR writes them)");
    return;
  }
  const auto pieces_text = read_text_file(dir / "pieces.json");
  const auto plates_text = read_text_file(dir / "plates.json");
  if (!pieces_text || !plates_text) return problems.push_back("plates.json or pieces.json cannot be read");
  const auto pieces = nlohmann::json::parse(*pieces_text, nullptr, false);
  const auto plates = nlohmann::json::parse(*plates_text, nullptr, false);
  if (pieces.is_discarded() || plates.is_discarded()) return problems.push_back("plates.json or pieces.json is not valid JSON");
  if (plates.value("format", std::string()) != "zomefab-plates") return problems.push_back("plates.json: \"format\" is not \"zomefab-plates\"");
  std::map<std::string, std::string> piece_files;  // name -> STL
  Eigen::Vector3d bed;
  try {
    for (const auto& p : pieces.at("pieces")) piece_files[p.at("name").get<std::string>()] = p.at("file").get<std::string>();
    const auto& b = pieces.at("printer").at("build_mm");
    bed = Eigen::Vector3d(b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>());
  } catch (const std::exception& e) {
    return problems.push_back(fmt::format("pieces.json is malformed: {}", e.what()));
  }
  std::map<std::string, int> seen;
  constexpr double kTol = 0.05;  // mm: float32 coordinates of a 3MF
  // One plate's findings, made on its own (lib3mf reads each plate into a model of its own).
  struct PlateFindings {
    std::vector<std::string> problems, held;
    std::optional<std::string> malformed;  // plates.json's entry could not be read: stop there
  };
  const auto check_plate = [&](const nlohmann::json& entry, std::size_t p, PlateFindings& out) {
    auto& problems = out.problems;
    const std::string file = entry.at("file").get<std::string>();
    if (!inside_folder(file)) return problems.push_back(fmt::format("plates.json: plate {} names a file outside the folder ({})", p + 1, file));
    const auto bytes = read_text_file(dir / file);
    if (!bytes) return problems.push_back(fmt::format("{}: {}", file, bytes.error().message));
    auto objects = read_3mf_objects(*bytes);
    if (!objects) return problems.push_back(fmt::format("{}: {}", file, objects.error().message));
    std::vector<std::string> listed;
    for (const auto& item : entry.at("pieces")) listed.push_back(item.at("name").get<std::string>());
    std::vector<std::string>& held = out.held;
    for (const auto& [name, mesh] : *objects) held.push_back(name);
    std::vector<std::string> a = listed, b = held;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b) problems.push_back(fmt::format("{} holds {} objects, not the {} pieces plates.json lists for it", file, held.size(), listed.size()));
    std::vector<Eigen::AlignedBox3d> boxes;
    for (const auto& [name, mesh] : *objects) {
      Eigen::AlignedBox3d box;
      for (const auto& v : mesh.vertices) box.extend(v);
      boxes.push_back(box);
      if (mesh.vertices.empty()) {
        problems.push_back(fmt::format("{}: {} is empty", file, name));
        continue;
      }
      if ((box.min().array() < -kTol).any() || box.max().x() > bed.x() + kTol || box.max().y() > bed.y() + kTol || box.max().z() > bed.z() + kTol)
        problems.push_back(fmt::format("{}: {} reaches off the {:.0f} x {:.0f} x {:.0f} mm build volume (its box {:.1f}..{:.1f}, {:.1f}..{:.1f}, {:.1f}..{:.1f} mm)",
                                       file, name, bed.x(), bed.y(), bed.z(), box.min().x(), box.max().x(), box.min().y(),
                                       box.max().y(), box.min().z(), box.max().z()));
      if (std::abs(box.min().z()) > kTol) problems.push_back(fmt::format("{}: {} does not stand on the bed (lowest point z = {:.2f} mm)", file, name, box.min().z()));
      const auto it = piece_files.find(name);
      if (it == piece_files.end()) {
        problems.push_back(fmt::format("{}: {} is not a piece of pieces.json", file, name));
        continue;
      }
      if (!inside_folder(it->second)) continue;  // the pieces' own check reports it
      std::optional<double> want;
      if (const auto v = stl_volumes.find(it->second); v != stl_volumes.end())
        want = v->second;
      else if (auto stl = read_mesh(dir / it->second))
        want = volume_of(*stl);
      if (want) {
        const double got = volume_of(mesh);
        if (std::abs(got - *want) > 1e-3 * std::abs(*want) + 1.0)
          problems.push_back(fmt::format("{}: {} is not the piece's solid ({:.0f} mm³, its STL {:.0f} mm³)", file, name, got, *want));
      }
    }
    for (std::size_t i = 0; i < boxes.size(); ++i)
      for (std::size_t j = i + 1; j < boxes.size(); ++j) {
        const auto& u = boxes[i];
        const auto& v = boxes[j];
        const bool apart = u.max().x() <= v.min().x() + kTol || v.max().x() <= u.min().x() + kTol || u.max().y() <= v.min().y() + kTol ||
                           v.max().y() <= u.min().y() + kTol;
        if (!apart) problems.push_back(fmt::format("{}: {} and {} overlap on the bed", file, (*objects)[i].first, (*objects)[j].first));
      }
  };
  try {
    const auto& list = plates.at("plates");
    if (list.empty() && !piece_files.empty()) problems.push_back("plates.json lists no plates");
    if (!list.is_array()) throw std::runtime_error("\"plates\" is not a list");
    // lib3mf's reading was 9 s on one core at 1 m (36 plates): one task per plate.
    std::vector<PlateFindings> found(list.size());
    tbb::parallel_for(std::size_t{0}, list.size(), [&](std::size_t p) {
      try {
        check_plate(list[p], p, found[p]);
      } catch (const std::exception& e) {
        found[p].malformed = e.what();
      }
    });
    for (const PlateFindings& f : found) {
      problems.insert(problems.end(), f.problems.begin(), f.problems.end());
      if (f.malformed) return problems.push_back(fmt::format("plates.json is malformed: {}", *f.malformed));
      for (const std::string& name : f.held) ++seen[name];
    }
  } catch (const std::exception& e) {
    return problems.push_back(fmt::format("plates.json is malformed: {}", e.what()));
  }
  for (const auto& [name, file] : piece_files) {
    const int n = seen.count(name) ? seen[name] : 0;
    if (n != 1) problems.push_back(fmt::format("{} is on {} plates, not exactly one", name, n));
  }

  // The estimates, when written: the three ways of printing, each with its figures.
  if (fs::exists(dir / "estimates.json", ec)) {
    const auto text = read_text_file(dir / "estimates.json");
    const auto e = text ? nlohmann::json::parse(*text, nullptr, false) : nlohmann::json();
    if (!text || e.is_discarded() || e.value("format", std::string()) != "zomefab-estimates") {
      problems.push_back("estimates.json is not a zomefab-estimates file");
      return;
    }
    for (const char* key : {"zomefab", "solid", "infill20"})
      for (const char* figure : {"filament_g", "hours"})
        if (!e.contains(key) || !e[key].contains(figure) || !e[key][figure].is_number() || e[key][figure].get<double>() < 0)
          problems.push_back(fmt::format("estimates.json: \"{}\" has no \"{}\"", key, figure));
    if (e.contains("zomefab") && e["zomefab"].contains("pieces") && e["zomefab"]["pieces"].size() != piece_files.size())
      problems.push_back(fmt::format("estimates.json lists {} pieces, pieces.json {}", e["zomefab"]["pieces"].size(), piece_files.size()));
    if (!e.value("complete", false))
      warnings.push_back(fmt::format("estimates.json is incomplete: {} slices failed", e.contains("errors") ? e["errors"].size() : 0));
  }
}

}  // namespace zomefab
