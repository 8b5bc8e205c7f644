// report.html and report/ (report.hpp). The page is static HTML with the figures written in
// (it reads without JavaScript); the 3D view is three.js (Debian's libjs-three, copied into
// report/) drawing report/scene.js, the pieces simplified for the view and the frame, loaded as a
// classic script: a page opened from disk may run scripts beside it but not fetch files.
#include "zomefab/report.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/markup_escape.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/output_folder.hpp"
#include "zomefab/picture.hpp"
#include "zomefab/simplify.hpp"

namespace zomefab {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string escape(const std::string& s) { return markup_escaped(s); }

std::string base64(const void* data, std::size_t size) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0) | (i + 2 < size ? p[i + 2] : 0);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < size ? table[(v >> 6) & 63] : '=';
    out += i + 2 < size ? table[v & 63] : '=';
  }
  return out;
}

std::string hex(const std::array<std::uint8_t, 3>& c) { return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]); }

json mesh_json(const TriangleMesh& m) {
  std::vector<float> positions;
  positions.reserve(m.vertices.size() * 3);
  for (const auto& v : m.vertices)
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(v[k]));
  std::vector<std::uint32_t> indices;
  indices.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) indices.push_back(static_cast<std::uint32_t>(t[k]));
  return {{"positions", base64(positions.data(), positions.size() * sizeof(float))},
          {"indices", base64(indices.data(), indices.size() * sizeof(std::uint32_t))}};
}

Result<json> read_json(const fs::path& path) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  auto j = json::parse(*text, nullptr, false);
  if (j.is_discarded()) return make_error(ErrorCode::kFormat, fmt::format("{} is not valid JSON", path.filename().string()));
  return j;
}

Result<std::string> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::kIo, fmt::format("cannot read {}", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::array<std::uint8_t, 3> strut_colour(const std::string& c) {
  if (c == "blue") return {30, 90, 200};
  if (c == "yellow") return {235, 190, 20};
  if (c == "red") return {200, 35, 35};
  if (c == "green") return {30, 150, 60};
  return {120, 120, 120};
}

std::string fmt_hours(double h) { return h >= 10 ? fmt::format("{:.0f} h", h) : fmt::format("{:.1f} h", h); }

// The savings chart: filament and hours, ZomeFab against the two baselines, as SVG bars.
std::string savings_svg(const json& e) {
  struct Row {
    const char* label;
    const char* key;
    const char* colour;
  };
  const Row rows[] = {{"ZomeFab", "zomefab", "#2a9d8f"}, {"20 % infill", "infill20", "#e9c46a"}, {"solid", "solid", "#e76f51"}};
  std::string svg = "<svg class=\"chart\" viewBox=\"0 0 640 200\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"filament and hours\">";
  int group = 0;
  for (const auto& [title, figure, unit] : {std::tuple{"filament", "filament_g", "g"}, std::tuple{"print hours", "hours", "h"}}) {
    double top = 1e-9;
    for (const Row& r : rows) top = std::max(top, e[r.key].value(figure, 0.0));
    const double x0 = 20 + group * 320;
    svg += fmt::format("<text x=\"{}\" y=\"16\" class=\"ct\">{}</text>", x0, title);
    int i = 0;
    for (const Row& r : rows) {
      const double v = e[r.key].value(figure, 0.0);
      const double w = 200 * v / top, y = 30 + i * 50;
      svg += fmt::format("<text x=\"{}\" y=\"{}\" class=\"cl\">{}</text>", x0, y + 14, r.label);
      svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"22\" fill=\"{}\"/>", x0, y + 20, std::max(w, 1.0), r.colour);
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\" class=\"cv\">{:.0f} {}</text>", x0 + std::max(w, 1.0) + 6, y + 36, v, unit);
      ++i;
    }
    ++group;
  }
  return svg + "</svg>";
}

