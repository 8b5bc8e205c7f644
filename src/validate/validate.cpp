#include "zomefab/validate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "zomefab/collision.hpp"
#include "zomefab/io.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab {

namespace {

// Collects problems by kind, listing the first few of each.
class Problems {
 public:
  Problems(std::vector<std::string>& out, int max_listed) : out_(out), max_(max_listed) {}
  void add(const std::string& kind, const std::string& text) {
    if (++count_[kind] <= max_) out_.push_back(text);
  }
  void finish() {
    for (const auto& [kind, n] : count_)
      if (n > max_) out_.push_back(fmt::format("... and {} more {}", n - max_, kind));
  }

 private:
  std::vector<std::string>& out_;
  int max_;
  std::map<std::string, int> count_;
};

std::string describe_ball(const Frame& f, int i) {
  const Eigen::Vector3d mm = f.ball_mm(i);
  return fmt::format("ball {} ({:.1f}, {:.1f}, {:.1f} mm)", i, mm.x(), mm.y(), mm.z());
}

}  // namespace

ValidationReport validate_frame(const Frame& f, const SurfaceDistance* surface, const FrameChecks& checks) {
  ValidationReport rep;
  rep.balls = static_cast<int>(f.balls.size());
  rep.struts = static_cast<int>(f.struts.size());
  Problems p(rep.problems, checks.max_listed);
  const int nb = rep.balls;

  if (f.balls.empty()) p.add("empty", "the frame has no balls");

  // Duplicate balls.
  std::unordered_map<GVec3, int, GVec3Hash> seen;
  for (int i = 0; i < nb; ++i) {
    auto [it, fresh] = seen.emplace(f.balls[static_cast<std::size_t>(i)].position, i);
    if (!fresh) p.add("duplicate balls", fmt::format("balls {} and {} are at the same position", it->second, i));
  }

  // Each strut: a real part, in the hole its vector says, at both ends.
  std::vector<std::set<int>> used(static_cast<std::size_t>(nb));
  std::vector<bool> strut_ok(f.struts.size(), false);
  for (std::size_t s = 0; s < f.struts.size(); ++s) {
    const Strut& st = f.struts[s];
    if (st.ball_a < 0 || st.ball_a >= nb || st.ball_b < 0 || st.ball_b >= nb || st.ball_a == st.ball_b) {
      p.add("bad struts", fmt::format("strut {} joins balls {} and {}, which is not two balls of the frame", s, st.ball_a, st.ball_b));
      continue;
    }
    const auto part = find_part(st.color, st.size);
    if (!part) {
      p.add("bad struts", fmt::format("strut {} is {} size {}, not a Zometool part", s, color_name(st.color), st.size));
      continue;
    }
    const GVec3 delta = f.balls[static_cast<std::size_t>(st.ball_b)].position - f.balls[static_cast<std::size_t>(st.ball_a)].position;
    const auto match = match_strut(delta);
    if (!match) {
      p.add("bad struts", fmt::format("strut {} ({}): the vector from ball {} to ball {} is no Zome strut (bent or wrong length)",
                                      s, part->name, st.ball_a, st.ball_b));
      continue;
    }
    if (match->part.name != part->name)
      p.add("bad struts", fmt::format("strut {} is listed as {} but its balls are a {} apart", s, part->name, match->part.name));
    if (st.hole_a < 0 || st.hole_a >= kHoleCount || st.hole_b < 0 || st.hole_b >= kHoleCount ||
        st.hole_a != match->hole || st.hole_b != hole(match->hole).opposite) {
      p.add("bad struts", fmt::format("strut {} ({}) is listed in holes {}/{} but its direction is holes {}/{}", s, part->name,
                                      st.hole_a, st.hole_b, match->hole, hole(match->hole).opposite));
      continue;
    }
    for (auto [ball, h] : {std::pair{st.ball_a, st.hole_a}, std::pair{st.ball_b, st.hole_b}})
      if (!used[static_cast<std::size_t>(ball)].insert(h).second)
        p.add("reused holes", fmt::format("{}: hole {} holds two struts", describe_ball(f, ball), h));
    strut_ok[s] = true;
  }

  // Collisions, pair by pair (independent of the spatial index used while building).
  std::vector<PartShape> shapes;
  std::vector<std::string> names;
  for (int i = 0; i < nb; ++i) {
    shapes.push_back(ball_shape(f, i));
    names.push_back(describe_ball(f, i));
  }
  for (std::size_t s = 0; s < f.struts.size(); ++s) {
    if (!strut_ok[s]) continue;
    shapes.push_back(strut_shape(f, static_cast<int>(s)));
    names.push_back(fmt::format("strut {} ({}, balls {}-{})", s, f.struts[s].part_name(), f.struts[s].ball_a, f.struts[s].ball_b));
  }
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = i + 1; j < shapes.size(); ++j) {
      ++rep.checked_pairs;
      if (parts_collide(shapes[i], shapes[j], f.geometry.clearance))
        p.add("collisions", fmt::format("collision: {} and {}", names[i], names[j]));
    }

  // Inside the free region.
  if (checks.free_region && surface) {
    const FreeRegion region(*surface, f.free_region);
    for (const PartShape& s : shapes) {
      const bool inside = s.is_ball() ? region.holds_sphere(s.a, s.radius) : region.holds_capsule(s.a, s.b, s.radius);
      if (!inside) {
        const std::size_t k = static_cast<std::size_t>(&s - shapes.data());
        p.add("parts outside", fmt::format("{} is not {:.1f} mm below the surface (shell {:.1f} + clearance {:.1f})", names[k],
                                           f.free_region.depth_mm(), f.free_region.shell_thickness_mm, f.free_region.clearance_mm));
      }
    }
  }

  if (checks.connected && nb > 0) {
    const int c = f.component_count();
    if (c != 1) p.add("disconnected", fmt::format("the frame falls apart into {} pieces", c));
  }
  p.finish();
  return rep;
}

