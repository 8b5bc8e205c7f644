// Writers of the pieces' files: STL per piece (print orientation), pieces.json, assembled 3MF.
// The 3MF is a zip (OPC package) written in memory with libzip.
#include <fmt/format.h>
#include <zip.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>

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

// Distinct, well separated colours (golden-ratio steps of hue) so neighbouring pieces differ.
std::string piece_colour(int i) {
  const double h = std::fmod(0.13 + 0.618033988749895 * i, 1.0) * 6.0;
  const double s = 0.55, v = 0.92;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  const auto byte = [](double x) { return std::clamp(static_cast<int>(std::lround(x * 255)), 0, 255); };
  return fmt::format("#{:02X}{:02X}{:02X}", byte(r), byte(g), byte(b));
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

std::string model_xml(const std::vector<PrintedPiece>& pieces) {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it,
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<model unit=\"millimeter\" xml:lang=\"en-US\" "
                 "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n"
                 " <metadata name=\"Application\">ZomeFab</metadata>\n"
                 " <resources>\n  <basematerials id=\"1\">\n");
  for (std::size_t i = 0; i < pieces.size(); ++i)
    fmt::format_to(it, "   <base name=\"{}\" displaycolor=\"{}\"/>\n", xml_escape(pieces[i].name), piece_colour(static_cast<int>(i)));
  fmt::format_to(it, "  </basematerials>\n");
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const TriangleMesh& m = pieces[i].assembled;
    fmt::format_to(it, "  <object id=\"{}\" type=\"model\" name=\"{}\" pid=\"1\" pindex=\"{}\">\n   <mesh>\n    <vertices>\n", i + 2,
                   xml_escape(pieces[i].name), i);
    for (const auto& v : m.vertices) fmt::format_to(it, "     <vertex x=\"{:.5f}\" y=\"{:.5f}\" z=\"{:.5f}\"/>\n", v.x(), v.y(), v.z());
    fmt::format_to(it, "    </vertices>\n    <triangles>\n");
    // 3MF forbids triangles with a repeated or missing vertex: they are left out.
    for (const auto& t : m.triangles)
      if (valid_triangle(m, t) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        fmt::format_to(it, "     <triangle v1=\"{}\" v2=\"{}\" v3=\"{}\"/>\n", t[0], t[1], t[2]);
    fmt::format_to(it, "    </triangles>\n   </mesh>\n  </object>\n");
  }
  fmt::format_to(it, " </resources>\n <build>\n");
  for (std::size_t i = 0; i < pieces.size(); ++i) fmt::format_to(it, "  <item objectid=\"{}\"/>\n", i + 2);
  fmt::format_to(it, " </build>\n</model>\n");
  return fmt::to_string(out);
}

constexpr const char* kContentTypes =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">\n"
    " <Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>\n"
    " <Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/>\n"
    "</Types>\n";

constexpr const char* kRels =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">\n"
    " <Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" "
    "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>\n"
    "</Relationships>\n";

// Owns a zip_source so that every early return frees it.
struct SourceGuard {
  zip_source_t* s = nullptr;
  ~SourceGuard() {
    if (s) zip_source_free(s);
  }
};

}  // namespace

std::string piece_name(int index, int count) {
  return count > 99 ? fmt::format("piece_{:03d}", index + 1) : fmt::format("piece_{:02d}", index + 1);
}

std::string piece_file(const PrintedPiece& piece) { return "pieces/" + piece.name + ".stl"; }

std::string piece_stl(const PrintedPiece& piece) {
  return stl_binary(transformed(piece.assembled, piece.print), "zomefab " + piece.name + " (print orientation)");
}

nlohmann::json pieces_json(const std::vector<PrintedPiece>& pieces, const PiecesSummary& summary) {
  nlohmann::json list = nlohmann::json::array();
  double total = 0;
  int fitting = 0;
  const Eigen::Vector3d build = summary.printer.build_mm;
  for (const PrintedPiece& p : pieces) {
    const MeshFigures asm_fig = figures(p.assembled);
    const MeshFigures print_fig = figures(transformed(p.assembled, p.print));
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

std::string assembled_3mf(const std::vector<PrintedPiece>& pieces) {
  const std::string model = model_xml(pieces);
  zip_error_t error;
  zip_error_init(&error);
  SourceGuard out;
  out.s = zip_source_buffer_create(nullptr, 0, 0, &error);
  if (!out.s) return {};
  zip_t* za = zip_open_from_source(out.s, ZIP_TRUNCATE, &error);
  if (!za) return {};
  zip_source_keep(out.s);  // the archive releases its reference on close; we read the bytes after
  // A fixed date (1980-01-02) instead of "now": the same pieces give the same file.
  constexpr std::time_t kFixedTime = 315619200;
  struct Entry {
    const char* name;
    const std::string* data;
    bool deflate;
  };
  const std::string types = kContentTypes, rels = kRels;
  bool ok = true;
  for (const Entry& e : {Entry{"[Content_Types].xml", &types, false}, Entry{"_rels/.rels", &rels, false},
                         Entry{"3D/3dmodel.model", &model, true}}) {
    zip_source_t* src = zip_source_buffer(za, e.data->data(), e.data->size(), 0);  // data outlives zip_close
    if (!src) {
      ok = false;
      break;
    }
    const zip_int64_t idx = zip_file_add(za, e.name, src, ZIP_FL_ENC_UTF_8);
    if (idx < 0) {
      zip_source_free(src);
      ok = false;
      break;
    }
    const auto i = static_cast<zip_uint64_t>(idx);
    if (zip_set_file_compression(za, i, e.deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE, e.deflate ? 6 : 0) != 0 ||
        zip_file_set_mtime(za, i, kFixedTime, 0) != 0) {
      ok = false;
      break;
    }
  }
  if (!ok) {
    zip_discard(za);
    return {};
  }
  if (zip_close(za) != 0) {
    zip_discard(za);
    return {};
  }
  std::string bytes;
  if (zip_source_open(out.s) != 0) return {};
  if (zip_source_seek(out.s, 0, SEEK_END) == 0) {
    const zip_int64_t size = zip_source_tell(out.s);
    if (size > 0 && zip_source_seek(out.s, 0, SEEK_SET) == 0) {
      bytes.resize(static_cast<std::size_t>(size));
      if (zip_source_read(out.s, bytes.data(), static_cast<zip_uint64_t>(size)) != size) bytes.clear();
    }
  }
  zip_source_close(out.s);
  return bytes;
}

}  // namespace zomefab
