// Mesh intake: orientation, scaling to millimetres, the prepared model and the report text.
#include <cctype>
#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "mesh/cgal_cleanup.hpp"
#include "mesh/cgal_self_intersect.hpp"
#include "mesh/crossings.hpp"
#include "mesh/enclosed_parts.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/mesh_order.hpp"

namespace zomefab {
namespace {

std::string num(double x) { return fmt::format("{:.4g}", x); }

std::string vec(const Eigen::Vector3d& p) { return fmt::format("({}, {}, {})", num(p.x()), num(p.y()), num(p.z())); }

Status check_request(const ScaleRequest& request) {
  if (request.height_mm.has_value() == request.size_mm.has_value())
    return make_error(ErrorCode::kInvalidArgument, "give exactly one of --height or --size");
  const double value = request.height_mm ? *request.height_mm : *request.size_mm;
  const char* name = request.height_mm ? "--height" : "--size";
  if (!(value > 0) || !std::isfinite(value))
    return make_error(ErrorCode::kInvalidArgument, fmt::format("{} must be positive (got {})", name, value));
  return {};
}

// Drops vertices no triangle uses, keeping the order of the others.
TriangleMesh without_unreferenced(TriangleMesh mesh) {
  std::vector<int> remap(mesh.vertices.size(), -1);
  for (const auto& t : mesh.triangles)
    for (int v : t) remap[v] = 0;
  int next = 0;
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = next;
      mesh.vertices[next++] = mesh.vertices[v];
    }
  mesh.vertices.resize(next);
  for (auto& t : mesh.triangles)
    for (int& v : t) v = remap[v];
  return mesh;
}

// "4 triangle pairs (e.g. triangles 70670 and 70686 at (0.017, -0.068, 0.029))"; without the
// triangles' indices for a repaired mesh (they are not the file's); the point multiplied by
// `unit` (to give it in file units).
std::string self_intersection_text(const MeshReport& r, bool name_triangles = true, double unit = 1) {
  std::string s = fmt::format("{} triangle {}", r.self_intersecting_pairs, r.self_intersecting_pairs == 1 ? "pair" : "pairs");
  if (!r.self_intersection_examples.empty()) {
    const auto& t = r.self_intersection_examples.front();
    const std::string at = vec(unit * r.self_intersection_points.front());
    s += name_triangles ? fmt::format(" (e.g. triangles {} and {} at {})", t[0], t[1], at) : fmt::format(" (e.g. at {})", at);
  }
  return s;
}

std::string repair_summary(const RepairReport& r) {
  std::string s;
  for (const auto& step : r.steps) s += (s.empty() ? "" : "; ") + step;
  return s.empty() ? "no repair" : s;
}

}  // namespace

namespace {
// `counted`: the mesh's crossing pairs as just counted (the count is then not made again).
// CGAL's repair is told the crossing triangles first (remove_self_intersections_among: the same
// result as the whole-mesh repair, a tenth to a thirtieth of its time on spot's pieces at 400 mm);
// when what it gives does not hold, the whole-mesh repair runs as before.
std::size_t repair_crossings(TriangleMesh& mesh, std::size_t* left, bool keep_slivers,
                             const std::vector<std::array<int, 2>>* counted = nullptr) {
  std::vector<std::array<int, 2>> pairs;
  const std::optional<std::size_t> found = counted ? std::optional<std::size_t>(counted->size()) : crossing_pairs(mesh, pairs);
  if (left) *left = found.value_or(0);
  if (!found || *found == 0) return found.value_or(0);
  std::vector<int> crossing;
  for (const auto& pair : counted ? *counted : pairs) crossing.insert(crossing.end(), pair.begin(), pair.end());
  const std::size_t components = analyze_mesh(mesh).components;
  // The repaired mesh, checked: no flat triangle, closed, manifold, oriented, as many parts, nothing crossing.
  const auto holds = [&](TriangleMesh& fixed) {
    MeshReport r = analyze_mesh(fixed);
    bool flat_left = false;  // an exactly flat triangle CGAL's remove_degenerate_faces could not remove
    if (r.degenerate_triangles > 0) {
      flat_left = !remove_degenerate_triangles(fixed);
      r = analyze_mesh(fixed);
    }
    if (r.degenerate_triangles > 0 && remove_almost_degenerate_triangles(fixed)) r = analyze_mesh(fixed);
    // With keep_slivers, slivers that are not exactly flat but that CGAL could not collapse or
    // flip are kept when nothing crosses (see crossings.hpp).
    if (flat_left || (!keep_slivers && r.degenerate_triangles > 0) || !r.closed() || !r.manifold() || !r.consistently_oriented() ||
        r.components != components)
      return false;
    const std::optional<std::size_t> after = count_self_intersections(fixed, nullptr);
    return after && *after == 0;
  };
  for (const bool whole : {false, true}) {
    TriangleMesh fixed = mesh;
    if (!(whole ? remove_self_intersections(fixed) : remove_self_intersections_among(fixed, crossing)) || !holds(fixed)) continue;
    mesh = std::move(fixed);
    if (left) *left = 0;
    return *found;
  }
  return *found;
}
}  // namespace