namespace {

using PointSet = std::set<GVec3>;
using PairSet = std::set<std::pair<GVec3, GVec3>>;

PairSet strut_pairs(const std::vector<std::pair<GVec3, GVec3>>& struts) {
  PairSet out;
  for (auto [a, b] : struts) out.insert(b < a ? std::pair{b, a} : std::pair{a, b});
  return out;
}

void compare_zome(const std::string& file, const ParsedZome& z, const Frame& f, std::vector<std::string>& problems) {
  PointSet balls(z.balls.begin(), z.balls.end());
  PointSet want;
  for (const Ball& b : f.balls) want.insert(b.position);
  std::vector<std::pair<GVec3, GVec3>> fs;
  for (const Strut& s : f.struts)
    fs.emplace_back(f.balls[static_cast<std::size_t>(s.ball_a)].position, f.balls[static_cast<std::size_t>(s.ball_b)].position);
  if (balls != want || z.balls.size() != f.balls.size())
    problems.push_back(fmt::format("{} has {} balls, frame.json {}; they differ", file, z.balls.size(), f.balls.size()));
  if (strut_pairs(z.struts) != strut_pairs(fs) || z.struts.size() != f.struts.size())
    problems.push_back(fmt::format("{} has {} struts, frame.json {}; they differ", file, z.struts.size(), f.struts.size()));
}

std::map<std::string, int> read_bom_csv(const std::string& text, std::string& error) {
  std::map<std::string, int> counts;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  if (line.rfind("part,", 0) != 0) error = "bom.csv has no header line starting with 'part,'";
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    if (cols.size() < 4) {
      error = "bom.csv line with fewer than 4 columns: " + line;
      continue;
    }
    if (cols[0] == "total") continue;
    try {
      counts[cols[0]] = std::stoi(cols[3]);
    } catch (...) {
      error = "bom.csv count is not a number: " + line;
    }
  }
  return counts;
}

}  // namespace

Result<ValidationReport> validate_folder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return make_error(ErrorCode::kIo, fmt::format("{} is not a folder", dir.string()));
  const auto frame_text = read_text_file(dir / "frame.json");
  if (!frame_text) return frame_text.error();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*frame_text);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kFormat, fmt::format("frame.json is not JSON: {}", e.what()));
  }
  auto frame = frame_from_json(j);
  if (!frame) return frame.error();
  const Frame& f = *frame;

  auto model = read_mesh(dir / "model.stl");
  if (!model) return make_error(model.error().code, "model.stl: " + model.error().message);
  const MeshReport mrep = analyze_mesh(*model);
  if (Status st = check_usable(mrep); !st) return make_error(st.error().code, "model.stl: " + st.error().message);
  const TriangleMesh outward = oriented_outward(*model, mrep);
  const SurfaceDistance surface(outward);

  ValidationReport rep = validate_frame(f, &surface);

  for (const char* name : {"frame.vZome", "frame.vef"}) {
    const auto text = read_text_file(dir / name);
    if (!text) {
      rep.problems.push_back(fmt::format("{}: {}", name, text.error().message));
      continue;
    }
    const auto z = std::string(name) == "frame.vZome" ? parse_vzome(*text) : parse_vef(*text);
    if (!z) {
      rep.problems.push_back(fmt::format("{}: {}", name, z.error().message));
      continue;
    }
    compare_zome(name, *z, f, rep.problems);
  }

  // Parts list equals the frame.
  std::map<std::string, int> want = f.part_counts();
  want["ball"] = static_cast<int>(f.balls.size());
  const int want_balls = want["ball"];
  std::erase_if(want, [](const auto& kv) { return kv.second == 0; });
  if (const auto csv = read_text_file(dir / "bom.csv"); !csv) {
    rep.problems.push_back("bom.csv: " + csv.error().message);
  } else {
    std::string err;
    auto got = read_bom_csv(*csv, err);
    if (!err.empty()) rep.problems.push_back(err);
    std::erase_if(got, [](const auto& kv) { return kv.second == 0; });
    if (got != want) {
      std::string diff;
      std::set<std::string> keys;
      for (auto& [k, v] : got) keys.insert(k);
      for (auto& [k, v] : want) keys.insert(k);
      for (const auto& k : keys)
        if (got[k] != want[k]) diff += fmt::format(" {}: list {} frame {};", k, got[k], want[k]);
      rep.problems.push_back("bom.csv does not match the frame:" + diff);
    }
  }
  if (const auto bj = read_text_file(dir / "bom.json"); !bj) {
    rep.problems.push_back("bom.json: " + bj.error().message);
  } else {
    try {
      const auto b = nlohmann::json::parse(*bj);
      std::map<std::string, int> got;
      for (const auto& part : b.at("parts")) got[part.at("part").get<std::string>()] += part.at("count").get<int>();
      std::erase_if(got, [](const auto& kv) { return kv.second == 0; });
      if (got != want || b.at("balls").get<int>() != want_balls ||
          b.at("struts").get<int>() != static_cast<int>(f.struts.size()))
        rep.problems.push_back("bom.json does not match the frame");
    } catch (const std::exception& e) {
      rep.problems.push_back(fmt::format("bom.json is malformed: {}", e.what()));
    }
  }
  for (const char* name : {"preview.ply", "report.json"})
    if (!fs::is_regular_file(dir / name, ec)) rep.problems.push_back(fmt::format("{} is missing", name));
  return rep;
}

}  // namespace zomefab
