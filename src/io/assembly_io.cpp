// assembly.json and assembly.md (assembly_io.hpp).
#include "zomefab/assembly_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace zomefab {

namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

constexpr double kPi = 3.14159265358979323846;

// Words for a direction relative to the model's up: "up", "down", or "sideways, 35° above level".
std::string direction_words(const Eigen::Vector3d& d, const Eigen::Vector3d& up) {
  const double elev = std::asin(std::clamp(d.normalized().dot(up.normalized()), -1.0, 1.0)) * 180 / kPi;
  if (elev > 80) return "straight up";
  if (elev < -80) return "straight down";
  if (std::abs(elev) < 10) return "level";
  return fmt::format("{:.0f}° {} level", std::abs(elev), elev > 0 ? "above" : "below");
}

}  // namespace

std::string glue_advice(const std::vector<std::string>& neighbours) {
  if (neighbours.empty()) return "it is a separate part of the model, whole in this piece: set it where it sits on the model, glued there if it does not stay";
  std::string names;
  for (std::size_t k = 0; k < neighbours.size(); ++k)
    names += (k == 0 ? "" : k + 1 == neighbours.size() ? " and " : ", ") + neighbours[k];
  return "glue it to its neighbours (" + names + ")";
}

std::vector<int> frame_layers(const Frame& frame, const Eigen::Vector3d& up) {
  const int n = static_cast<int>(frame.balls.size());
  std::vector<int> layer(static_cast<std::size_t>(n), -1);
  std::vector<std::vector<int>> nbr(static_cast<std::size_t>(n));
  for (const Strut& s : frame.struts) {
    nbr[static_cast<std::size_t>(s.ball_a)].push_back(s.ball_b);
    nbr[static_cast<std::size_t>(s.ball_b)].push_back(s.ball_a);
  }
  for (;;) {  // one breadth-first pass per connected part, each from its lowest ball
    int start = -1;
    double lo = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      if (layer[static_cast<std::size_t>(i)] < 0 && frame.ball_mm(i).dot(up) < lo) lo = frame.ball_mm(i).dot(up), start = i;
    if (start < 0) break;
    std::deque<int> q{start};
    layer[static_cast<std::size_t>(start)] = 0;
    while (!q.empty()) {
      const int b = q.front();
      q.pop_front();
      for (int c : nbr[static_cast<std::size_t>(b)])
        if (layer[static_cast<std::size_t>(c)] < 0) layer[static_cast<std::size_t>(c)] = layer[static_cast<std::size_t>(b)] + 1, q.push_back(c);
    }
  }
  return layer;
}