std::size_t repair_crossings(TriangleMesh& mesh, std::size_t* left) { return repair_crossings(mesh, left, false); }

std::size_t repair_crossings_keeping_slivers(TriangleMesh& mesh, std::size_t* left) { return repair_crossings(mesh, left, true); }

std::size_t repair_counted_crossings(TriangleMesh& mesh, const std::vector<std::array<int, 2>>& pairs, std::size_t* left) {
  return repair_crossings(mesh, left, false, &pairs);
}

TriangleMesh scaled(TriangleMesh mesh, double factor) {
  for (auto& v : mesh.vertices) v *= factor;
  return mesh;
}

TriangleMesh oriented_outward(TriangleMesh mesh, const MeshReport& report) {
  if (report.signed_volume < 0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

std::optional<Axis> parse_axis(std::string_view name) {
  if (name.size() != 1) return std::nullopt;
  switch (std::tolower(static_cast<unsigned char>(name[0]))) {
    case 'x': return Axis::kX;
    case 'y': return Axis::kY;
    case 'z': return Axis::kZ;
    default: return std::nullopt;
  }
}

const char* axis_name(Axis a) {
  switch (a) {
    case Axis::kX: return "x";
    case Axis::kY: return "y";
    case Axis::kZ: return "z";
  }
  return "?";
}

Result<double> scale_factor(const MeshReport& report, const ScaleRequest& request) {
  if (Status s = check_request(request); !s) return s.error();
  const Eigen::Vector3d extent = report.bbox.isEmpty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(report.bbox.sizes());
  double from;
  if (request.height_mm) {
    from = extent[static_cast<int>(request.up)];
    if (!(from > 0) || !std::isfinite(from))
      return make_error(ErrorCode::kInvalidMesh,
                        fmt::format("model has zero extent along {}", axis_name(request.up)));
    return *request.height_mm / from;
  }
  from = extent.maxCoeff();
  if (!(from > 0) || !std::isfinite(from)) return make_error(ErrorCode::kInvalidMesh, "model has zero extent");
  return *request.size_mm / from;
}

Result<PreparedModel> prepare_model(const std::filesystem::path& path, const ScaleRequest& request,
                                    const RepairOptions& repair) {
  if (Status s = check_request(request); !s) return s.error();
  PreparedModel model;
  Result<TriangleMesh> mesh = read_mesh(path, &model.read_warnings);
  if (!mesh) return mesh.error();
  const std::string name = path.filename().string();
  model.input_report = analyze_mesh(*mesh);
  const Status usable = check_usable(model.input_report);
  // No triangles or non-finite coordinates: nothing to repair from (and no size to scale by).
  if (!usable && (model.input_report.triangles == 0 || model.input_report.has_nan))
    return make_error(usable.error().code, name + ": " + usable.error().message);
  if (!usable && repair.mode == RepairMode::kNone)
    return make_error(usable.error().code, name + ": " + usable.error().message + " (or leave out --repair none)");
  Result<double> factor = scale_factor(model.input_report, request);
  if (!factor) return factor.error();
  model.scale = *factor;
  model.up = request.up;
  TriangleMesh mm = scaled(without_unreferenced(std::move(*mesh)), model.scale);
  model.repair.mode = repair.mode;
  std::size_t enclosed = 0;  // parts inside others, removed from a mesh usable as it is
  if (!usable || repair.mode == RepairMode::kWrap) {
    Result<TriangleMesh> repaired = repair_mesh(mm, repair, model.repair);
    if (!repaired) return make_error(ErrorCode::kInvalidMesh, name + ": cannot be repaired: " + repaired.error().message);
    model.mesh = std::move(*repaired);
  } else {
    model.flipped = model.input_report.signed_volume < 0;
    model.mesh = oriented_outward(std::move(mm), model.input_report);
    // A closed, clean mesh can still hold parts inside others (a cavity, eyes within the head):
    // the shell and the frame know only the outermost surface.
    if (repair.mode == RepairMode::kAuto && model.input_report.components > 1) {
      if ((enclosed = remove_enclosed_parts(model.mesh)) > 0) {
        model.mesh = in_canonical_order(std::move(model.mesh));
        model.repair.changed = true;
        model.repair.parts = model.input_report.components - enclosed;
        model.repair.steps.push_back(fmt::format("removed {} {} inside another (a cavity, or a solid within the body): the shell follows the outside",
                                                 enclosed, enclosed == 1 ? "part" : "parts"));
      }
    }
  }

  // Self-intersections are looked for in the mesh the pipeline uses (millimetres: rounding the
  // scaled coordinates could make or break a pair that barely touches; triangle indices are the
  // file's unless the mesh was repaired) and reported in file units. Where the surface passes
  // through itself the shell and the pieces follow neither sheet (horse.ply: the pieces missed
  // the input by 1.7 mm there).
  // A repaired mesh is not the file's: its own report decides (the file's could not be checked
  // when it was open or non-manifold), and input_report keeps the file's figures.
  MeshReport current = model.repair.changed ? analyze_mesh(model.mesh) : model.input_report;
  check_self_intersections(model.mesh, current);
  for (auto& p : current.self_intersection_points) p /= model.scale;
  if (!model.repair.changed) model.input_report = current;
  if (!current.self_intersections_checked)
    return make_error(ErrorCode::kInternal, name + ": the repaired mesh is not closed and manifold (" + repair_summary(model.repair) + ")");
  if (current.self_intersecting_pairs == 0) return model;
  const std::string found = name + ": self-intersections: " + self_intersection_text(current, !model.repair.changed);
  // Several closed parts crossing each other (a model exported as overlapping pieces): their
  // union is the solid the user sees, where CGAL's self-intersection repair would cut them up.
  if (repair.mode == RepairMode::kAuto && (!model.repair.changed || enclosed > 0) && model.input_report.components > 1) {
    RepairReport joined;
    Result<TriangleMesh> u = repair_mesh(model.mesh, repair, joined);
    if (enclosed > 0) joined.steps.insert(joined.steps.begin(), model.repair.steps.begin(), model.repair.steps.end());
    if (u) {
      MeshReport c = analyze_mesh(*u);
      check_self_intersections(*u, c);
      if (c.self_intersections_checked && c.self_intersecting_pairs == 0) {
        model.mesh = std::move(*u);
        model.repair = std::move(joined);
        model.repaired_self_intersections = current.self_intersecting_pairs;
        return model;
      }
    }
  }
  std::string failed;
  TriangleMesh repaired = model.mesh;
  MeshReport after;
  if (!remove_self_intersections(repaired)) {
    failed = "CGAL could not take the mesh for repair";
  } else {
    repaired = in_canonical_order(std::move(repaired));  // CGAL's order can change from run to run
    after = analyze_mesh(repaired);
    check_self_intersections(repaired, after);
    if (Status s = check_usable(after); !s)
      failed = "CGAL's repair left a mesh that cannot be used: " + s.error().message;
    else if (!after.outward())
      failed = "CGAL's repair turned the mesh inside out";
    else if (!after.self_intersections_checked)
      failed = "the repaired mesh could not be re-checked";
    else if (after.self_intersecting_pairs > 0)
      failed = "CGAL's repair left " + self_intersection_text(after, false, 1 / model.scale);
  }
  if (failed.empty()) {
    model.mesh = std::move(repaired);
    model.repaired_self_intersections = current.self_intersecting_pairs;
    return model;
  }
  // auto's last resort, as for any other fault: the alpha wrap (which cannot intersect itself).
  if (repair.mode != RepairMode::kAuto || model.repair.wrapped) return make_error(ErrorCode::kInvalidMesh, found + "; " + failed + "; repair it first");
  TriangleMesh input_mm = model.mesh;
  std::vector<std::string> steps = std::move(model.repair.steps);
  steps.push_back(fmt::format("CGAL's self-intersection repair failed ({})", failed));
  model.repair = {};
  model.repair.steps = std::move(steps);
  Result<TriangleMesh> wrapped = wrap_mesh(input_mm, repair, model.repair);
  if (!wrapped) return make_error(ErrorCode::kInvalidMesh, found + "; " + failed + "; then " + wrapped.error().message);
  MeshReport w = analyze_mesh(*wrapped);
  check_self_intersections(*wrapped, w);
  if (!w.self_intersections_checked || w.self_intersecting_pairs > 0)
    return make_error(ErrorCode::kInvalidMesh, found + "; " + failed + "; the alpha wrap intersects itself");
  model.mesh = std::move(*wrapped);
  model.flipped = false;
  return model;
}

std::string format_report(const MeshReport& r) {
  std::string s;
  s += fmt::format("triangles: {}\n", r.triangles);
  if (r.degenerate_triangles) s += fmt::format("degenerate triangles: {}\n", r.degenerate_triangles);
  s += fmt::format("vertices: {}", r.vertices);
  if (r.unreferenced_vertices) s += fmt::format(" (and {} unreferenced)", r.unreferenced_vertices);
  s += "\n";
  if (r.has_nan) s += "coordinates: NaN or infinite values present\n";
  s += fmt::format("components: {}\n", r.components);
  s += fmt::format("open edges: {}\n", r.open_edges);
  s += fmt::format("non-manifold edges: {} / vertices: {}\n", r.nonmanifold_edges, r.nonmanifold_vertices);
  const char* way = r.signed_volume > 0 ? "outward" : r.signed_volume < 0 ? "inward" : "no volume";
  if (r.consistently_oriented())
    s += fmt::format("orientation: consistent, {} (signed volume {})\n", way, num(r.signed_volume));
  else
    s += fmt::format("orientation: inconsistent, {} misoriented edges (signed volume {})\n", r.misoriented_edges,
                     num(r.signed_volume));
  if (r.bbox.isEmpty()) {
    s += "bounding box: empty\n";
  } else {
    const Eigen::Vector3d size = r.bbox.sizes();
    s += fmt::format("bounding box: {} x {} x {} (min {}, max {})\n", num(size.x()), num(size.y()), num(size.z()),
                     vec(r.bbox.min()), vec(r.bbox.max()));
  }
  if (!r.self_intersections_checked)
    s += r.closed() && r.manifold() && r.consistently_oriented() && !r.has_nan
             ? "self-intersections: not checked\n"
             : "self-intersections: not checked (needs a closed, manifold, consistently oriented mesh)\n";
  else if (r.self_intersecting_pairs == 0)
    s += "self-intersections: none\n";
  else
    s += "self-intersections: " + self_intersection_text(r) + "; frame and build repair them (CGAL) or refuse the mesh\n";
  if (Status u = check_usable(r); u)
    s += "usable: yes\n";
  else
    s += "usable: no: " + u.error().message + "\n";
  return s;
}

}  // namespace zomefab
