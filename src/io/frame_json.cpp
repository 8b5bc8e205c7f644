// frame.json: the frame with exact coordinates, its transform to model millimetres, parts and
// holes, and the settings it was built for. Schema: docs/outputs.md.
#include <cmath>
#include <string>

#include "zomefab/frame_json.hpp"

namespace zomefab {

namespace {

using nlohmann::json;

json golden_json(const Golden& g) { return json::array({g.a, g.b}); }

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Error bad(const std::string& message) { return make_error(ErrorCode::kFormat, "frame.json: " + message); }

// Each helper checks one value and says where it is.
Result<const json*> member(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object()) return bad(where + " is not an object");
  const auto it = obj.find(key);
  if (it == obj.end()) return bad(where + " has no \"" + key + "\"");
  return &*it;
}

Result<double> number(const json& obj, const char* key, const std::string& where, bool positive) {
  auto m = member(obj, key, where);
  if (!m) return m.error();
  const json& v = **m;
  if (!v.is_number()) return bad(where + "." + key + " is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) return bad(where + "." + key + " is not finite");
  if (positive ? !(d > 0) : !(d >= 0)) return bad(where + "." + key + (positive ? " must be > 0" : " must be >= 0"));
  return d;
}

Result<std::int64_t> integer(const json& v, const std::string& where) {
  if (!v.is_number_integer()) return bad(where + " is not an integer");
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
    return bad(where + " is too large");
  return v.get<std::int64_t>();
}

Result<Eigen::Vector3d> vec3(const json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3) return bad(where + " is not an array of 3 numbers");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    const json& c = v[static_cast<std::size_t>(i)];
    if (!c.is_number() || !std::isfinite(c.get<double>())) return bad(where + " is not an array of 3 finite numbers");
    out[i] = c.get<double>();
  }
  return out;
}

Result<GVec3> exact_position(const json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3) return bad(where + " is not [[xa,xb],[ya,yb],[za,zb]]");
  Golden g[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const json& c = v[i];
    if (!c.is_array() || c.size() != 2) return bad(where + " is not [[xa,xb],[ya,yb],[za,zb]]");
    auto a = integer(c[0], where + "[" + std::to_string(i) + "][0]");
    if (!a) return a.error();
    auto b = integer(c[1], where + "[" + std::to_string(i) + "][1]");
    if (!b) return b.error();
    g[i] = Golden{*a, *b};
    if (!g[i].within_file_bound())
      return bad(where + "[" + std::to_string(i) + "] is outside ±" + std::to_string(kMaxFileCoordinate) + " (no frame reaches that far)");
  }
  return GVec3{g[0], g[1], g[2]};
}

}  // namespace

json frame_to_json(const Frame& frame) {
  const FrameTransform& t = frame.transform;
  json rotation = json::array();
  for (int r = 0; r < 3; ++r) rotation.push_back(json::array({t.rotation(r, 0), t.rotation(r, 1), t.rotation(r, 2)}));

  json j;
  j["format"] = "zomefab-frame";
  j["version"] = 1;
  j["transform"] = {{"rotation", rotation},
                    {"translation_mm", vec_json(t.translation)},
                    {"mm_per_unit", t.mm_per_unit},
                    {"note", "model_mm = rotation * (mm_per_unit * position) + translation_mm"}};
  j["free_region"] = {{"shell_thickness_mm", frame.free_region.shell_thickness_mm},
                      {"clearance_mm", frame.free_region.clearance_mm}};
  const PartGeometry& g = frame.geometry;
  j["part_geometry"] = {{"ball_radius_mm", g.ball_radius},
                        {"strut_radius_mm", {{"blue", g.blue_radius}, {"yellow", g.yellow_radius}, {"red", g.red_radius}}},
                        {"clearance_mm", g.clearance}};

  const std::vector<int> valence = frame.valence();
  json balls = json::array();
  for (std::size_t i = 0; i < frame.balls.size(); ++i) {
    const GVec3& p = frame.balls[i].position;
    balls.push_back({{"id", i},
                     {"position", json::array({golden_json(p.x), golden_json(p.y), golden_json(p.z)})},
                     {"position_mm", vec_json(t.to_mm(p))},
                     {"valence", valence[i]}});
  }
  j["balls"] = std::move(balls);

  json struts = json::array();
  for (std::size_t i = 0; i < frame.struts.size(); ++i) {
    const Strut& s = frame.struts[i];
    const auto part = find_part(s.color, s.size);
    struts.push_back({{"id", i},
                      {"balls", json::array({s.ball_a, s.ball_b})},
                      {"part", part ? part->name : std::string("?")},
                      {"color", color_name(s.color)},
                      {"size", s.size},
                      {"holes", json::array({s.hole_a, s.hole_b})},
                      {"length_mm", part ? json(part->length_mm) : json(nullptr)}});
  }
  j["struts"] = std::move(struts);

  json parts = json::object();
  const auto counts = frame.part_counts();
  for (const StrutPart& p : all_parts())
    if (auto it = counts.find(p.name); it != counts.end()) parts[p.name] = it->second;
  j["counts"] = {{"balls", frame.balls.size()}, {"struts", frame.struts.size()}, {"parts", parts}};
  return j;
}