nlohmann::json assembly_json(const AssemblyDoc& doc) {
  const Frame& f = *doc.frame;
  const auto& pieces = *doc.pieces;
  const AssemblyOrder& ord = *doc.order;
  const std::vector<int> layer = frame_layers(f, doc.up);
  nlohmann::json order = nlohmann::json::array(), list = nlohmann::json::array(), unplaced = nlohmann::json::array();
  for (int i : ord.order) order.push_back(pieces[static_cast<std::size_t>(i)].name);
  for (int i : ord.unplaced) unplaced.push_back(pieces[static_cast<std::size_t>(i)].name);
  nlohmann::json unplaced_steps = nlohmann::json::array();
  for (const std::vector<int>& st : ord.unplaced_steps) {
    nlohmann::json names = nlohmann::json::array();
    for (int i : st) names.push_back(pieces[static_cast<std::size_t>(i)].name);
    unplaced_steps.push_back(names);
  }
  std::vector<int> step(pieces.size(), -1), sub(pieces.size(), -1);
  for (std::size_t k = 0; k < ord.order.size(); ++k) step[static_cast<std::size_t>(ord.order[k])] = static_cast<int>(k + 1);
  nlohmann::json subs = nlohmann::json::array();
  for (std::size_t k = 0; k < ord.subassemblies.size(); ++k) {
    const Subassembly& s = ord.subassemblies[k];
    nlohmann::json names = nlohmann::json::array(), joins = nlohmann::json::array();
    for (int p : s.pieces) names.push_back(pieces[static_cast<std::size_t>(p)].name), sub[static_cast<std::size_t>(p)] = static_cast<int>(k + 1);
    for (const Eigen::Vector3d& d : s.join_direction) joins.push_back(vec(d));
    subs.push_back({{"pieces", names}, {"join_directions", joins}});
  }
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const PrintedPiece& p = pieces[i];
    nlohmann::json pegs = nlohmann::json::array();
    for (const Peg& g : p.connectors.pegs)
      pegs.push_back({{"ball", g.ball},
                      {"hole", g.hole},
                      {"color", color_name(g.color)},
                      {"length_mm", g.length_mm},
                      {"root_mm", g.root_mm},
                      {"landing_mm", vec(g.landing_mm)},
                      {"landing_angle_deg", g.landing_angle_deg},
                      {"ball_mm", vec(f.ball_mm(g.ball))},
                      {"ball_layer", layer[static_cast<std::size_t>(g.ball)]}});
    nlohmann::json before = nlohmann::json::array();
    for (const auto& [a, b] : ord.before)
      if (b == static_cast<int>(i)) before.push_back(pieces[static_cast<std::size_t>(a)].name);
    list.push_back({{"name", p.name},
                    {"step", step[i]},
                    {"direction", vec(p.connectors.direction)},
                    {"direction_hole", p.connectors.direction_index >= 0 && p.connectors.direction_index < kHoleCount ? nlohmann::json(p.connectors.direction_index)
                                                                                                                  : nlohmann::json(nullptr)},
                    {"subassembly", sub[i] > 0 ? nlohmann::json(sub[i]) : nlohmann::json(nullptr)},
                    {"pegs", pegs},
                    {"after", before},
                    {"peg_angle_to_printer_z_deg", p.peg_angle_deg},
                    {"problem", p.connectors.problem},
                    {"neighbours", p.neighbours}});
  }
  nlohmann::json layers = nlohmann::json::array();
  for (int b = 0; b < static_cast<int>(f.balls.size()); ++b) {
    const int l = layer[static_cast<std::size_t>(b)];
    while (static_cast<int>(layers.size()) <= l) layers.push_back(nlohmann::json::array());
    layers[static_cast<std::size_t>(l)].push_back(b);
  }
  return {{"format", "zomefab-assembly"},
          {"version", 1},
          {"up", vec(doc.up)},
          {"complete", ord.complete()},
          {"order", order},
          {"unplaced", unplaced},
          {"unplaced_steps", unplaced_steps},
          {"subassemblies", subs},
          {"frame_layers", layers},
          {"peg_shape",
           {{"clearance_mm", doc.peg_shape.clearance_mm},
            {"nub_length_mm", doc.peg_shape.nub_length_mm},
            {"chamfer_mm", doc.peg_shape.chamfer_mm},
            {"ball_gap_mm", doc.peg_shape.ball_gap_mm},
            {"boss_scale", doc.peg_shape.boss_scale},
            {"boss_length_mm", doc.peg_shape.boss_length_mm},
            {"sink_mm", doc.peg_shape.sink_mm}}},
          {"pieces", list}};
}