constexpr const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#222;background:#fafafa}
header{padding:16px 24px;background:#264653;color:#fff}header h1{margin:0 0 4px;font-size:1.5em}
main{padding:8px 24px 40px;max-width:1200px}section{margin:24px 0}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:4px}
table{border-collapse:collapse;font-size:.92em}td,th{padding:4px 10px;border-bottom:1px solid #e4e4e4;text-align:right}
th:first-child,td:first-child{text-align:left}th{background:#f0f0f0}
#view{position:relative;background:#eee;border:1px solid #ccc}#scene{display:block;width:100%;height:560px}
.controls{display:flex;flex-wrap:wrap;gap:18px;align-items:center;padding:8px 12px;background:#f4f4f4;border-top:1px solid #ccc}
.controls label{font-size:.9em}#step-text{padding:6px 12px;font-size:.9em;min-height:1.4em}
#no3d{display:none;padding:40px;text-align:center;color:#a33}
.chart{width:100%;max-width:700px}.ct{font-weight:600;font-size:13px}.cl{font-size:12px}.cv{font-size:12px}
.swatch{display:inline-block;width:12px;height:12px;border-radius:2px;margin-right:6px;vertical-align:-1px}
img.piece{width:120px;height:120px;background:#eee}.pics img{max-width:32%;margin-right:1%;border:1px solid #ddd}
.note{color:#666;font-size:.9em}
)";

// The page's script: builds the scene from window.ZOMEFAB_SCENE; sets window.zomefabReady once
// it has drawn (the browser test waits for it) and window.zomefabStats.
constexpr const char* kScript = R"JS(
(function () {
  const S = window.ZOMEFAB_SCENE;
  const canvas = document.getElementById('scene');
  function fail(why) {
    document.getElementById('no3d').style.display = 'block';
    document.getElementById('no3d').textContent = '3D view unavailable: ' + why;
    canvas.style.display = 'none';
    window.zomefabReady = 'no-3d';
  }
  if (typeof THREE === 'undefined') return fail('three.js is missing from report/ (Debian package libjs-three)');
  if (!S) return fail('report/scene.js is missing');
  function decode(b64, Type) {
    const bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
  } catch (e) { return fail('WebGL could not start (' + e.message + ')'); }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeeeeee);
  const camera = new THREE.PerspectiveCamera(35, 1, 1, 100000);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  scene.add(sun);
  const centre = new THREE.Vector3().fromArray(S.centre), radius = S.radius;
  const group = new THREE.Group();
  scene.add(group);

  function meshOf(m, material) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(decode(m.positions, Float32Array), 3));
    g.setIndex(new THREE.BufferAttribute(decode(m.indices, Uint32Array), 1));
    g.computeVertexNormals();
    return new THREE.Mesh(g, material);
  }
  let model = null;
  if (S.model) {
    model = meshOf(S.model, new THREE.MeshLambertMaterial({color: 0x999999, transparent: true, opacity: 0.18, depthWrite: false}));
    group.add(model);
  }
  // The frame: balls and struts in their colours.
  const frame = new THREE.Group();
  const ballGeo = new THREE.SphereGeometry(S.frame.ball_radius, 12, 8);
  const ballMat = new THREE.MeshLambertMaterial({color: 0xf4f4f4});
  const balls = new THREE.InstancedMesh(ballGeo, ballMat, S.frame.balls.length);
  const m4 = new THREE.Matrix4();
  S.frame.balls.forEach((b, i) => { m4.makeTranslation(b[0], b[1], b[2]); balls.setMatrixAt(i, m4); });
  frame.add(balls);
  const strutMats = {};
  const yAxis = new THREE.Vector3(0, 1, 0);
  S.frame.struts.forEach(s => {
    const a = new THREE.Vector3().fromArray(S.frame.balls[s[0]]), b = new THREE.Vector3().fromArray(S.frame.balls[s[1]]);
    const colour = s[2];
    if (!strutMats[colour]) strutMats[colour] = new THREE.MeshLambertMaterial({color: S.frame.colours[colour] || '#777777'});
    const len = a.distanceTo(b);
    const geo = new THREE.CylinderGeometry(S.frame.strut_radius[colour] || 3, S.frame.strut_radius[colour] || 3, len, 8);
    const c = new THREE.Mesh(geo, strutMats[colour]);
    c.position.copy(a).add(b).multiplyScalar(0.5);
    c.quaternion.setFromUnitVectors(yAxis, b.clone().sub(a).normalize());
    frame.add(c);
  });
  group.add(frame);
  // The pieces, each in its colour, in the order they go on.
  const pieces = S.pieces.map(p => {
    const mesh = meshOf(p.mesh, new THREE.MeshStandardMaterial({color: p.colour, roughness: 0.7, metalness: 0.0, side: THREE.DoubleSide}));
    mesh.userData = p;
    group.add(mesh);
    return mesh;
  });
  const steps = S.steps;
  const explode = document.getElementById('explode'), step = document.getElementById('step');
  const showModel = document.getElementById('show-model'), showFrame = document.getElementById('show-frame'), showPieces = document.getElementById('show-pieces');
  step.max = steps.length;
  step.value = steps.length;
  function update() {
    const k = Number(explode.value) / 100, shown = Number(step.value);
    const on = new Set();
    for (let i = 0; i < shown; i++) steps[i].pieces.forEach(n => on.add(n));
    pieces.forEach(m => {
      const d = new THREE.Vector3().fromArray(m.userData.centroid).sub(centre);
      m.position.copy(d.multiplyScalar(k));
      m.visible = showPieces.checked && on.has(m.userData.name);
    });
    if (model) model.visible = showModel.checked;
    frame.visible = showFrame.checked;
    const text = document.getElementById('step-text');
    text.textContent = shown === 0 ? 'The frame alone: build it first (assembly.md, frame layers).'
      : 'Step ' + shown + ' of ' + steps.length + ': ' + steps[shown - 1].text;
    draw();
  }
  const target = centre.clone();
  camera.position.copy(centre).add(new THREE.Vector3().fromArray(S.view).multiplyScalar(-2.6 * radius));
  camera.up.fromArray(S.up);
  camera.lookAt(target);
  let controls = null;
  if (THREE.OrbitControls) {
    controls = new THREE.OrbitControls(camera, canvas);
    controls.target.copy(target);
    controls.addEventListener('change', draw);
  }
  function resize() {
    const w = canvas.clientWidth || 800, h = canvas.clientHeight || 560;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  function draw() {
    sun.position.copy(camera.position);
    renderer.render(scene, camera);
  }
  [explode, step, showModel, showFrame, showPieces].forEach(e => e.addEventListener('input', update));
  window.addEventListener('resize', () => { resize(); draw(); });
  resize();
  update();
  window.zomefabStats = {pieces: pieces.length, balls: S.frame.balls.length, struts: S.frame.struts.length, steps: steps.length};
  window.zomefabReady = true;
})();
)JS";

}  // namespace

