// The fabrication stage (fabrication.hpp): plates, then every slice the estimates need run as
// separate PrusaSlicer processes, `jobs` at a time, in a scratch folder that is removed after.
#include <fmt/format.h>
#include <stdlib.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "zomefab/fabrication.hpp"
#include "zomefab/io.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/output_folder.hpp"
#include "zomefab/report.hpp"
#include "zomefab/stl.hpp"

namespace zomefab {

namespace fs = std::filesystem;

namespace {

Result<nlohmann::json> read_json(const fs::path& path) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  auto j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return make_error(ErrorCode::kFormat, fmt::format("{} is not valid JSON", path.filename().string()));
  return j;
}

// A scratch folder, removed with everything in it when it goes out of scope.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "zomefab-slice-XXXXXX").string();
    if (mkdtemp(pattern.data())) path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

Status write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) return make_error(ErrorCode::kIo, fmt::format("cannot write {}", path.string()));
  return {};
}

// The `; key = value` lines PrusaSlicer reads from a 3MF's Metadata/Slic3r_PE.config.
std::string as_3mf_config(const std::string& ini) {
  std::istringstream in(ini);
  std::string line, out;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out += "; " + line + "\n";
  return out;
}

PrintTotals totals(const std::vector<SlicedFile>& files, double price_per_kg) {
  PrintTotals t;
  t.parts = static_cast<int>(files.size());
  for (const auto& f : files) {
    t.filament_g += f.figures.filament_g;
    t.support_g += f.figures.support_g;
    t.hours += f.figures.hours;
  }
  t.filament_usd = t.filament_g / 1000.0 * price_per_kg;
  return t;
}

nlohmann::json sliced_json(const SlicedFile& f) {
  nlohmann::json j = {{"name", f.name},
                      {"filament_g", f.figures.filament_g},
                      {"support_g", f.figures.support_g},
                      {"hours", f.figures.hours},
                      {"supports", f.supports}};
  if (f.volume_mm3 > 0) j["volume_mm3"] = f.volume_mm3;
  if (f.size_mm.maxCoeff() > 0) j["size_mm"] = {f.size_mm.x(), f.size_mm.y(), f.size_mm.z()};
  return j;
}

double volume_of(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6.0;
}

Eigen::Vector3d size_of(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  return m.vertices.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(b.sizes());
}

// The kinds of slice, for the time each takes (FabricationResult::slice_task_seconds).
enum SliceKind { kPieces, kSolid, kInfill20, kPlates };

// report.json with the stage's timings added as "fabrication" (estimates.json holds no timings,
// so that the same build gives the same bytes).
void add_timings(const fs::path& dir, FabricationResult& r, int jobs) {
  auto text = read_text_file(dir / "report.json");
  if (!text) return;
  auto j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return;
  j["fabrication"] = {{"plates", r.plates.size()},
                      {"estimated", r.estimated},
                      {"estimate_skipped", r.estimate_skipped},
                      {"slices", r.pieces.size() + r.solid_parts.size() + r.infill20_parts.size() + r.plate_slices.size()},
                      {"slicer_jobs", jobs},
                      {"timing_s", {{"slicing", r.slicing_seconds}, {"total", r.seconds}}},
                      // Each kind's slices' wall times added up (they run `slicer_jobs` at once).
                      {"slice_task_s",
                       {{"pieces", r.slice_task_seconds[kPieces]}, {"solid", r.slice_task_seconds[kSolid]},
                        {"infill20", r.slice_task_seconds[kInfill20]}, {"plates", r.slice_task_seconds[kPlates]}}}};
  r.files.emplace_back("report.json", j.dump(1));
}

}  // namespace

