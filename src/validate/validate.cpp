#include "zomefab/free_region.hpp"
#include "zomefab/validate.hpp"

#include <fmt/format.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "zomefab/collision.hpp"
#include "zomefab/io.hpp"
#include "mesh/cgal_intersect.hpp"
#include "validate/assembly_checks.hpp"
#include "validate/plate_checks.hpp"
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
    if (checks.parts && checks.parts->parts() > 1) {
      // One connected piece per separate part of the model, none with two: balls in one part
      // that no strut path joins.
      const std::vector<int> piece = f.ball_components();
      std::map<int, std::set<int>> pieces_in_part;
      for (int i = 0; i < nb; ++i) pieces_in_part[checks.parts->part_of(f.ball_mm(i))].insert(piece[static_cast<std::size_t>(i)]);
      for (const auto& [part, roots] : pieces_in_part)
        if (roots.size() > 1)
          p.add("disconnected", part < 0 ? fmt::format("{} pieces of the frame are in no part of the model", roots.size())
                                         : fmt::format("the frame falls apart into {} pieces within part {} of the model", roots.size(), part + 1));
    } else if (c != 1) {
      p.add("disconnected", fmt::format("the frame falls apart into {} pieces", c));
    }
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

namespace {

// One piece of pieces.json as read back from its STL.
struct PieceUnderTest {
  std::string name, file;
  double listed_volume = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  bool orientation_ok = false;
  bool read = false;   // the STL was read and the orientation is a rotation: it can be placed
  bool solid = false;  // closed, manifold, oriented, outward: the solid tests are meaningful
  double volume = 0;
  bool measured = false;  // `volume` is the STL's (the file was read and has triangles)
  TriangleMesh assembled;  // brought back into model millimetres
  double pegs_volume = 0;  // pieces.json: what its pegs add to the shell's share
  std::vector<int> peg_balls;  // assembly.json: the balls its pegs plug into
  Eigen::AlignedBox3d box;
  std::vector<std::pair<std::string, std::string>> problems;  // (kind, text)
  std::vector<std::string> warnings;
};

Eigen::Vector3d json_vec3(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

std::string fmt_vec(const Eigen::Vector3d& v) { return fmt::format("({:.2f}, {:.2f}, {:.2f})", v.x(), v.y(), v.z()); }

// Reads and checks one piece's STL alone: the mesh, its volume, the build volume.
void check_piece_file(const std::filesystem::path& dir, const Eigen::Vector3d& build, const std::string& printer,
                      PieceUnderTest& p) {
  const auto add = [&](const char* kind, std::string text) { p.problems.emplace_back(kind, p.name + ": " + std::move(text)); };
  const std::filesystem::path rel(p.file);
  // The folder is checked, not the disk: a file outside it is not the folder's.
  const bool escapes = rel.is_absolute() || std::any_of(rel.begin(), rel.end(), [](const auto& c) { return c == ".."; });
  std::error_code ec;
  if (p.file.empty() || escapes) return add("piece files", fmt::format("file '{}' is not a path inside the folder", p.file));
  if (!std::filesystem::is_regular_file(dir / rel, ec)) return add("piece files", fmt::format("{} is missing", p.file));
  auto mesh = read_mesh(dir / rel);
  if (!mesh) return add("piece files", fmt::format("{} cannot be read: {}", p.file, mesh.error().message));
  const MeshReport r = analyze_mesh(*mesh);
  const auto edge = [](const std::vector<std::array<int, 2>>& ex) {
    return ex.empty() ? std::string() : fmt::format(", e.g. vertices {}-{}", ex.front()[0], ex.front()[1]);
  };
  bool solid = true;
  if (r.triangles == 0) {
    add("piece meshes", fmt::format("{} has no triangles", p.file));
    return;
  }
  if (!r.closed()) {
    add("piece meshes", fmt::format("{} is not closed: {} edges used by one triangle (a hole){}", p.file, r.open_edges,
                                    edge(r.open_edge_examples)));
    solid = false;
  }
  if (!r.manifold()) {
    add("piece meshes", fmt::format("{} is not manifold: {} edges, {} vertices{}", p.file, r.nonmanifold_edges,
                                    r.nonmanifold_vertices, edge(r.nonmanifold_edge_examples)));
    solid = false;
  }
  if (!r.consistently_oriented()) {
    add("piece meshes", fmt::format("{} is not consistently oriented: {} edges used twice in the same direction", p.file,
                                    r.misoriented_edges));
    solid = false;
  }
  if (!(r.signed_volume > 0)) {
    add("piece meshes", fmt::format("{} is wound inward or has no volume ({:.1f} mm³)", p.file, r.signed_volume));
    solid = false;
  }
  if (r.components != 1) add("piece meshes", fmt::format("{} has {} components, not one", p.file, r.components));
  if (solid) {
    // Crossing triangles make a slicer guess which side is inside (CGAL, exact predicates, on
    // the file's float coordinates).
    MeshReport crossing = r;
    check_self_intersections(*mesh, crossing);
    if (crossing.self_intersecting_pairs > 0) {
      const Eigen::Vector3d at = crossing.self_intersection_points.front();
      add("piece meshes", fmt::format("{} has {} self-intersecting triangle pair(s) (e.g. triangles {} and {} at {})", p.file,
                                      crossing.self_intersecting_pairs, crossing.self_intersection_examples.front()[0],
                                      crossing.self_intersection_examples.front()[1], fmt_vec(at)));
    }
  }
  p.volume = r.signed_volume;
  p.measured = true;
  if (!(p.listed_volume > 0))
    add("piece volumes", fmt::format("pieces.json lists volume_mm3 {} (not a positive volume)", p.listed_volume));
  else if (std::abs(r.signed_volume - p.listed_volume) > 0.005 * p.listed_volume)
    add("piece volumes", fmt::format("{} holds {:.1f} mm³ but pieces.json says {:.1f} mm³ ({:+.2f} %, 0.5 % allowed)", p.file,
                                     r.signed_volume, p.listed_volume, 100 * (r.signed_volume / p.listed_volume - 1)));
  // The STL is in print orientation: it must lie in [0, W] x [0, D] x [0, H].
  constexpr double kTol = 1e-3;
  if ((r.bbox.min().array() < -kTol).any() || (r.bbox.max().array() > build.array() + kTol).any())
    add("build volume", fmt::format("{} does not fit the build volume of {} ({:.0f} x {:.0f} x {:.0f} mm): it spans {} to {} mm",
                                    p.file, printer, build.x(), build.y(), build.z(), fmt_vec(r.bbox.min()),
                                    fmt_vec(r.bbox.max())));
  if (!p.orientation_ok) return;
  // printer = R * assembled + t, so assembled = Rᵀ (printer - t).
  p.assembled = std::move(*mesh);
  for (auto& v : p.assembled.vertices) {
    v = p.rotation.transpose() * (v - p.translation);
    p.box.extend(v);
  }
  p.read = true;
  p.solid = solid;
}

// Whether the segment [a, b] comes nearer the piece's surface than r. Distances are exact (CGAL
// AABB tree); between samples 0.5 mm apart the distance is bounded below by the 1-Lipschitz bound
// (d0 + d1 - h) / 2, and intervals that bound cannot clear are bisected down to 0.01 mm: so an
// intrusion deeper than 0.01 mm is never missed. The nearest distance found goes to `nearest`.
bool segment_nearer(const SurfaceDistance& sd, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, double& nearest) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.5)));
  struct Span {
    double t0, t1, d0, d1;
  };
  std::vector<Span> stack;
  const auto at = [&](double t) { return sd.unsigned_distance(a + t * (b - a)); };
  double prev = at(0);
  nearest = prev;
  if (prev < r) return true;
  for (int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / n, d = at(t);
    nearest = std::min(nearest, d);
    if (d < r) return true;
    stack.push_back({static_cast<double>(i - 1) / n, t, prev, d});
    prev = d;
  }
  while (!stack.empty()) {
    const Span s = stack.back();
    stack.pop_back();
    const double h = (s.t1 - s.t0) * len;
    if ((s.d0 + s.d1 - h) / 2 >= r || h < 0.01) continue;
    const double tm = (s.t0 + s.t1) / 2, dm = at(tm);
    nearest = std::min(nearest, dm);
    if (dm < r) return true;
    stack.push_back({s.t0, tm, s.d0, dm});
    stack.push_back({tm, s.t1, dm, s.d1});
  }
  return false;
}