Result<std::vector<std::pair<std::string, std::string>>> report_files(const fs::path& dir, const ReportOptions& options) {
  std::vector<std::pair<std::string, std::string>> files;
  auto pieces_j = read_json(dir / "pieces.json");
  if (!pieces_j) return pieces_j.error();
  auto assembly_j = read_json(dir / "assembly.json");
  auto frame_j = read_json(dir / "frame.json");
  if (!frame_j) return frame_j.error();
  auto bom_j = read_json(dir / "bom.json");
  auto report_j = read_json(dir / "report.json");
  std::error_code ec;
  std::optional<json> estimates, plates;
  if (fs::exists(dir / "estimates.json", ec))
    if (auto e = read_json(dir / "estimates.json")) estimates = *e;
  if (fs::exists(dir / "plates.json", ec))
    if (auto p = read_json(dir / "plates.json")) plates = *p;

  // Pieces as assembled (their STL turned back by the orientation in pieces.json).
  struct Piece {
    std::string name;
    TriangleMesh assembled;
    std::array<std::uint8_t, 3> colour;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    json info;
  };
  std::vector<Piece> pieces;
  int index = 0;
  // The STLs read side by side (3 s on one core at 1 m), used in the pieces' order.
  const auto& listed = (*pieces_j)["pieces"];
  if (!listed.is_array()) return make_error(ErrorCode::kFormat, "pieces.json has no list of pieces");
  std::vector<Result<TriangleMesh>> stls(listed.size(), make_error(ErrorCode::kIo, "not read"));
  tbb::parallel_for(std::size_t{0}, stls.size(), [&](std::size_t i) { stls[i] = read_mesh(dir / listed[i].value("file", "")); });
  for (const auto& jp : listed) {
    Piece p;
    p.name = jp.value("name", "");
    p.info = jp;
    auto& stl = stls[static_cast<std::size_t>(index)];
    p.colour = piece_colour(index++);
    if (!stl) return make_error(stl.error().code, fmt::format("{}: {}", jp.value("file", ""), stl.error().message));
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    try {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) R(r, c) = jp.at("orientation").at("rotation").at(r).at(c).get<double>();
        t[r] = jp.at("orientation").at("translation_mm").at(r).get<double>();
      }
    } catch (const std::exception&) {
      return make_error(ErrorCode::kFormat, fmt::format("pieces.json: {} has no orientation", p.name));
    }
    p.assembled = *stl;
    for (auto& v : p.assembled.vertices) v = R.transpose() * (v - t);
    if (jp.contains("direction")) p.direction = Eigen::Vector3d(jp["direction"][0].get<double>(), jp["direction"][1].get<double>(), jp["direction"][2].get<double>());
    pieces.push_back(std::move(p));
  }
  std::map<std::string, int> by_name;
  for (std::size_t i = 0; i < pieces.size(); ++i) by_name[pieces[i].name] = static_cast<int>(i);

  // The steps: the order, then the pieces that go on after it.
  struct Step {
    std::vector<std::string> pieces;
    std::string text;
  };
  std::vector<Step> steps;
  if (assembly_j) {
    std::map<std::string, json> listed;
    for (const auto& p : (*assembly_j)["pieces"]) listed[p.value("name", "")] = p;
    for (const auto& n : (*assembly_j)["order"]) {
      const std::string name = n.get<std::string>();
      const json& p = listed[name];
      const int pegs = p.contains("pegs") ? static_cast<int>(p["pegs"].size()) : 0;
      steps.push_back({{name}, pegs > 0 ? fmt::format("{}: push it onto its {} peg{} (hole {})", name, pegs, pegs == 1 ? "" : "s", p.value("direction_hole", -1))
                                        : fmt::format("{}: glue it in place", name)});
    }
    for (const auto& group : (*assembly_j)["unplaced_steps"]) {
      Step s;
      for (const auto& n : group) s.pieces.push_back(n.get<std::string>());
      std::string names;
      for (const auto& n : s.pieces) names += (names.empty() ? "" : ", ") + n;
      s.text = s.pieces.size() == 1 ? names + ": after the order, checked alone (see assembly.md)"
                                    : names + ": together, after the order (they block each other; assembly.md)";
      steps.push_back(std::move(s));
    }
  }
  {
    std::set<std::string> stepped;
    for (const auto& s : steps) stepped.insert(s.pieces.begin(), s.pieces.end());
    for (const auto& p : pieces)
      if (!stepped.count(p.name)) steps.push_back({{p.name}, p.name + ": not in the order"});
  }

  // The frame in millimetres.
  std::vector<Eigen::Vector3d> balls;
  for (const auto& b : (*frame_j)["balls"])
    balls.emplace_back(b["position_mm"][0].get<double>(), b["position_mm"][1].get<double>(), b["position_mm"][2].get<double>());
  const json geometry = (*frame_j).value("part_geometry", json::object());
  const double ball_radius = geometry.value("ball_radius_mm", 9.4);
  json strut_radius = geometry.value("strut_radius_mm", json::object());

  // The model.
  auto model = read_mesh(dir / "model.stl");
  Eigen::AlignedBox3d box;
  if (model)
    for (const auto& v : model->vertices) box.extend(v);
  for (const auto& p : pieces)
    for (const auto& v : p.assembled.vertices) box.extend(v);
  const Eigen::Vector3d centre = box.center();
  const double radius = std::max(1.0, box.sizes().norm() / 2);
  const std::string up_name = report_j ? (*report_j)["scale"].value("up", std::string("y")) : std::string("y");
  const int up_axis = up_name == "x" ? 0 : up_name == "z" ? 2 : 1;
  const Eigen::Vector3d up = Eigen::Vector3d::Unit(up_axis);
  // Seen from the front, a little from above and the side.
  const Eigen::Vector3d front = up.x() != 0 ? Eigen::Vector3d::UnitZ() : up.z() != 0 ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector3d view = (-front - 0.35 * up + 0.45 * up.cross(front)).normalized();

  // Scene data for the 3D view.
  json scene;
  scene["centre"] = {centre.x(), centre.y(), centre.z()};
  scene["radius"] = radius;
  scene["view"] = {view.x(), view.y(), view.z()};
  scene["up"] = {up.x(), up.y(), up.z()};
  // The pieces (and the model) simplified for the view side by side: each is its own mesh.
  std::vector<TriangleMesh> simple(pieces.size() + 1);
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(std::size_t{0}, simple.size(), [&](std::size_t i) {
    report(options.progress, "report: view meshes", static_cast<double>(done++) / static_cast<double>(simple.size()));
    if (i < pieces.size())
      simple[i] = simplified_for_view(pieces[i].assembled, options.piece_triangles);
    else if (model)
      simple[i] = simplified_for_view(*model, options.model_triangles);
  });
  if (model) scene["model"] = mesh_json(simple.back());
  scene["frame"]["balls"] = json::array();
  for (const auto& b : balls) scene["frame"]["balls"].push_back({b.x(), b.y(), b.z()});
  scene["frame"]["struts"] = json::array();
  for (const auto& s : (*frame_j)["struts"]) scene["frame"]["struts"].push_back({s["balls"][0], s["balls"][1], s.value("color", "blue")});
  scene["frame"]["ball_radius"] = ball_radius;
  scene["frame"]["strut_radius"] = strut_radius;
  for (const char* c : {"blue", "yellow", "red", "green"}) scene["frame"]["colours"][c] = hex(strut_colour(c));
  scene["pieces"] = json::array();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const auto& p = pieces[i];
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& v : p.assembled.vertices) c += v;
    if (!p.assembled.vertices.empty()) c /= static_cast<double>(p.assembled.vertices.size());
    scene["pieces"].push_back({{"name", p.name}, {"colour", hex(p.colour)}, {"centroid", {c.x(), c.y(), c.z()}},
                               {"mesh", mesh_json(simple[i])}});
  }
  scene["steps"] = json::array();
  for (const auto& s : steps) scene["steps"].push_back({{"pieces", s.pieces}, {"text", s.text}});
  files.emplace_back("report/scene.js", "window.ZOMEFAB_SCENE = " + scene.dump() + ";\n");

  // three.js, copied beside the page.
  bool have_three = false;
  if (auto three = read_bytes(options.three_js / "three.min.js")) {
    if (auto orbit = read_bytes(options.three_js / "examples/js/controls/OrbitControls.js")) {
      files.emplace_back("report/three.min.js", std::move(*three));
      files.emplace_back("report/OrbitControls.js", std::move(*orbit));
      have_three = true;
    }
  }

  // Pictures.
  std::vector<TriangleMesh> frame_meshes;
  for (const auto& b : balls) frame_meshes.push_back(sphere_mesh(b, ball_radius, 1));
  std::vector<std::array<std::uint8_t, 3>> frame_colours(balls.size(), {245, 245, 245});
  for (const auto& s : (*frame_j)["struts"]) {
    const int a = s["balls"][0].get<int>(), b = s["balls"][1].get<int>();
    if (a < 0 || b < 0 || a >= static_cast<int>(balls.size()) || b >= static_cast<int>(balls.size())) continue;
    const std::string colour = s.value("color", "blue");
    frame_meshes.push_back(cylinder_mesh(balls[a], balls[b], strut_radius.value(colour, 3.0), 8));
    frame_colours.push_back(strut_colour(colour));
  }
  const int W = options.picture_px, H = options.picture_px * 3 / 4;
  {
    std::vector<DrawnMesh> drawn;
    for (std::size_t i = 0; i < frame_meshes.size(); ++i) drawn.push_back({&frame_meshes[i], frame_colours[i], Eigen::Vector3d::Zero()});
    files.emplace_back("report/frame.png", png_bytes(draw_meshes(drawn, view, up, W, H)));
    std::vector<DrawnMesh> assembled, exploded;
    for (const auto& p : pieces) {
      assembled.push_back({&p.assembled, p.colour, Eigen::Vector3d::Zero()});
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& v : p.assembled.vertices) c += v;
      if (!p.assembled.vertices.empty()) c /= static_cast<double>(p.assembled.vertices.size());
      exploded.push_back({&p.assembled, p.colour, 0.35 * (c - centre)});
    }
    files.emplace_back("report/assembled.png", png_bytes(draw_meshes(assembled, view, up, W, H)));
    for (auto& d : drawn) exploded.push_back(d);
    files.emplace_back("report/exploded.png", png_bytes(draw_meshes(exploded, view, up, W, H)));
  }
  std::vector<std::string> piece_png(pieces.size());
  done = 0;
  tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
    report(options.progress, "report: pictures", static_cast<double>(done++) / static_cast<double>(pieces.size()));
    const auto& p = pieces[i];
    // Seen along its push direction (pieces.json "direction"): its inside, with its pegs towards
    // the viewer; without one, from the model's centre out.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& v : p.assembled.vertices) c += v;
    if (!p.assembled.vertices.empty()) c /= static_cast<double>(p.assembled.vertices.size());
    Eigen::Vector3d d = p.direction.norm() > 0.5 ? p.direction : Eigen::Vector3d(centre - c);
    if (d.norm() < 1e-9) d = view;
    const Eigen::Vector3d piece_up = std::abs(d.normalized().dot(up)) > 0.95 ? front : up;
    piece_png[i] = png_bytes(draw_meshes({{&p.assembled, p.colour, Eigen::Vector3d::Zero()}}, d, piece_up, options.piece_picture_px, options.piece_picture_px));
  });
  for (std::size_t i = 0; i < pieces.size(); ++i) files.emplace_back(fmt::format("report/{}.png", pieces[i].name), std::move(piece_png[i]));

  // The page.
  std::string model_name = "model";
  double height_mm = 0;
  if (report_j) {
    model_name = fs::path((*report_j)["input"].value("path", std::string("model"))).filename().string();
    const auto& size = (*report_j)["scale"]["size_mm"];
    if (size.is_array() && size.size() == 3) height_mm = size[up_axis].get<double>();
  }
  const json& printer = (*pieces_j)["printer"];
  std::string html = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  html += fmt::format("<title>ZomeFab: {}</title>\n<style>{}</style></head><body>\n", escape(model_name), kStyle);
  html += fmt::format("<header><h1>{} — ZomeFab</h1><div>{:.0f} mm tall · {} pieces on {} · a Zome frame of {} balls and {} struts</div></header>\n<main>\n",
                      escape(model_name), height_mm, pieces.size(), escape(printer.value("name", std::string("the printer"))), balls.size(),
                      (*frame_j)["struts"].size());
  html += "<section><h2>The model, its frame and its pieces</h2><div id=\"view\"><canvas id=\"scene\"></canvas><div id=\"no3d\"></div>\n"
          "<div class=\"controls\"><label>exploded <input type=\"range\" id=\"explode\" min=\"0\" max=\"100\" value=\"0\"></label>"
          "<label>assembly step <input type=\"range\" id=\"step\" min=\"0\" max=\"1\" value=\"1\"></label>"
          "<label><input type=\"checkbox\" id=\"show-model\" checked> model</label>"
          "<label><input type=\"checkbox\" id=\"show-frame\" checked> frame</label>"
          "<label><input type=\"checkbox\" id=\"show-pieces\" checked> pieces</label></div><div id=\"step-text\"></div></div>\n";
  html += "<p class=\"note\">Drag to turn, scroll to zoom. Pictures to share: <a href=\"report/frame.png\">frame</a>, "
          "<a href=\"report/assembled.png\">assembled</a>, <a href=\"report/exploded.png\">exploded</a>.</p>"
          "<div class=\"pics\"><img src=\"report/frame.png\" alt=\"frame\"><img src=\"report/assembled.png\" alt=\"assembled\"><img src=\"report/exploded.png\" alt=\"exploded\"></div></section>\n";

  // Savings.
  html += "<section><h2>What it costs and saves</h2>\n";
  if (estimates) {
    const json& e = *estimates;
    const json& s = e["settings"];
    const std::string supports =
        s.value("supports", true) ? fmt::format("on ({} towers)", escape(s.value("support_style", std::string("grid")))) : std::string("off");
    html += fmt::format("<p class=\"note\">PrusaSlicer estimates, {} mm layers, {:.0f} % infill in the pieces, supports {}, {} perimeters, filament {} mm at {} g/cm³ and {} USD/kg. "
                        "Solid and 20 % infill: the whole model cut by planes into {} parts that fit the printer, sliced with the same settings.{}</p>\n",
                        s.value("layer_mm", 0.2), 100 * s.value("infill", 0.2), supports, s.value("perimeters", 2),
                        s.value("filament_diameter_mm", 1.75), s.value("filament_density_g_cm3", 1.24), s.value("filament_price_per_kg", 25.0),
                        e["solid"].value("parts", 0), e.value("complete", false) ? "" : " <b>Some slices failed: the figures are incomplete (estimates.json \"errors\").</b>");
    html += "<table><tr><th></th><th>filament</th><th>of which support</th><th>print hours</th><th>cost</th><th>files</th></tr>\n";
    const json& z = e["zome"];
    html += fmt::format("<tr><td>ZomeFab</td><td>{:.0f} g</td><td>{:.0f} g</td><td>{}</td><td>{:.2f} $ <span class=\"note\">({:.2f} filament + {:.2f} Zome parts)</span></td><td>{} pieces, {} plates</td></tr>\n",
                        e["zomefab"].value("filament_g", 0.0), e["zomefab"].value("support_g", 0.0), fmt_hours(e["zomefab"].value("hours", 0.0)),
                        e["summary"].value("zomefab_cost_usd", 0.0), e["zomefab"].value("filament_usd", 0.0), z.value("parts_usd", 0.0),
                        e["zomefab"].value("parts", 0), e["zomefab"].value("plates", 0));
    for (const auto& [key, label] : {std::pair{"infill20", "20 % infill"}, std::pair{"solid", "solid"}})
      html += fmt::format("<tr><td>{}</td><td>{:.0f} g</td><td>{:.0f} g</td><td>{}</td><td>{:.2f} $</td><td>{} parts</td></tr>\n", label,
                          e[key].value("filament_g", 0.0), e[key].value("support_g", 0.0), fmt_hours(e[key].value("hours", 0.0)),
                          e[key].value("filament_usd", 0.0), e[key].value("parts", 0));
    html += "</table>\n";
    const json& sv = e["summary"];
    html += fmt::format("<p>Against printing it solid, ZomeFab saves <b>{:.0f} %</b> of the filament and <b>{:.0f} %</b> of the print hours; "
                        "against 20 % infill, <b>{:.0f} %</b> and <b>{:.0f} %</b>. The Zome parts ({:.2f} $, {}) are bought once and come apart for the next model; "
                        "putting the frame and the pieces together takes about {:.1f} h.</p>\n",
                        sv["vs_solid"].value("filament_pct", 0.0), sv["vs_solid"].value("hours_pct", 0.0), sv["vs_infill20"].value("filament_pct", 0.0),
                        sv["vs_infill20"].value("hours_pct", 0.0), z.value("parts_usd", 0.0), escape(z.value("prices_source", std::string())),
                        z.value("assembly_hours", 0.0));
    html += savings_svg(e) + "\n";
  } else {
    html += "<p>No print estimates in this folder (built with --no-estimate, or PrusaSlicer was not found): run <code>zomefab estimate DIR</code>.</p>\n";
  }
  html += "</section>\n";

  // Assembly.
  html += "<section><h2>Assembly order</h2><p class=\"note\">Build the frame first (assembly.md lists its layers), then put the pieces on in this order; the slider above shows each step.</p><ol>\n";
  for (const auto& s : steps) html += "<li>" + escape(s.text) + "</li>\n";
  html += "</ol></section>\n";

  // Parts list.
  html += "<section><h2>Zome parts</h2><table><tr><th>part</th><th>colour</th><th>length</th><th>count</th></tr>\n";
  if (bom_j)
    for (const auto& line : (*bom_j)["parts"]) {
      const std::string length = line["length_mm"].is_number() ? fmt::format("{:.1f} mm", line["length_mm"].get<double>()) : "";
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", escape(line.value("part", "")), escape(line.value("color", "")), length,
                          line.value("count", 0));
    }
  html += "</table></section>\n";

  // Pieces.
  std::map<std::string, json> piece_estimates;
  if (estimates)
    for (const auto& p : (*estimates)["zomefab"]["pieces"]) piece_estimates[p.value("name", "")] = p;
  std::map<std::string, std::string> plate_of;
  if (plates)
    for (std::size_t i = 0; i < (*plates)["plates"].size(); ++i)
      for (const auto& item : (*plates)["plates"][i]["pieces"]) plate_of[item.value("name", "")] = fmt::format("{}", i + 1);
  html += "<section><h2>Pieces</h2>";
  if (plates && (*plates).contains("pieces_lower_bound"))
    html += fmt::format("<p class=\"note\">{} pieces; by area, no fewer than {} could carry this surface on this printer (the outer surface, {:.0f} cm², over half the build volume's surface).</p>",
                        pieces.size(), (*plates).value("pieces_lower_bound", 0), (*plates).value("outer_area_mm2", 0.0) / 100);
  html += "<table><tr><th>piece</th><th>picture</th><th>size (mm, as printed)</th><th>pegs</th><th>filament</th><th>support</th><th>hours</th><th>plate</th></tr>\n";
  for (const auto& p : pieces) {
    const json& ext = p.info.value("extent_mm", json::array({0, 0, 0}));
    const json est = piece_estimates.count(p.name) ? piece_estimates[p.name] : json::object();
    html += fmt::format("<tr><td><span class=\"swatch\" style=\"background:{}\"></span>{}</td><td><img class=\"piece\" src=\"report/{}.png\" alt=\"{}\"></td>"
                        "<td>{:.0f} × {:.0f} × {:.0f}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                        hex(p.colour), escape(p.name), escape(p.name), escape(p.name), ext[0].get<double>(), ext[1].get<double>(), ext[2].get<double>(),
                        p.info.value("pegs", 0), est.contains("filament_g") ? fmt::format("{:.0f} g", est["filament_g"].get<double>()) : "",
                        est.contains("support_g") ? fmt::format("{:.0f} g", est["support_g"].get<double>()) : "",
                        est.contains("hours") ? fmt_hours(est["hours"].get<double>()) : "", plate_of.count(p.name) ? plate_of[p.name] : "");
  }
  html += "</table></section>\n";

  // Plates.
  if (plates) {
    html += "<section><h2>Print plates</h2><p class=\"note\">Open each in PrusaSlicer: the settings are inside.</p><table><tr><th>plate</th><th>pieces</th><th>hours</th><th>filament</th></tr>\n";
    double total = 0;
    for (const auto& pl : (*plates)["plates"]) {
      std::string names;
      for (const auto& item : pl["pieces"]) names += (names.empty() ? "" : ", ") + item.value("name", "");
      total += pl.value("hours", 0.0);
      html += fmt::format("<tr><td><a href=\"{}\">{}</a></td><td>{}</td><td>{}</td><td>{}</td></tr>\n", escape(pl.value("file", "")),
                          escape(fs::path(pl.value("file", "")).filename().string()), escape(names),
                          pl.contains("hours") ? fmt_hours(pl["hours"].get<double>()) : "", pl.contains("filament_g") ? fmt::format("{:.0f} g", pl["filament_g"].get<double>()) : "");
    }
    if (total > 0) html += fmt::format("<tr><th>all</th><th></th><th>{}</th><th></th></tr>\n", fmt_hours(total));
    html += "</table></section>\n";
  }
  html += "</main>\n";
  if (have_three) html += "<script src=\"report/three.min.js\"></script>\n<script src=\"report/OrbitControls.js\"></script>\n";
  html += "<script src=\"report/scene.js\"></script>\n<script>" + std::string(kScript) + "</script>\n</body></html>\n";
  files.emplace_back("report.html", std::move(html));
  return files;
}

}  // namespace zomefab