Result<FabricationResult> run_fabrication_job(const fs::path& dir, const FabricationOptions& options, const ProgressFn& progress,
                                              const std::function<void(std::string_view)>& stage) {
  const auto start = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& s) {
    if (stage) stage(s);
  };
  FabricationResult r;
  auto pieces_json = read_json(dir / "pieces.json");
  if (!pieces_json) return pieces_json.error();
  try {
    const auto& p = (*pieces_json)["printer"];
    r.printer.name = p.at("name").get<std::string>();
    const auto b = p.at("build_mm");
    r.printer.build_mm = Eigen::Vector3d(b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>());
  } catch (const std::exception&) {
    return make_error(ErrorCode::kFormat, "pieces.json has no printer with a name and build_mm");
  }

  // Plates: every piece as it prints (its STL), packed by its footprint.
  std::vector<TriangleMesh> printed;
  std::vector<Eigen::Vector2d> footprints;
  {
    // Read side by side (4 s on one core at 1 m), reported in the pieces' order.
    const auto& list = (*pieces_json)["pieces"];
    if (!list.is_array()) return make_error(ErrorCode::kFormat, "pieces.json has no list of pieces");
    std::vector<Result<TriangleMesh>> read(list.size(), make_error(ErrorCode::kIo, "not read"));
    tbb::parallel_for(std::size_t{0}, list.size(), [&](std::size_t i) { read[i] = read_mesh(dir / list[i].value("file", "")); });
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string name = list[i].value("name", ""), file = list[i].value("file", "");
      auto& mesh = read[i];
      if (!mesh) return make_error(mesh.error().code, fmt::format("{}: {}", file, mesh.error().message));
      const Eigen::Vector3d size = size_of(*mesh);
      footprints.emplace_back(size.x(), size.y());
      printed.push_back(std::move(*mesh));
      r.piece_names.push_back(name);
    }
  }
  r.plates = pack_plates(footprints, r.printer, options.plate_spacing_mm, options.plate_margin_mm);
  // Pieces against a lower bound: no piece's outer surface can be larger than half the surface
  // of the build volume (a surface inside a box, seen from one side), so the model's surface
  // needs at least its area over that many pieces. Plates likewise: the pieces' footprints over
  // the bed's area.
  double outer_area = 0, footprint_area = 0;
  for (const auto& piece : (*pieces_json)["pieces"]) outer_area += piece.value("outer_area_mm2", 0.0);
  for (const auto& f : footprints) footprint_area += f.prod();
  const Eigen::Vector3d& b = r.printer.build_mm;
  const int pieces_bound = std::max(1, static_cast<int>(std::ceil(outer_area / (b.x() * b.y() + b.x() * b.z() + b.y() * b.z()) - 1e-9)));
  const int plates_bound = std::max(1, static_cast<int>(std::ceil(footprint_area / (b.x() * b.y()) - 1e-9)));
  r.pieces_lower_bound = pieces_bound;
  r.plates_lower_bound = plates_bound;
  auto slicer = find_slicer(options.slicer);
  // The printer's PrusaSlicer vendor profile where the slicer's bundles have one (ender3,
  // prusa-mk3s), else the project's own settings.
  SlicerProfile profile;
  std::string profile_note;
  if (auto p = vendor_profile(r.printer, vendor_profiles_dir(slicer ? *slicer : fs::path{}))) {
    profile = std::move(*p);
    say("slicing with PrusaSlicer's profile " + profile.name);
  } else {
    profile_note = p.error().message;
  }
  const std::string pieces_ini = slicer_config(r.printer, options.settings, options.settings.infill, profile);

  ScratchDir scratch;
  if (scratch.path().empty()) return make_error(ErrorCode::kIo, "cannot make a scratch folder for the slicer");
  const fs::path work = scratch.path();
  // PrusaSlicer takes a 3MF's printer settings (the bed) only from a whole configuration: the
  // slicer at hand writes ours out whole (--save) for the plates. Without it, the plates carry
  // the keys set here and PrusaSlicer's defaults fill the rest when it opens them.
  std::string plate_config = as_3mf_config(pieces_ini);
  if (slicer) {
    if (Status s = write_file(work / "plate.ini", pieces_ini); !s) return s.error();
    const fs::path whole = work / "plate-whole.ini";
    if (run_slicer(*slicer, {"--load", (work / "plate.ini").string(), "--save", whole.string()}, work / "save.log") == 0)
      if (auto text = read_text_file(whole)) plate_config = as_3mf_config(*text);
  }
  nlohmann::json plates_json = {{"format", "zomefab-plates"},
                                {"version", 1},
                                {"printer", {{"name", r.printer.name}, {"build_mm", {r.printer.build_mm.x(), r.printer.build_mm.y(), r.printer.build_mm.z()}}}},
                                {"spacing_mm", options.plate_spacing_mm},
                                {"plates_lower_bound", plates_bound},
                                {"pieces", printed.size()},
                                {"pieces_lower_bound", pieces_bound},
                                {"outer_area_mm2", outer_area},
                                {"margin_mm", options.plate_margin_mm},
                                {"plates", nlohmann::json::array()}};
  std::vector<std::vector<std::pair<std::string, TriangleMesh>>> plate_pieces(r.plates.size());
  // Each plate's 3MF on its own (lib3mf, a model each; 6 s on one core at 1 m).
  std::vector<Result<std::string>> plate_bytes(r.plates.size(), make_error(ErrorCode::kInternal, "not written"));
  tbb::parallel_for(std::size_t{0}, r.plates.size(), [&](std::size_t p) {
    for (const PlateItem& item : r.plates[p].items) plate_pieces[p].emplace_back(r.piece_names[item.piece], placed_on_plate(printed[item.piece], item));
    plate_bytes[p] = plate_3mf(plate_pieces[p], plate_config);
  });
  for (std::size_t p = 0; p < r.plates.size(); ++p) {
    nlohmann::json items = nlohmann::json::array();
    for (const PlateItem& item : r.plates[p].items)
      items.push_back({{"name", r.piece_names[item.piece]}, {"x_mm", item.x}, {"y_mm", item.y}, {"turned", item.turned}});
    if (!plate_bytes[p]) return plate_bytes[p].error();
    r.files.emplace_back(plate_file(static_cast<int>(p)), std::move(*plate_bytes[p]));
    plates_json["plates"].push_back({{"file", plate_file(static_cast<int>(p))}, {"pieces", items}});
  }
  say(fmt::format("{} pieces on {} plates", printed.size(), r.plates.size()));

  if (!options.estimate || !slicer) {
    if (!slicer && options.estimate) r.estimate_skipped = slicer.error().message;
    r.files.emplace_back("plates.json", plates_json.dump(1) + "\n");
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    add_timings(dir, r, 0);
    return r;
  }

  // The baselines: the model as the user has it (model.stl, in millimetres), upright, cut by planes.
  auto build_report = read_json(dir / "report.json");
  if (!build_report) return build_report.error();
  Axis up = Axis::kY;
  if (auto a = parse_axis((*build_report)["scale"].value("up", "y"))) up = *a;
  auto model = read_mesh(dir / "model.stl");
  if (!model) return make_error(model.error().code, "model.stl: " + model.error().message);
  const TriangleMesh upright = stood_upright(*model, up);
  r.model_volume_mm3 = volume_of(upright);
  Eigen::AlignedBox3d box;
  for (const auto& v : upright.vertices) box.extend(v);
  r.grid = plane_cut_grid(box, r.printer);
  say(fmt::format("cutting the model into {} parts for the baselines ({} x {} x {})", r.grid.count(), r.grid.cells.x(), r.grid.cells.y(),
                  r.grid.cells.z()));
  auto parts = cut_by_planes(upright, r.grid);
  if (!parts) return make_error(ErrorCode::kInternal, "the baseline's plane cut failed: " + parts.error().message);

  const fs::path ini_pieces = work / "pieces.ini", ini_pieces_supported = work / "pieces-supports.ini";
  const fs::path ini_solid = work / "solid.ini", ini_infill20 = work / "infill20.ini";
  PrintSettings supported = options.settings;
  supported.supports = true;
  PrintSettings baseline = options.settings;
  baseline.supports = true;  // a baseline part always slices with supports (a user would turn them on)
  for (const auto& [path, text] : {std::pair{ini_pieces, pieces_ini},
                                   std::pair{ini_pieces_supported, slicer_config(r.printer, supported, options.settings.infill, profile)},
                                   std::pair{ini_solid, slicer_config(r.printer, baseline, 1.0, profile)},
                                   std::pair{ini_infill20, slicer_config(r.printer, baseline, 0.2, profile)}})
    if (Status s = write_file(path, text); !s) return s.error();

  struct Task {
    fs::path model, config;
    SlicedFile* out;
    bool as_placed = false;  // a plate: sliced where its pieces are (--dont-arrange)
    SliceKind kind = kPieces;
  };
  std::vector<Task> tasks;
  r.pieces.resize(printed.size());
  for (std::size_t i = 0; i < printed.size(); ++i) {
    r.pieces[i].name = r.piece_names[i];
    r.pieces[i].supports = options.settings.supports;
    r.pieces[i].size_mm = size_of(printed[i]);
  }
  r.solid_parts.resize(parts->size());
  r.infill20_parts.resize(parts->size());
  for (std::size_t i = 0; i < parts->size(); ++i) {
    const std::string name = fmt::format("part_{:02d}", i + 1);
    const fs::path stl = work / (name + ".stl");
    if (Status s = write_file(stl, stl_binary(rounded_for_stl((*parts)[i]))); !s) return s.error();
    for (auto* set : {&r.solid_parts, &r.infill20_parts}) {
      (*set)[i].name = name;
      (*set)[i].volume_mm3 = volume_of((*parts)[i]);
      (*set)[i].size_mm = size_of((*parts)[i]);
    }
  }
  r.plate_slices.resize(r.plates.size());
  for (std::size_t i = 0; i < printed.size(); ++i)
    tasks.push_back({dir / (*pieces_json)["pieces"][i].value("file", ""), ini_pieces, &r.pieces[i]});
  for (std::size_t i = 0; i < parts->size(); ++i) {
    tasks.push_back({work / (r.solid_parts[i].name + ".stl"), ini_solid, &r.solid_parts[i], false, kSolid});
    tasks.push_back({work / (r.infill20_parts[i].name + ".stl"), ini_infill20, &r.infill20_parts[i], false, kInfill20});
  }
  const std::size_t first_plate_task = tasks.size();
  for (std::size_t p = 0; p < r.plates.size(); ++p) {
    r.plate_slices[p].name = fmt::format("plate_{:02d}", p + 1);
    tasks.push_back({work / fmt::format("plate_{:02d}.3mf", p + 1), fs::path(), &r.plate_slices[p], true, kPlates});
  }

  const double diameter = filament_diameter(options.settings, r.printer), density = options.settings.filament_density;
  const int jobs = std::max(1, options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  say(fmt::format("slicing {} files with PrusaSlicer ({} at a time): {} pieces, {} baseline parts solid and at 20 % infill, {} plates",
                  tasks.size(), jobs, printed.size(), parts->size(), r.plates.size()));
  const auto slice_start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0}, done{0};
  std::size_t end = first_plate_task;
  std::mutex lock;
  std::vector<std::string> errors;
  const auto worker = [&]() {
    for (std::size_t t = next++; t < end; t = next++) {
      Task& task = tasks[t];
      const auto task_start = std::chrono::steady_clock::now();
      const fs::path gcode = work / fmt::format("task_{:04d}.gcode", t);
      auto figures = slice_file(*slicer, task.model, task.config, gcode, diameter, density, task.as_placed);
      // A piece sliced without supports that has no first layer on the bed is sliced with them.
      if (!figures && task.config == ini_pieces && !options.settings.supports) {
        task.out->supports = true;
        figures = slice_file(*slicer, task.model, ini_pieces_supported, gcode, diameter, density, false);
      }
      std::lock_guard<std::mutex> hold(lock);
      r.slice_task_seconds[task.kind] += std::chrono::duration<double>(std::chrono::steady_clock::now() - task_start).count();
      if (figures) task.out->figures = *figures;
      else errors.push_back(figures.error().message);
      report(progress, "slicing", static_cast<double>(++done) / static_cast<double>(tasks.size()));
    }
  };
  const auto run_pool = [&]() {
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  };
  run_pool();  // the pieces and the baselines
  // Then the plates, each as written with the settings inside it (no --load). A piece that
  // printed only with supports (settings without them, no first layer on the bed) gets them as
  // its own object's setting on its plate, or PrusaSlicer refuses the whole plate ("There is
  // an object with no extrusions in the first layer"; spot at 250 mm with --no-supports).
  for (std::size_t p = 0; p < r.plates.size(); ++p) {
    std::vector<ObjectSettings> object_settings(plate_pieces[p].size());
    bool any = false;
    for (std::size_t k = 0; k < r.plates[p].items.size(); ++k) {
      const std::size_t piece = r.plates[p].items[k].piece;
      if (r.pieces[piece].supports && !options.settings.supports) {
        object_settings[k] = {{"support_material", "1"}, {"support_material_auto", "1"}};
        plates_json["plates"][p]["pieces"][k]["supports"] = true;
        any = true;
      }
    }
    if (any) {
      auto bytes = plate_3mf(plate_pieces[p], plate_config, object_settings);
      if (!bytes) return bytes.error();
      r.files[p].second = std::move(*bytes);
    }
    r.plate_slices[p].supports = options.settings.supports || any;
    if (Status s = write_file(tasks[first_plate_task + p].model, r.files[p].second); !s) return s.error();
  }
  end = tasks.size();
  next = first_plate_task;
  run_pool();
  r.slicing_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - slice_start).count();
  std::sort(errors.begin(), errors.end());

  // Figures.
  std::map<std::string, int> counts;
  if (auto bom = read_json(dir / "bom.json"))
    for (const auto& line : (*bom)["parts"]) counts[line.value("part", "")] += line.value("count", 0);
  const double price = options.settings.filament_price_per_kg;
  const ZomeCost zome = zome_cost(counts, static_cast<int>(printed.size()), options.prices, options.assembly);
  r.summary = summarize(totals(r.pieces, price), totals(r.solid_parts, price), totals(r.infill20_parts, price), zome);
  nlohmann::json settings = print_settings_json(options.settings, r.printer, profile);
  if (!profile.vendor()) settings["profile_note"] = profile_note;
  settings["slicer_path"] = slicer->string();
  auto& e = r.estimates;
  e = {{"format", "zomefab-estimates"}, {"version", 1}, {"settings", settings}};
  e["complete"] = errors.empty();
  e["errors"] = errors;
  const auto list = [](const std::vector<SlicedFile>& files) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& f : files) a.push_back(sliced_json(f));
    return a;
  };
  e["zomefab"] = print_totals_json(r.summary.zomefab);
  e["zomefab"]["infill"] = options.settings.infill;
  e["zomefab"]["plates"] = r.plates.size();
  e["zomefab"]["pieces"] = list(r.pieces);
  double parts_volume = 0;
  for (const auto& f : r.solid_parts) parts_volume += f.volume_mm3;
  for (const auto& [key, infill, files, totals_] : {std::tuple{"solid", 1.0, &r.solid_parts, &r.summary.solid},
                                                     std::tuple{"infill20", 0.2, &r.infill20_parts, &r.summary.infill20}}) {
    e[key] = print_totals_json(*totals_);
    e[key]["infill"] = infill;
    e[key]["cut"] = {{"cells", {r.grid.cells.x(), r.grid.cells.y(), r.grid.cells.z()}},
                     {"cell_mm", {r.grid.cell_mm.x(), r.grid.cell_mm.y(), r.grid.cell_mm.z()}},
                     {"model_volume_mm3", r.model_volume_mm3},
                     {"parts_volume_mm3", parts_volume}};
    e[key]["parts_list"] = list(*files);
  }
  e["zome"] = {{"balls", zome.balls},
               {"struts", zome.struts},
               {"parts_usd", zome.parts_usd},
               {"prices_source", options.prices.source},
               {"assembly_hours", zome.assembly_hours},
               {"assembly_seconds_per_item", options.assembly.seconds_per_item}};
  e["summary"] = savings_json(r.summary);
  e["plates"] = list(r.plate_slices);
  for (std::size_t p = 0; p < r.plates.size(); ++p) {
    e["plates"][p]["file"] = plate_file(static_cast<int>(p));
    nlohmann::json names = nlohmann::json::array();
    for (const auto& item : r.plates[p].items) names.push_back(r.piece_names[item.piece]);
    e["plates"][p]["pieces"] = names;
  }
  double plate_hours = 0;
  for (const auto& f : r.plate_slices) plate_hours += f.figures.hours;
  e["zomefab"]["plates_hours"] = plate_hours;
  r.estimated = true;
  for (std::size_t p = 0; p < r.plates.size(); ++p) {
    plates_json["plates"][p]["hours"] = r.plate_slices[p].figures.hours;
    plates_json["plates"][p]["filament_g"] = r.plate_slices[p].figures.filament_g;
  }
  r.files.emplace_back("plates.json", plates_json.dump(1) + "\n");
  r.files.emplace_back("estimates.json", e.dump(1) + "\n");
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  add_timings(dir, r, jobs);
  return r;
}