// Balls and struts against one piece (as assembled). Balls: the centre must be outside the
// piece and at least the ball radius from its surface. Struts: the axis (ball centre to ball
// centre) at least the strut radius from the surface; with both ends outside, that also keeps
// the axis out of the piece (to enter it the axis would cross the surface).
void check_piece_frame(const Frame& f, PieceUnderTest& p, int& tested) {
  const SurfaceDistance sd(p.assembled);
  // A ball a peg of this piece plugs into holds the nub: not an obstacle. Its struts leave it
  // beside the peg (as struts of one ball leave it beside each other): tested from 15 mm out.
  constexpr double kPegBallReach = 15.0;
  const auto peg_ball = [&](int b) { return std::find(p.peg_balls.begin(), p.peg_balls.end(), b) != p.peg_balls.end(); };
  for (int i = 0; i < static_cast<int>(f.balls.size()); ++i) {
    if (peg_ball(i)) continue;
    const PartShape s = ball_shape(f, i);
    if (p.box.exteriorDistance(s.a) > s.radius) continue;
    ++tested;
    const double d = sd.unsigned_distance(s.a);
    const bool inside = sd.inside(s.a);
    if (inside || d < s.radius)
      p.problems.emplace_back("frame overlaps",
                              fmt::format("{} overlaps ball {} at {} mm: its centre is {} {:.2f} mm from the piece's surface, "
                                          "the ball's radius is {:.2f} mm",
                                          p.name, i, fmt_vec(s.a), inside ? "inside the piece," : "outside the piece,", d, s.radius));
  }
  const int nb = static_cast<int>(f.balls.size());
  for (int k = 0; k < static_cast<int>(f.struts.size()); ++k) {
    const Strut& st = f.struts[static_cast<std::size_t>(k)];
    if (st.ball_a < 0 || st.ball_a >= nb || st.ball_b < 0 || st.ball_b >= nb) continue;  // reported by validate_frame
    PartShape s = strut_shape(f, k);
    const double len = (s.b - s.a).norm();
    const bool pa = peg_ball(st.ball_a), pb = peg_ball(st.ball_b);
    if ((pa ? kPegBallReach : 0) + (pb ? kPegBallReach : 0) >= len) continue;
    const Eigen::Vector3d u = (s.b - s.a) / len;
    if (pa) s.a += kPegBallReach * u;
    if (pb) s.b -= kPegBallReach * u;
    Eigen::AlignedBox3d sb(s.a.cwiseMin(s.b), s.a.cwiseMax(s.b));
    sb.min().array() -= s.radius;
    sb.max().array() += s.radius;
    if (!sb.intersects(p.box)) continue;
    ++tested;
    double nearest = 0;
    if (segment_nearer(sd, s.a, s.b, s.radius, nearest))
      p.problems.emplace_back("frame overlaps",
                              fmt::format("{} overlaps strut {} ({}, balls {}-{}): its axis comes {:.2f} mm near the piece, "
                                          "the strut's radius is {:.2f} mm",
                                          p.name, k, st.part_name(), st.ball_a, st.ball_b, nearest, s.radius));
  }
}