Result<Frame> frame_from_json(const json& j) {
  if (!j.is_object()) return bad("the document is not a JSON object");
  {
    auto f = member(j, "format", "the document");
    if (!f) return f.error();
    if (!(*f)->is_string() || (*f)->get<std::string>() != "zomefab-frame")
      return bad("\"format\" is not \"zomefab-frame\"");
    auto v = member(j, "version", "the document");
    if (!v) return v.error();
    if (!(*v)->is_number_integer() || (*v)->get<long long>() != 1)
      return bad("\"version\" is not 1 (this program reads version 1)");
  }
  Frame frame;

  // transform
  {
    auto tr = member(j, "transform", "the document");
    if (!tr) return tr.error();
    const json& t = **tr;
    auto rot = member(t, "rotation", "transform");
    if (!rot) return rot.error();
    const json& r = **rot;
    if (!r.is_array() || r.size() != 3) return bad("transform.rotation is not a 3×3 array of numbers");
    for (int i = 0; i < 3; ++i) {
      auto row = vec3(r[static_cast<std::size_t>(i)], "transform.rotation[" + std::to_string(i) + "]");
      if (!row) return row.error();
      frame.transform.rotation.row(i) = row->transpose();
    }
    const Eigen::Matrix3d& R = frame.transform.rotation;
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0)
      return bad("transform.rotation is not a rotation matrix (orthonormal, determinant +1)");
    auto tm = member(t, "translation_mm", "transform");
    if (!tm) return tm.error();
    auto tv = vec3(**tm, "transform.translation_mm");
    if (!tv) return tv.error();
    frame.transform.translation = *tv;
    auto mpu = number(t, "mm_per_unit", "transform", true);
    if (!mpu) return mpu.error();
    frame.transform.mm_per_unit = *mpu;
  }

  // free_region
  {
    auto fr = member(j, "free_region", "the document");
    if (!fr) return fr.error();
    auto shell = number(**fr, "shell_thickness_mm", "free_region", false);
    if (!shell) return shell.error();
    auto clear = number(**fr, "clearance_mm", "free_region", false);
    if (!clear) return clear.error();
    frame.free_region.shell_thickness_mm = *shell;
    frame.free_region.clearance_mm = *clear;
  }

  // part_geometry
  {
    auto pg = member(j, "part_geometry", "the document");
    if (!pg) return pg.error();
    const json& g = **pg;
    auto ball = number(g, "ball_radius_mm", "part_geometry", true);
    if (!ball) return ball.error();
    auto sr = member(g, "strut_radius_mm", "part_geometry");
    if (!sr) return sr.error();
    auto blue = number(**sr, "blue", "part_geometry.strut_radius_mm", true);
    if (!blue) return blue.error();
    auto yellow = number(**sr, "yellow", "part_geometry.strut_radius_mm", true);
    if (!yellow) return yellow.error();
    auto red = number(**sr, "red", "part_geometry.strut_radius_mm", true);
    if (!red) return red.error();
    auto clear = number(g, "clearance_mm", "part_geometry", false);
    if (!clear) return clear.error();
    frame.geometry.ball_radius = *ball;
    frame.geometry.blue_radius = *blue;
    frame.geometry.yellow_radius = *yellow;
    frame.geometry.red_radius = *red;
    frame.geometry.clearance = *clear;
  }

  // balls
  {
    auto bs = member(j, "balls", "the document");
    if (!bs) return bs.error();
    if (!(*bs)->is_array()) return bad("\"balls\" is not an array");
    std::size_t i = 0;
    for (const json& b : **bs) {
      const std::string where = "balls[" + std::to_string(i) + "]";
      if (!b.is_object()) return bad(where + " is not an object");
      if (const auto id = b.find("id"); id != b.end()) {
        auto v = integer(*id, where + ".id");
        if (!v) return v.error();
        if (*v != static_cast<std::int64_t>(i)) return bad(where + ".id is " + std::to_string(*v) + ", expected " + std::to_string(i));
      }
      auto pos = member(b, "position", where);
      if (!pos) return pos.error();
      auto p = exact_position(**pos, where + ".position");
      if (!p) return p.error();
      frame.balls.push_back({*p});
      ++i;
    }
  }

  // struts
  {
    auto ss = member(j, "struts", "the document");
    if (!ss) return ss.error();
    if (!(*ss)->is_array()) return bad("\"struts\" is not an array");
    const auto nballs = static_cast<std::int64_t>(frame.balls.size());
    std::size_t i = 0;
    for (const json& s : **ss) {
      const std::string where = "struts[" + std::to_string(i) + "]";
      if (!s.is_object()) return bad(where + " is not an object");
      if (const auto id = s.find("id"); id != s.end()) {
        auto v = integer(*id, where + ".id");
        if (!v) return v.error();
        if (*v != static_cast<std::int64_t>(i)) return bad(where + ".id is " + std::to_string(*v) + ", expected " + std::to_string(i));
      }
      Strut st;
      auto bl = member(s, "balls", where);
      if (!bl) return bl.error();
      if (!(*bl)->is_array() || (*bl)->size() != 2) return bad(where + ".balls is not [a, b]");
      std::int64_t ends[2];
      for (std::size_t k = 0; k < 2; ++k) {
        auto v = integer((**bl)[k], where + ".balls[" + std::to_string(k) + "]");
        if (!v) return v.error();
        if (*v < 0 || *v >= nballs)
          return bad(where + ".balls[" + std::to_string(k) + "] = " + std::to_string(*v) + " is out of range (" +
                     std::to_string(nballs) + " balls)");
        ends[k] = *v;
      }
      if (ends[0] == ends[1]) return bad(where + " joins ball " + std::to_string(ends[0]) + " to itself");
      st.ball_a = static_cast<int>(ends[0]);
      st.ball_b = static_cast<int>(ends[1]);

      auto ho = member(s, "holes", where);
      if (!ho) return ho.error();
      if (!(*ho)->is_array() || (*ho)->size() != 2) return bad(where + ".holes is not [ha, hb]");
      std::int64_t hs[2];
      for (std::size_t k = 0; k < 2; ++k) {
        auto v = integer((**ho)[k], where + ".holes[" + std::to_string(k) + "]");
        if (!v) return v.error();
        if (*v < -1 || *v >= kHoleCount)
          return bad(where + ".holes[" + std::to_string(k) + "] = " + std::to_string(*v) + " is not a hole (0..61)");
        hs[k] = *v;
      }
      st.hole_a = static_cast<int>(hs[0]);
      st.hole_b = static_cast<int>(hs[1]);

      auto co = member(s, "color", where);
      if (!co) return co.error();
      if (!(*co)->is_string()) return bad(where + ".color is not a string");
      const std::string color_text = (*co)->get<std::string>();
      const auto color = color_text == "blue" ? std::optional(Color::kBlue)
                         : color_text == "yellow" ? std::optional(Color::kYellow)
                         : color_text == "red" ? std::optional(Color::kRed)
                                               : std::nullopt;
      if (!color) return bad(where + ".color \"" + color_text + "\" is not blue, yellow or red");
      auto sz = member(s, "size", where);
      if (!sz) return sz.error();
      auto size = integer(**sz, where + ".size");
      if (!size) return size.error();
      const auto part = (*size >= -1 && *size <= 3) ? find_part(*color, static_cast<int>(*size)) : std::nullopt;
      if (!part) return bad(where + ": unknown part (" + color_text + " size " + std::to_string(*size) + ")");
      if (const auto pn = s.find("part"); pn != s.end()) {
        if (!pn->is_string()) return bad(where + ".part is not a string");
        const std::string name = pn->get<std::string>();
        if (!find_part(name)) return bad(where + ": unknown part \"" + name + "\"");
        if (name != part->name)
          return bad(where + ".part \"" + name + "\" does not agree with color " + color_text + " and size " +
                     std::to_string(*size) + " (" + part->name + ")");
      }
      st.color = *color;
      st.size = static_cast<int>(*size);
      frame.struts.push_back(st);
      ++i;
    }
  }
  return frame;
}

}  // namespace zomefab