std::string assembly_markdown(const AssemblyDoc& doc) {
  const Frame& f = *doc.frame;
  const auto& pieces = *doc.pieces;
  const AssemblyOrder& ord = *doc.order;
  const std::vector<int> layer = frame_layers(f, doc.up);
  int layers = 0;
  for (int l : layer) layers = std::max(layers, l + 1);
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "# Assembling {}\n\n", doc.model_name.empty() ? std::string("the model") : doc.model_name);
  fmt::format_to(it,
                 "{} balls, {} struts, {} printed pieces. Open `frame.vZome` in vZome to see the frame; "
                 "`assembled.3mf` shows the pieces in place.\n\n",
                 f.balls.size(), f.struts.size(), pieces.size());
  fmt::format_to(it, "## 1. The frame, in {} layers\n\n", layers);
  int lowest = 0;
  for (int b = 0; b < static_cast<int>(f.balls.size()); ++b)
    if (layer[static_cast<std::size_t>(b)] == 0) {
      lowest = b;
      break;
    }
  fmt::format_to(it,
                 "Start from ball {} (layer 0), the lowest ball (the model's up is ({:.2f}, {:.2f}, {:.2f})). "
                 "Each later layer's balls hang one strut off the layer before. Positions are millimetres in "
                 "the model's frame (the same as `model.stl`), measured from ball {}.\n\n",
                 lowest, doc.up.x(), doc.up.y(), doc.up.z(), lowest);
  const Eigen::Vector3d origin = f.balls.empty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : f.ball_mm(lowest);
  std::vector<std::vector<std::string>> ball_struts(f.balls.size());
  for (const Strut& s : f.struts) {
    ball_struts[static_cast<std::size_t>(s.ball_a)].push_back(fmt::format("{} to ball {}", s.part_name(), s.ball_b));
    ball_struts[static_cast<std::size_t>(s.ball_b)].push_back(fmt::format("{} to ball {}", s.part_name(), s.ball_a));
  }
  fmt::format_to(it, "| layer | balls |\n|---|---|\n");
  for (int l = 0; l < layers; ++l) {
    std::string list;
    for (int b = 0; b < static_cast<int>(f.balls.size()); ++b)
      if (layer[static_cast<std::size_t>(b)] == l) list += fmt::format("{}{}", list.empty() ? "" : ", ", b);
    fmt::format_to(it, "| {} | {} |\n", l, list);
  }
  fmt::format_to(it, "\n## 2. The pieces, in this order\n\n");
  fmt::format_to(it,
                 "Each piece's pegs are parallel: hold the piece so its pegs line up with their holes and push "
                 "it straight in along them. The order was checked in geometry: every piece listed here slides on "
                 "without touching the frame or a piece already on (a subassembly's pieces, glued to each other "
                 "first, go on together).\n\n");
  const auto piece_block = [&](int i, const std::string& title, bool placed, const char* heading = "###") {
    const PrintedPiece& p = pieces[static_cast<std::size_t>(i)];
    fmt::format_to(it, "{} {}\n\n", heading, title);
    fmt::format_to(it, "![{0}: the frame seen from where it comes in, its pegs' balls ringed](views/{0}.svg)\n\n", p.name);
    const Eigen::Vector3d tips = -p.connectors.direction;
    if (p.connectors.pegs.empty()) {
      fmt::format_to(it, "No pegs{}: {}.", p.connectors.problem.empty() ? "" : " (" + p.connectors.problem + ")", glue_advice(p.neighbours));
      if (p.connectors.direction_index >= 0)
        fmt::format_to(it, " Put it on moving {} (towards ({:.3f}, {:.3f}, {:.3f})){}.", direction_words(tips, doc.up), tips.x(), tips.y(), tips.z(),
                       placed ? ": that way it passes the frame and the pieces before it" : ": that way it passes the frame");
      else
        fmt::format_to(it, " No straight way in misses the frame: it goes on last, worked past the struts by hand (unchecked).");
      fmt::format_to(it, "\n\n");
      return;
    }
    fmt::format_to(it, "The pegs' tips point {} (towards ({:.3f}, {:.3f}, {:.3f})): push the piece that way onto the frame.\n\n",
                   direction_words(tips, doc.up), tips.x(), tips.y(), tips.z());
    fmt::format_to(it, "| peg | into ball | ball layer | ball at (mm, from ball {}) | hole | length (mm) | the ball's struts |\n|---|---|---|---|---|---|---|\n",
                   lowest);
    int k = 0;
    for (const Peg& g : p.connectors.pegs) {
      const Eigen::Vector3d at = f.ball_mm(g.ball) - origin;
      std::string struts;
      for (const auto& s : ball_struts[static_cast<std::size_t>(g.ball)]) struts += (struts.empty() ? "" : ", ") + s;
      fmt::format_to(it, "| {} | {} | {} | ({:.0f}, {:.0f}, {:.0f}) | {} | {:.1f} | {} |\n", ++k, g.ball, layer[static_cast<std::size_t>(g.ball)],
                     at.x(), at.y(), at.z(), color_name(g.color), g.length_mm, struts);
    }
    if (!p.connectors.problem.empty()) fmt::format_to(it, "\nNote: {}.\n", p.connectors.problem);
    fmt::format_to(it, "\n");
  };
  // A subassembly: glued together at the table first, then pushed on as one.
  std::vector<int> sub(pieces.size(), -1), sub_index(pieces.size(), -1);
  for (std::size_t k = 0; k < ord.subassemblies.size(); ++k)
    for (std::size_t m = 0; m < ord.subassemblies[k].pieces.size(); ++m)
      sub[static_cast<std::size_t>(ord.subassemblies[k].pieces[m])] = static_cast<int>(k), sub_index[static_cast<std::size_t>(ord.subassemblies[k].pieces[m])] = static_cast<int>(m);
  int step = 0;
  for (int i : ord.order) {
    const auto ui = static_cast<std::size_t>(i);
    if (sub[ui] >= 0 && sub_index[ui] == 0) {
      const Subassembly& s = ord.subassemblies[static_cast<std::size_t>(sub[ui])];
      std::string names;
      for (int p : s.pieces) names += (names.empty() ? "" : ", ") + pieces[static_cast<std::size_t>(p)].name;
      fmt::format_to(it, "### Steps {}-{}: glue {} together first\n\n", step + 1, step + static_cast<int>(s.pieces.size()), names);
      fmt::format_to(it,
                     "Each of these, pushed on alone, would run into another: glue them to each other off the frame, "
                     "then push them on together (all their pegs are parallel).\n\n");
      for (std::size_t m = 1; m < s.pieces.size(); ++m) {
        const Eigen::Vector3d toward = -s.join_direction[m - 1];
        fmt::format_to(it, "- Slide {} onto {} moving {} (towards ({:.3f}, {:.3f}, {:.3f})) and glue it.\n",
                       pieces[static_cast<std::size_t>(s.pieces[m])].name, m == 1 ? pieces[static_cast<std::size_t>(s.pieces[0])].name : std::string("them"),
                       direction_words(toward, doc.up), toward.x(), toward.y(), toward.z());
      }
      fmt::format_to(it, "\n");
    }
    piece_block(i, fmt::format("Step {}: {}{}", ++step, pieces[ui].name, sub[ui] >= 0 ? fmt::format(" (subassembly {})", sub[ui] + 1) : ""), true);
  }
  if (!ord.unplaced.empty()) {
    fmt::format_to(it, "## 3. The pieces left over, in this order\n\n");
    fmt::format_to(it,
                   "No order was found in which these slide on one at a time: some of them stand in each other's way "
                   "along their cuts. They still go on in the steps below, after all of the above: the pieces of a step "
                   "that names several block each other, so bring them up together and ease them home past each other "
                   "(or glue them to each other first where their pegs allow). Checked in geometry: every piece of a "
                   "step passes the frame and every piece of the earlier steps; only a step's own pieces meet.\n\n");
    std::vector<char> stepped(pieces.size(), 0);
    for (const std::vector<int>& st : ord.unplaced_steps) {
      std::string names;
      for (int p : st) names += (names.empty() ? "" : ", ") + pieces[static_cast<std::size_t>(p)].name, stepped[static_cast<std::size_t>(p)] = 1;
      ++step;
      if (st.size() == 1) {
        piece_block(st.front(), fmt::format("Step {}: {}", step, names), true);
        continue;
      }
      fmt::format_to(it, "### Step {}: {} together\n\n", step, names);
      for (int p : st) piece_block(p, pieces[static_cast<std::size_t>(p)].name, true, "####");
    }
    // Pieces no step holds (no direction free of the frame, or an order from before the steps):
    // as they are.
    for (int i : ord.unplaced)
      if (!stepped[static_cast<std::size_t>(i)]) piece_block(i, pieces[static_cast<std::size_t>(i)].name, false);
  }
  return fmt::to_string(out);
}

}  // namespace zomefab