// The pieces of DIR/pieces.json, checked file by file, pair by pair and against the frame.
// `stl_volumes` gets each STL's volume as read, by file (the plates' check compares with them).
void check_pieces(const std::filesystem::path& dir, const Frame& f, ValidationReport& rep, const ProgressFn& progress,
                  std::map<std::string, double>& stl_volumes) {
  const auto start = std::chrono::steady_clock::now();
  Problems problems(rep.problems, 50);
  const auto text = read_text_file(dir / "pieces.json");
  if (!text) return problems.add("pieces.json", "pieces.json: " + text.error().message);
  std::vector<PieceUnderTest> pieces;
  Eigen::Vector3d build;
  std::string printer;
  double shell_volume = 0, kerf_volume = 0;
  int listed_pegs = 0;
  try {
    const auto j = nlohmann::json::parse(*text);
    if (j.value("format", std::string()) != "zomefab-pieces")
      return problems.add("pieces.json", "pieces.json: \"format\" is not \"zomefab-pieces\"");
    printer = j.at("printer").value("name", std::string("printer"));
    build = json_vec3(j.at("printer").at("build_mm"));
    shell_volume = j.at("summary").at("shell_volume_mm3").get<double>();
    kerf_volume = j.at("summary").value("kerf_volume_mm3", 0.0);
    listed_pegs = j.at("summary").value("pegs", 0);
    for (const auto& jp : j.at("pieces")) {
      PieceUnderTest p;
      p.name = jp.at("name").get<std::string>();
      p.file = jp.at("file").get<std::string>();
      p.listed_volume = jp.at("volume_mm3").get<double>();
      p.pegs_volume = jp.value("pegs_volume_mm3", 0.0);
      const auto& o = jp.at("orientation");
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) p.rotation(r, c) = o.at("rotation").at(r).at(c).get<double>();
      p.translation = json_vec3(o.at("translation_mm"));
      pieces.push_back(std::move(p));
    }
  } catch (const std::exception& e) {
    return problems.add("pieces.json", fmt::format("pieces.json is malformed: {}", e.what()));
  }
  rep.pieces = static_cast<int>(pieces.size());
  if (pieces.empty()) problems.add("pieces.json", "pieces.json lists no pieces");
  for (PieceUnderTest& p : pieces) {
    const double err = (p.rotation.transpose() * p.rotation - Eigen::Matrix3d::Identity()).norm();
    p.orientation_ok = err < 1e-6 && p.rotation.determinant() > 0 && p.translation.allFinite();
    if (!p.orientation_ok)
      problems.add("piece orientations", fmt::format("{}: the orientation in pieces.json is not a rotation (|RᵀR - I| = {:.2g}, det {:.3f})",
                                                    p.name, err, p.rotation.determinant()));
  }
  {
    std::set<std::string> names, files;
    for (const PieceUnderTest& p : pieces) {
      if (!names.insert(p.name).second) problems.add("pieces.json", fmt::format("pieces.json lists {} twice", p.name));
      if (!files.insert(p.file).second) problems.add("pieces.json", fmt::format("pieces.json lists the file {} twice", p.file));
    }
  }

  // Each file alone (reading and analysing dominate: one task per piece).
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
    check_piece_file(dir, build, printer, pieces[i]);
    report(progress, "validating: pieces", static_cast<double>(++done) / static_cast<double>(pieces.size()));
  });

  // The volumes add up (the measured ones where the file was read, else the listed ones).
  double total = 0;
  for (const PieceUnderTest& p : pieces) total += (p.read || p.volume != 0 ? p.volume : p.listed_volume) - p.pegs_volume;
  if (!(shell_volume > 0))
    problems.add("piece volumes", "pieces.json: summary.shell_volume_mm3 is not a positive volume");
  else if (!(kerf_volume >= 0 && kerf_volume < 0.1 * shell_volume))
    problems.add("piece volumes", "pieces.json: summary.kerf_volume_mm3 is not between 0 and 10 % of the shell");
  else if (std::abs(total + kerf_volume - shell_volume) > 0.01 * shell_volume)
    // The kerf between neighbours is removed on purpose; the rest must be the shell's.
    problems.add("piece volumes", fmt::format("the pieces' volumes add up to {:.1f} mm³; with the kerf's {:.1f} mm³ that is {:+.2f} % of the shell's {:.1f} mm³ (1 % allowed)",
                                              total, kerf_volume, 100 * ((total + kerf_volume) / shell_volume - 1), shell_volume));

  // Pairs of pieces as assembled, pruned by their boxes; each surviving pair is an exact test.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    for (std::size_t j = i + 1; j < pieces.size(); ++j)
      if (pieces[i].read && pieces[j].read && pieces[i].box.intersects(pieces[j].box)) pairs.emplace_back(i, j);
  std::vector<char> overlap(pairs.size(), 0);
  done = 0;
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
    overlap[k] = solids_intersect(pieces[pairs[k].first].assembled, pieces[pairs[k].second].assembled) ? 1 : 0;
    report(progress, "validating: piece pairs", static_cast<double>(++done) / static_cast<double>(pairs.size()));
  });
  rep.checked_piece_pairs = static_cast<int>(pairs.size());

  // The pegs and the order (assembly.json), read before the frame check, which leaves a peg's
  // ball to the peg checks.
  // A folder of pieces without pegs (pieces.json lists none and there is no assembly.json) is
  // checked as pieces alone.
  std::error_code aec;
  const bool want_assembly = listed_pegs > 0 || std::filesystem::exists(dir / "assembly.json", aec);
  auto assembly = want_assembly ? read_assembly(dir) : Result<ListedAssembly>(make_error(ErrorCode::kIo, "no pegs"));
  if (want_assembly && !assembly) problems.add("assembly", assembly.error().message);
  if (assembly)
    for (PieceUnderTest& p : pieces)
      if (const auto it = assembly->pieces.find(p.name); it != assembly->pieces.end())
        for (const ListedPeg& g : it->second.pegs) p.peg_balls.push_back(g.ball);

  // Against the frame, one task per piece (each builds its own distance tree).
  std::vector<int> tested(pieces.size(), 0);
  done = 0;
  tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
    if (pieces[i].read) check_piece_frame(f, pieces[i], tested[i]);
    report(progress, "validating: pieces against the frame", static_cast<double>(++done) / static_cast<double>(pieces.size()));
  });
  for (int t : tested) rep.checked_frame_parts += t;
  if (assembly) {
    std::vector<AssembledPiece> placed;
    for (const PieceUnderTest& p : pieces) placed.push_back({p.name, p.read ? &p.assembled : nullptr});
    const AssemblyCheckCounts c = check_assembly(
        f, *assembly, placed, [&](const std::string& kind, const std::string& text) { problems.add(kind, text); },
        [&](const std::string& text) { rep.warnings.push_back(text); });
    rep.pegs = c.pegs;
    rep.checked_sweeps = c.sweeps;
  }

  for (const PieceUnderTest& p : pieces) {
    if (p.measured) stl_volumes.emplace(p.file, p.volume);
    for (const auto& [kind, msg] : p.problems) problems.add(kind, msg);
    for (const auto& w : p.warnings) rep.warnings.push_back(w);
  }
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (overlap[k])
      problems.add("piece overlaps", fmt::format("pieces {} and {} overlap as assembled (their surfaces cross, touch, or one holds the other)",
                                                 pieces[pairs[k].first].name, pieces[pairs[k].second].name));
  problems.finish();
  rep.pieces_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Result<ValidationReport> validate_folder(const std::filesystem::path& dir, const ProgressFn& progress) {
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
  const PartLocator parts(outward);
  FrameChecks frame_checks;
  frame_checks.parts = &parts;

  ValidationReport rep = validate_frame(f, &surface, frame_checks);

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
  if (fs::exists(dir / "pieces.json", ec)) {
    std::map<std::string, double> stl_volumes;
    check_pieces(dir, f, rep, progress, stl_volumes);
    check_plates(dir, stl_volumes, rep.problems, rep.warnings);
  }
  return rep;
}

}  // namespace zomefab