Result<FabricationResult> run_fabrication_stage(const fs::path& staging, const FabricationOptions& options, const ProgressFn& progress,
                                                const std::function<void(std::string_view)>& stage) {
  auto r = run_fabrication_job(staging, options, progress, stage);
  if (!r) return r;
  for (const auto& [name, bytes] : r->files) {
    std::error_code ec;
    fs::create_directories((staging / name).parent_path(), ec);
    if (Status s = write_file(staging / name, bytes); !s) return s.error();
  }
  if (stage) stage("report.html");
  ReportOptions ro;
  ro.progress = progress;
  auto report = report_files(staging, ro);
  if (!report) return make_error(report.error().code, "the report: " + report.error().message);
  for (auto& f : *report) r->files.push_back(std::move(f));
  return r;
}

Result<std::vector<std::pair<std::string, std::string>>> read_folder_for_fabrication(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return make_error(ErrorCode::kIo, fmt::format("{} is not a folder", dir.string()));
  if (!fs::exists(dir / "pieces.json", ec))
    return make_error(ErrorCode::kInvalidArgument, fmt::format("{} has no pieces.json: give the folder of a `zomefab build`", dir.string()));
  std::vector<std::pair<std::string, std::string>> files;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string rel = fs::relative(it->path(), dir, ec).generic_string();
    const std::string top = rel.substr(0, rel.find('/'));
    if (top == "plates" || top == "report" || rel == "plates.json" || rel == "estimates.json" || rel == "report.html") {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file()) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) return make_error(ErrorCode::kIo, fmt::format("cannot read {}", it->path().string()));
    files.emplace_back(rel, bytes.str());
  }
  if (ec) return make_error(ErrorCode::kIo, fmt::format("cannot list {}: {}", dir.string(), ec.message()));
  std::sort(files.begin(), files.end());
  return files;
}

