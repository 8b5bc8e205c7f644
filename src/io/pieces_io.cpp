// Writers of the pieces' files: STL per piece (print orientation), pieces.json. The assembled
// 3MF: three_mf.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "zomefab/io.hpp"
#include "zomefab/pieces_io.hpp"

namespace zomefab {

namespace {

bool valid_triangle(const TriangleMesh& m, const std::array<int, 3>& t) {
  const auto n = static_cast<long long>(m.vertices.size());
  for (int i : t)
    if (i < 0 || i >= n) return false;
  return true;
}

struct MeshFigures {
  double volume = 0, area = 0;
  Eigen::AlignedBox3d box;
};

MeshFigures figures(const TriangleMesh& m) {
  MeshFigures f;
  for (const auto& t : m.triangles) {
    if (!valid_triangle(m, t)) continue;
    const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = m.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = m.vertices[static_cast<std::size_t>(t[2])];
    f.volume += a.dot(b.cross(c)) / 6.0;
    f.area += 0.5 * (b - a).cross(c - a).norm();
    f.box.extend(a);
    f.box.extend(b);
    f.box.extend(c);
  }
  return f;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json box_json(const Eigen::AlignedBox3d& b) {
  if (b.isEmpty()) return {{"min", nullptr}, {"max", nullptr}};
  return {{"min", vec(b.min())}, {"max", vec(b.max())}};
}

}  // namespace

std::string piece_name(int index, int count) {
  return count > 99 ? fmt::format("piece_{:03d}", index + 1) : fmt::format("piece_{:02d}", index + 1);
}

std::string piece_file(const PrintedPiece& piece) { return "pieces/" + piece.name + ".stl"; }

std::string piece_stl(const PrintedPiece& piece) {
  const std::string header = "zomefab " + piece.name + " (print orientation)";
  return piece.printed.triangles.empty() ? stl_binary(transformed(piece.assembled, piece.print), header)
                                         : stl_binary(piece.printed, header);
}

nlohmann::json pieces_json(const std::vector<PrintedPiece>& pieces, const PiecesSummary& summary) {
  nlohmann::json list = nlohmann::json::array();
  double total = 0;
  int fitting = 0;
  const Eigen::Vector3d build = summary.printer.build_mm;
  for (const PrintedPiece& p : pieces) {
    const MeshFigures asm_fig = figures(p.assembled);
    const MeshFigures print_fig = figures(p.printed.triangles.empty() ? transformed(p.assembled, p.print) : p.printed);
    const double volume = p.volume_mm3 > 0 ? p.volume_mm3 : asm_fig.volume;
    total += volume;
    // `fits` is what the STL really does (the check `zomefab validate` makes), not a promise.
    constexpr double kTol = 1e-3;
    const bool fits = !print_fig.box.isEmpty() && (print_fig.box.min().array() >= -kTol).all() &&
                      (print_fig.box.max().array() <= build.array() + kTol).all();
    if (fits) ++fitting;
    nlohmann::json rot = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) rot.push_back({p.print.rotation(r, 0), p.print.rotation(r, 1), p.print.rotation(r, 2)});
    list.push_back({
        {"name", p.name},
        {"file", piece_file(p)},
        {"label", p.label},
        {"ball", p.landing.ball},
        {"hole", p.landing.hole},
        {"landing_point_mm", vec(p.landing.point)},
        {"landing_normal", vec(p.landing.normal)},
        {"peg_reach_mm", p.landing.reach_mm},
        {"volume_mm3", volume},
        {"outer_area_mm2", p.outer_area_mm2},
        {"surface_area_mm2", asm_fig.area},
        {"triangles", p.assembled.triangles.size()},
        {"bbox_mm", box_json(asm_fig.box)},
        {"extent_mm", print_fig.box.isEmpty() ? vec(Eigen::Vector3d::Zero()) : vec(print_fig.box.sizes())},
        {"orientation",
         {{"rotation", rot},
          {"translation_mm", vec(p.print.translation)},
          {"note", "printer_mm = rotation * assembled_mm + translation_mm"}}},
        {"support_area_mm2", p.print.support_area_mm2},
        {"fits", fits},
        {"pegs", p.connectors.pegs.size()},
        {"pegs_volume_mm3", p.pegs_volume_mm3},
        {"direction", vec(p.connectors.direction)},
        {"peg_angle_to_printer_z_deg", p.peg_angle_deg},
        {"pegs_support_area_mm2", p.pegs_support_area_mm2},
    });
  }
  return {
      {"format", "zomefab-pieces"},
      {"version", 1},
      {"printer", {{"name", summary.printer.name}, {"build_mm", vec(summary.printer.build_mm)}}},
      {"summary",
       {{"pieces", pieces.size()},
        {"pieces_fitting", fitting},
        {"thickness_mm", summary.thickness_mm},
        {"kerf_mm", summary.kerf_mm},
        {"voxel_mm", summary.voxel_mm},
        {"model_volume_mm3", summary.model_volume_mm3},
        {"shell_volume_mm3", summary.shell_volume_mm3},
        {"kerf_volume_mm3", summary.kerf_volume_mm3},
        {"pegs_volume_mm3", summary.pegs_volume_mm3},
        {"pegs", [&] {
           std::size_t n = 0;
           for (const PrintedPiece& p : pieces) n += p.connectors.pegs.size();
           return n;
         }()},
        {"pieces_volume_mm3", total},
        {"outer_hausdorff_mm", summary.outer_hausdorff_mm}}},
      {"pieces", list},
  };
}

}  // namespace zomefab
