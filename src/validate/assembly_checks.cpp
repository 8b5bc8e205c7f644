// assembly.json against the frame and the pieces (assembly_checks.hpp). The nub is checked in
// the piece's own mesh, by points: the hole's outline (a hair outside it) must be outside the
// solid at the nub's depths, so the nub fits the hole; the nub's core must be inside the solid,
// so it is there and reaches its depth; the hole's bottom must be outside, so it does not
// bottom out.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "connect/sweep_grid.hpp"
#include "validate/assembly_checks.hpp"
#include "zomefab/assembly_io.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/peg.hpp"

namespace zomefab {

namespace {
Eigen::Vector3d vec3(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }
}  // namespace

Result<ListedAssembly> read_assembly(const std::filesystem::path& dir) {
  std::ifstream in(dir / "assembly.json", std::ios::binary);
  if (!in) return make_error(ErrorCode::kIo, "assembly.json is missing");
  std::stringstream ss;
  ss << in.rdbuf();
  ListedAssembly a;
  try {
    const auto j = nlohmann::json::parse(ss.str());
    if (j.value("format", std::string()) != "zomefab-assembly")
      return make_error(ErrorCode::kFormat, "assembly.json: \"format\" is not \"zomefab-assembly\"");
    for (const auto& n : j.at("order")) a.order.push_back(n.get<std::string>());
    for (const auto& n : j.value("unplaced", nlohmann::json::array())) a.unplaced.push_back(n.get<std::string>());
    for (const auto& js : j.value("unplaced_steps", nlohmann::json::array())) {
      std::vector<std::string> step;
      for (const auto& n : js) step.push_back(n.get<std::string>());
      if (step.empty()) return make_error(ErrorCode::kFormat, "assembly.json: a step of \"unplaced_steps\" names no piece");
      a.unplaced_steps.push_back(std::move(step));
    }
    for (const auto& js : j.value("subassemblies", nlohmann::json::array())) {
      ListedSubassembly s;
      for (const auto& n : js.at("pieces")) s.pieces.push_back(n.get<std::string>());
      for (const auto& d : js.at("join_directions")) s.join_direction.push_back(vec3(d));
      if (s.pieces.size() < 2 || s.join_direction.size() + 1 != s.pieces.size())
        return make_error(ErrorCode::kFormat, "assembly.json: a subassembly needs two or more pieces and a join direction for each but the first");
      a.subassemblies.push_back(std::move(s));
    }
    const auto& shape = j.at("peg_shape");
    a.clearance_mm = shape.at("clearance_mm").get<double>();
    a.nub_length_mm = shape.at("nub_length_mm").get<double>();
    a.chamfer_mm = shape.at("chamfer_mm").get<double>();
    for (const auto& jp : j.at("pieces")) {
      ListedPiece p;
      p.name = jp.at("name").get<std::string>();
      p.direction = vec3(jp.at("direction"));
      p.problem = jp.value("problem", std::string());
      if (jp.contains("neighbours")) {
        p.neighbours.emplace();
        for (const auto& n : jp.at("neighbours")) p.neighbours->push_back(n.get<std::string>());
      }
      for (const auto& g : jp.at("pegs"))
        p.pegs.push_back({g.at("ball").get<int>(), g.at("hole").get<int>(), g.at("color").get<std::string>(), g.at("length_mm").get<double>(),
                          g.at("root_mm").get<double>()});
      if (!a.pieces.emplace(p.name, p).second) return make_error(ErrorCode::kFormat, fmt::format("assembly.json lists {} twice", p.name));
    }
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kFormat, fmt::format("assembly.json is malformed: {}", e.what()));
  }
  return a;
}