std::string fabrication_summary(const FabricationResult& r) {
  std::string s = fmt::format("plates: {} pieces (at least {} by area) on {} plates (at least {} by area) of {:.0f} x {:.0f} mm\n",
                              r.piece_names.size(), r.pieces_lower_bound, r.plates.size(), r.plates_lower_bound, r.printer.build_mm.x(),
                              r.printer.build_mm.y());
  if (!r.estimated) {
    if (!r.estimate_skipped.empty()) s += "estimates: skipped: " + r.estimate_skipped + "\n";
    return s;
  }
  const auto& m = r.summary;
  if (!r.estimates.value("complete", false)) {
    const auto& errors = r.estimates["errors"];
    s += fmt::format("estimates: INCOMPLETE, {} of the slices failed (estimates.json \"errors\"), the first: {}\n", errors.size(),
                     errors.empty() ? std::string() : errors[0].get<std::string>());
  }
  s += fmt::format("estimates (PrusaSlicer, {} files in {:.0f} s):\n", r.pieces.size() + r.solid_parts.size() * 2 + r.plate_slices.size(),
                   r.slicing_seconds);
  s += fmt::format("  {:<28} {:>10} {:>9} {:>10}\n", "", "filament", "hours", "cost");
  s += fmt::format("  {:<28} {:>8.0f} g {:>9.1f} {:>8.2f} $  (filament {:.2f} $ + Zome parts {:.2f} $; support {:.0f} g)\n",
                   fmt::format("ZomeFab ({} pieces)", m.zomefab.parts), m.zomefab.filament_g, m.zomefab.hours, m.zomefab_cost_usd,
                   m.zomefab.filament_usd, m.zome.parts_usd, m.zomefab.support_g);
  s += fmt::format("  {:<28} {:>8.0f} g {:>9.1f} {:>8.2f} $\n", fmt::format("solid ({} parts)", m.solid.parts), m.solid.filament_g,
                   m.solid.hours, m.solid.filament_usd);
  s += fmt::format("  {:<28} {:>8.0f} g {:>9.1f} {:>8.2f} $\n", fmt::format("20 % infill ({} parts)", m.infill20.parts),
                   m.infill20.filament_g, m.infill20.hours, m.infill20.filament_usd);
  s += fmt::format("  saved against solid: {:.0f} % filament, {:.0f} % hours; against 20 % infill: {:.0f} % filament, {:.0f} % hours\n",
                   m.vs_solid.filament_pct, m.vs_solid.hours_pct, m.vs_infill20.filament_pct, m.vs_infill20.hours_pct);
  s += fmt::format("  Zome frame: {} balls, {} struts, about {:.1f} h to assemble with the pieces\n", m.zome.balls, m.zome.struts,
                   m.zome.assembly_hours);
  return s;
}

}  // namespace zomefab