AssemblyCheckCounts check_assembly(const Frame& f, const ListedAssembly& a, const std::vector<AssembledPiece>& pieces,
                                   const std::function<void(const std::string&, const std::string&)>& add,
                                   const std::function<void(const std::string&)>& warn) {
  AssemblyCheckCounts counts;
  const int nb = static_cast<int>(f.balls.size());
  std::vector<std::uint64_t> strut_holes(static_cast<std::size_t>(std::max(nb, 0)), 0);
  for (const Strut& s : f.struts) {
    if (s.ball_a < 0 || s.ball_a >= nb || s.ball_b < 0 || s.ball_b >= nb || s.hole_a < 0 || s.hole_a >= kHoleCount || s.hole_b < 0 ||
        s.hole_b >= kHoleCount)
      continue;  // reported by validate_frame
    strut_holes[static_cast<std::size_t>(s.ball_a)] |= std::uint64_t{1} << s.hole_a;
    strut_holes[static_cast<std::size_t>(s.ball_b)] |= std::uint64_t{1} << s.hole_b;
  }
  std::map<std::string, const TriangleMesh*> mesh_of;
  for (const AssembledPiece& p : pieces) mesh_of[p.name] = p.mesh;

  // Every piece listed, and in the order once.
  for (const AssembledPiece& p : pieces)
    if (!a.pieces.count(p.name)) add("assembly", fmt::format("assembly.json does not list {}", p.name));
  {
    std::set<std::string> seen;
    for (const std::string& n : a.order) {
      if (!mesh_of.count(n)) add("assembly", fmt::format("assembly.json's order names {}, which pieces.json does not list", n));
      if (!seen.insert(n).second) add("assembly", fmt::format("assembly.json's order lists {} twice", n));
    }
    const std::set<std::string> declared(a.unplaced.begin(), a.unplaced.end());
    for (const std::string& n : a.unplaced)
      if (seen.count(n)) add("assembly order", fmt::format("assembly.json lists {} both in the order and as unplaced", n));
    // An unplaced piece in a step of its own has a checked place after all (replayed below);
    // the pieces of a longer step block each other: one warning per step.
    std::map<std::string, std::size_t> step_size;
    for (const auto& st : a.unplaced_steps)
      for (const std::string& n : st) step_size[n] = st.size();
    for (const AssembledPiece& p : pieces) {
      if (seen.count(p.name)) continue;
      if (!declared.count(p.name))
        add("assembly order", fmt::format("{} has no place in the assembly order", p.name));
      else if (a.pieces.count(p.name) && a.pieces.at(p.name).direction.norm() < 0.5)
        warn(fmt::format("{} has no direction free of the frame: no checked way in (assembly.json says so)", p.name));
      else if (!step_size.count(p.name))
        warn(fmt::format("{} has no collision-free place in the assembly order (assembly.json says so)", p.name));
    }
    for (std::size_t k = 0; k < a.unplaced_steps.size(); ++k)
      if (a.unplaced_steps[k].size() > 1)
        warn(fmt::format("{} stand in each other's way: they go on together, step {} of assembly.md (assembly.json says so)",
                         fmt::join(a.unplaced_steps[k], ", "), a.order.size() + k + 1));
    // The steps after the order hold the unplaced pieces, each once.
    if (!a.unplaced_steps.empty()) {
      std::set<std::string> stepped;
      const auto still = [&](const std::string& n) { return a.pieces.count(n) && a.pieces.at(n).direction.norm() < 0.5; };
      for (const auto& st : a.unplaced_steps)
        for (const std::string& n : st) {
          if (!declared.count(n)) add("assembly order", fmt::format("assembly.json's unplaced_steps name {}, which is not listed as unplaced", n));
          if (still(n)) add("assembly order", fmt::format("assembly.json's unplaced_steps name {}, which has no direction to come in along", n));
          if (!stepped.insert(n).second) add("assembly order", fmt::format("assembly.json's unplaced_steps name {} twice", n));
        }
      // A piece with no direction has no sweep to check: it is in no step.
      for (const std::string& n : a.unplaced)
        if (!stepped.count(n) && !still(n)) add("assembly order", fmt::format("{} is unplaced but in none of assembly.json's unplaced_steps", n));
    }
  }

  // Pegs: real holes, free, the right colour, used once, parallel per piece, and the nub where
  // it belongs in the piece's mesh.
  std::set<std::pair<int, int>> used;
  struct NubTask {
    const ListedPiece* piece;
    const ListedPeg* peg;
  };
  std::vector<NubTask> nubs;
  for (const auto& [name, p] : a.pieces) {
    if (p.neighbours)
      for (const std::string& m : *p.neighbours)
        if (m == name || !a.pieces.count(m)) add("pegs", fmt::format("{} names {} as a neighbour, {}", name, m, m == name ? "itself" : "which is not listed"));
    if (p.pegs.empty()) {
      if (p.problem.empty())
        add("pegs", fmt::format("{} has no peg: nothing holds it on the frame", name));
      else
        warn(fmt::format("{} has no peg ({}): {}", name, p.problem, p.neighbours ? glue_advice(*p.neighbours) : "glue it to its neighbours"));
    }
    if (p.direction.norm() > 0 && !(std::abs(p.direction.norm() - 1) < 1e-6)) add("pegs", fmt::format("{}: its direction is not a unit vector", name));
    if (p.pegs.empty()) continue;
    for (const ListedPeg& g : p.pegs) {
      ++counts.pegs;
      const std::string where = fmt::format("{}: the peg into ball {} hole {}", name, g.ball, g.hole);
      if (g.ball < 0 || g.ball >= nb || g.hole < 0 || g.hole >= kHoleCount) {
        add("pegs", where + " names no ball or hole of the frame");
        continue;
      }
      const Hole& h = hole(g.hole);
      if (g.color != color_name(h.color)) add("pegs", fmt::format("{} says {}, but that hole is {}", where, g.color, color_name(h.color)));
      if ((strut_holes[static_cast<std::size_t>(g.ball)] >> g.hole) & 1) add("pegs", where + " goes into a hole a strut already uses");
      if (!used.emplace(g.ball, g.hole).second) add("pegs", where + " goes into a hole another peg uses");
      const Eigen::Vector3d u = f.transform.direction_to_mm(h.unit);
      if (u.dot(p.direction) < 1 - 1e-9) add("pegs", fmt::format("{} is not parallel to the piece's direction ({:.2f}° apart)", where,
                                                                 std::acos(std::clamp(u.dot(p.direction), -1.0, 1.0)) * 180 / 3.14159265358979));
      if (mesh_of.count(name) && mesh_of[name]) nubs.push_back({&p, &g});
    }
  }
  std::vector<std::string> nub_problems(nubs.size());
  std::map<std::string, std::unique_ptr<SurfaceDistance>> distance;
  {
    // The trees side by side (a piece's takes ~0.1 s; they were 2.5 s of a 25-piece check).
    std::vector<std::string> names;
    for (const NubTask& t : nubs)
      if (std::find(names.begin(), names.end(), t.piece->name) == names.end()) names.push_back(t.piece->name);
    std::vector<std::unique_ptr<SurfaceDistance>> made(names.size());
    tbb::parallel_for(std::size_t{0}, names.size(), [&](std::size_t k) { made[k] = std::make_unique<SurfaceDistance>(*mesh_of.at(names[k])); });
    for (std::size_t k = 0; k < names.size(); ++k) distance[names[k]] = std::move(made[k]);
  }
  tbb::parallel_for(std::size_t{0}, nubs.size(), [&](std::size_t k) {
    const ListedPeg& g = *nubs[k].peg;
    const SurfaceDistance& sd = *distance.at(nubs[k].piece->name);
    const Hole& h = hole(g.hole);
    const HoleFrame hf = hole_frame(g.hole);
    const Eigen::Matrix3d& R = f.transform.rotation;
    const Eigen::Vector3d c = f.ball_mm(g.ball), z = R * hf.axis, x = R * hf.ref, y = z.cross(x);
    const HoleSection sec = hole_section(h.color);
    const auto at = [&](const Eigen::Vector2d& q, double depth) { return c + (sec.mouth_mm - depth) * z + q.x() * x + q.y() * y; };
    std::string msg;
    // The outline, a hair outside, over the nub's straight length: outside the solid.
    const std::vector<Eigen::Vector2d> outline = hole_outline(h.color);
    for (double depth : {0.3, a.nub_length_mm / 2, a.nub_length_mm - a.chamfer_mm - 0.05})
      for (std::size_t i = 0; i < outline.size() && msg.empty(); ++i) {
        const Eigen::Vector2d v = outline[i], w = outline[(i + 1) % outline.size()];
        for (const Eigen::Vector2d& q : {v, Eigen::Vector2d((v + w) / 2)}) {
          const Eigen::Vector2d out = q + 0.01 * q.normalized();
          if (sd.inside(at(out, depth)))
            msg = fmt::format("the nub reaches past the hole's outline {:.1f} mm below the mouth", depth);
        }
      }
    // The core: inside at the nub's straight part; the socket's bottom: outside.
    if (msg.empty())
      for (double depth : {0.3, a.nub_length_mm - a.chamfer_mm - 0.05})
        if (!sd.inside(at(Eigen::Vector2d::Zero(), depth))) msg = fmt::format("no nub {:.1f} mm below the hole's mouth", depth);
    if (msg.empty() && sd.inside(at(Eigen::Vector2d::Zero(), sec.depth_mm + 0.05)))
      msg = "the nub is longer than the socket is deep";
    if (msg.empty()) {
      // Filling the hole: the outline shrunk by the clearance and a little more is inside.
      for (const Eigen::Vector2d& q : outline) {
        const Eigen::Vector2d in = q - (a.clearance_mm + 0.1) * q.normalized() / std::max(1e-9, std::cos(3.14159265358979 / static_cast<double>(outline.size())));
        if (!sd.inside(at(in, a.nub_length_mm / 2))) {
          msg = fmt::format("the nub is thinner than the hole less {:.2f} mm clearance", a.clearance_mm);
          break;
        }
      }
    }
    if (!msg.empty()) nub_problems[k] = fmt::format("{}: the peg into ball {} hole {}: {}", nubs[k].piece->name, g.ball, g.hole, msg);
  });
  for (const std::string& m : nub_problems)
    if (!m.empty()) add("peg nubs", m);

  // Subassemblies: each piece in one only, its pieces one after another in the order, all
  // coming in along one direction (every peg of the subassembly parallel).
  std::map<std::string, std::pair<std::size_t, std::size_t>> in_sub;  // piece -> (subassembly, index in it)
  for (std::size_t k = 0; k < a.subassemblies.size(); ++k) {
    const ListedSubassembly& s = a.subassemblies[k];
    for (std::size_t m = 0; m < s.pieces.size(); ++m) {
      const std::string& n = s.pieces[m];
      if (!a.pieces.count(n)) {
        add("subassembly", fmt::format("subassembly {} names {}, which assembly.json does not list", k + 1, n));
        continue;
      }
      if (!in_sub.emplace(n, std::make_pair(k, m)).second) add("subassembly", fmt::format("{} is in two subassemblies", n));
      const Eigen::Vector3d d0 = a.pieces.count(s.pieces[0]) ? a.pieces.at(s.pieces[0]).direction : Eigen::Vector3d::Zero();
      if (a.pieces.at(n).direction.normalized().dot(d0.normalized()) < std::cos(0.1 * 3.14159265358979323846 / 180))
        add("subassembly", fmt::format("{} and {} are glued together but come in along different directions", s.pieces[0], n));
    }
    const auto first = std::find(a.order.begin(), a.order.end(), s.pieces[0]);
    const bool together = first != a.order.end() && static_cast<std::size_t>(a.order.end() - first) >= s.pieces.size() &&
                          std::equal(s.pieces.begin(), s.pieces.end(), first);
    const bool listed = std::any_of(s.pieces.begin(), s.pieces.end(), [&](const std::string& n) { return std::count(a.order.begin(), a.order.end(), n) > 0; });
    if (listed && !together) add("subassembly", fmt::format("subassembly {}'s pieces do not go on together, in its order", k + 1));
  }
  const auto same_sub = [&](const std::string& x, const std::string& y) {
    return in_sub.count(x) && in_sub.count(y) && in_sub.at(x).first == in_sub.at(y).first;
  };

  // The order replayed: each piece swept in along its direction against the frame (but the
  // balls its pegs plug into) and every piece before it but those glued to it; a subassembly's
  // pieces first swept along their join directions against the pieces they are glued onto.
  std::vector<std::string> placed;
  struct SweepPair {
    std::string moving, still;  // still "": the frame
    Eigen::Vector3d dir;
    bool join;
  };
  std::vector<SweepPair> sweep_pairs;
  // The order, then the steps after it (AssemblyOrder::unplaced_steps): a step's pieces are not
  // swept against each other (they block each other, which is why they are a step), but against
  // the frame and every piece before the step.
  std::vector<std::pair<std::string, int>> sequence;  // (piece, its step after the order, or -1)
  std::map<std::string, int> step_of;
  for (const std::string& n : a.order) sequence.emplace_back(n, -1);
  for (std::size_t k = 0; k < a.unplaced_steps.size(); ++k)
    for (const std::string& n : a.unplaced_steps[k]) sequence.emplace_back(n, static_cast<int>(k)), step_of.emplace(n, static_cast<int>(k));
  const auto same_step = [&](const std::string& x, const std::string& y) { return step_of.count(x) && step_of.count(y) && step_of.at(x) == step_of.at(y); };
  for (const auto& [n, step] : sequence) {
    // A glued piece (no pegs) in the order moves along its direction too.
    if (!mesh_of.count(n) || !mesh_of[n] || !a.pieces.count(n) || a.pieces.at(n).direction.norm() < 0.5) continue;
    if (std::count(placed.begin(), placed.end(), n)) continue;  // named twice: reported above
    const Eigen::Vector3d dir = a.pieces.at(n).direction.normalized();
    sweep_pairs.push_back({n, "", dir, false});
    for (const std::string& q : placed)
      if (!same_sub(n, q) && !same_step(n, q)) sweep_pairs.push_back({n, q, dir, false});
    if (in_sub.count(n) && in_sub.at(n).second > 0) {
      const ListedSubassembly& s = a.subassemblies[in_sub.at(n).first];
      const std::size_t m = in_sub.at(n).second;
      for (std::size_t k = 0; k < m; ++k)
        if (std::count(placed.begin(), placed.end(), s.pieces[k]))
          sweep_pairs.push_back({n, s.pieces[k], s.join_direction[m - 1].normalized(), true});
    }
    placed.push_back(n);
  }
  // Each piece's box and ray tree once, for all the pairs it is in.
  std::map<std::string, std::pair<Eigen::AlignedBox3d, std::unique_ptr<SurfaceRaycaster>>> trees;
  {
    std::vector<std::pair<Eigen::AlignedBox3d, std::unique_ptr<SurfaceRaycaster>>> made(placed.size());
    tbb::parallel_for(std::size_t{0}, placed.size(), [&](std::size_t k) {
      const TriangleMesh& m = *mesh_of.at(placed[k]);
      for (const auto& v : m.vertices) made[k].first.extend(v);
      made[k].second = std::make_unique<SurfaceRaycaster>(m);
    });
    for (std::size_t k = 0; k < placed.size(); ++k) trees[placed[k]] = std::move(made[k]);
  }
  std::vector<std::string> sweep_problems(sweep_pairs.size());
  tbb::parallel_for(std::size_t{0}, sweep_pairs.size(), [&](std::size_t k) {
    const std::string &n = sweep_pairs[k].moving, &q = sweep_pairs[k].still;
    const ListedPiece& lp = a.pieces.at(n);
    if (q.empty()) {
      std::vector<int> own;
      for (const ListedPeg& g : lp.pegs) own.push_back(g.ball);
      const auto hits = sweep_frame_hits(f, *mesh_of.at(n), sweep_pairs[k].dir, own, 0.0);
      if (!hits.empty())
        sweep_problems[k] = fmt::format("{} touches {} frame part(s) on its way in (e.g. {} {})", n, hits.size(),
                                        hits.front() < nb ? "ball" : "strut", hits.front() < nb ? hits.front() : hits.front() - nb);
      return;
    }
    const auto& [nb_box, n_rays] = trees.at(n);
    const auto& [q_box, q_rays] = trees.at(q);
    const SweepHit hit = sweep_blocked(*mesh_of.at(n), nb_box, *n_rays, sweep_pairs[k].dir, *mesh_of.at(q), q_box, *q_rays);
    if (hit.rays > 0)
      sweep_problems[k] = fmt::format("{} runs into {} ({}) on its way in, near ({:.1f}, {:.1f}, {:.1f}) mm", n, q,
                                      sweep_pairs[k].join ? "joining the subassembly" : "placed before it", hit.at.x(), hit.at.y(), hit.at.z());
  });
  counts.sweeps = static_cast<int>(sweep_pairs.size());
  for (const std::string& m : sweep_problems)
    if (!m.empty()) add("assembly order", m);
  return counts;
}

}  // namespace zomefab
