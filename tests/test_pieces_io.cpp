// The pieces' files (STL per piece, pieces.json, assembled 3MF) and the validator's checks of
// them, on generated shapes: a hollow box shell cut by axis planes with a kerf, built on a grid
// (every piece a closed, outward solid), then turned by a generic rotation so that the boxes of
// neighbouring pieces overlap and the exact overlap test has work to do.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <pugixml.hpp>
#include <zip.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <unistd.h>

#include "mesh/cgal_intersect.hpp"
#include "shapes.hpp"
#include "zomefab/io.hpp"
#include "zomefab/pieces_io.hpp"
#include "zomefab/validate.hpp"

using namespace zomefab;
namespace fs = std::filesystem;

namespace {

// Grid coordinates from lo to hi through the cuts inside, no interval longer than `step`.
std::vector<double> breaks(double lo, double hi, std::vector<double> cuts, double step) {
  std::vector<double> b{lo};
  cuts.push_back(hi);
  std::sort(cuts.begin(), cuts.end());
  for (double c : cuts) {
    if (c <= b.back() + 1e-9 || c > hi) continue;
    const double from = b.back();
    const int n = std::max(1, static_cast<int>(std::ceil((c - from) / step - 1e-9)));
    for (int i = 1; i <= n; ++i) b.push_back(i == n ? c : from + (c - from) * i / n);
  }
  return b;
}

// The part inside [lo, hi] of the hollow box [0, L]³ minus (t, L - t)³, as the boundary of grid
// cells (outward quads between filled and empty cells, two triangles each). Closed, manifold.
TriangleMesh shell_piece(double L, double t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double step) {
  std::array<std::vector<double>, 3> g;
  for (int d = 0; d < 3; ++d) g[d] = breaks(lo[d], hi[d], {t, L - t}, step);
  const std::array<int, 3> n{static_cast<int>(g[0].size()), static_cast<int>(g[1].size()), static_cast<int>(g[2].size())};
  const auto filled = [&](std::array<int, 3> c) {
    for (int d = 0; d < 3; ++d)
      if (c[d] < 0 || c[d] >= n[d] - 1) return false;
    for (int d = 0; d < 3; ++d) {
      const double m = (g[d][c[d]] + g[d][c[d] + 1]) / 2;
      if (m < t || m > L - t) return true;
    }
    return false;
  };
  TriangleMesh m;
  std::vector<int> id(static_cast<std::size_t>(n[0]) * n[1] * n[2], -1);
  const auto vertex = [&](std::array<int, 3> v) {
    int& i = id[(static_cast<std::size_t>(v[2]) * n[1] + v[1]) * n[0] + v[0]];
    if (i < 0) {
      i = static_cast<int>(m.vertices.size());
      m.vertices.emplace_back(g[0][v[0]], g[1][v[1]], g[2][v[2]]);
    }
    return i;
  };
  for (int k = 0; k + 1 < n[2]; ++k)
    for (int j = 0; j + 1 < n[1]; ++j)
      for (int i = 0; i + 1 < n[0]; ++i) {
        const std::array<int, 3> c{i, j, k};
        if (!filled(c)) continue;
        for (int d = 0; d < 3; ++d)
          for (int s : {-1, 1}) {
            std::array<int, 3> nb = c;
            nb[d] += s;
            if (filled(nb)) continue;
            const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
            std::array<int, 4> q{};
            const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int corner = 0; corner < 4; ++corner) {
              std::array<int, 3> v = c;
              if (s > 0) v[d] += 1;
              v[e1] += uv[corner][0];
              v[e2] += uv[corner][1];
              q[s > 0 ? corner : 3 - corner] = vertex(v);  // e1 × e2 = +e_d: reversed on the - side
            }
            m.triangles.push_back({q[0], q[1], q[2]});
            m.triangles.push_back({q[0], q[2], q[3]});
          }
      }
  return m;
}

// A generic rotation, so that no face of the assembly is axis-aligned.
const Eigen::Matrix3d& turn() {
  static const Eigen::Matrix3d q = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return q;
}

TriangleMesh turned(TriangleMesh m) {
  for (auto& v : m.vertices) v = turn() * v;
  return m;
}

double volume_of(const TriangleMesh& m) { return analyze_mesh(m).signed_volume; }

bool mentions(const ValidationReport& r, const std::string& word) {
  for (const auto& p : r.problems)
    if (p.find(word) != std::string::npos) return true;
  return false;
}

std::string all(const ValidationReport& r) {
  std::string s;
  for (const auto& p : r.problems) s += p + "\n";
  return s.empty() ? "no problems" : s;
}

void write_file(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

// A B0 cube frame with its first ball at `at` (model mm before the turn), turned with the model.
Frame frame_at(const Eigen::Vector3d& at) {
  Frame f = test::make_cube_frame("B0");
  f.transform.rotation = turn();
  f.transform.translation = turn() * at;
  return f;
}

// The files validate_folder reads besides the pieces.
void write_frame_folder(const fs::path& dir, const TriangleMesh& model, const Frame& f) {
  write_file(dir / "frame.json", frame_to_json(f).dump(1));
  write_file(dir / "model.stl", stl_binary(model));
  write_file(dir / "frame.vZome", vzome_document(f));
  write_file(dir / "frame.vef", vef_document(f));
  const Bom bom = compute_bom(f);
  write_file(dir / "bom.csv", bom_csv(bom));
  write_file(dir / "bom.json", bom_json(bom).dump(1));
  write_file(dir / "preview.ply", preview_ply(f));
  write_file(dir / "report.json", "{}");
}

void write_pieces(const fs::path& dir, const std::vector<PrintedPiece>& pieces, const nlohmann::json& j) {
  for (const PrintedPiece& p : pieces) write_file(dir / piece_file(p), piece_stl(p));
  write_file(dir / "pieces.json", j.dump(1));
}

// Onto the bed without the search: undo the turn, then put the box corner at (2, 2, 0).
PrintOrientation simple_orientation(const TriangleMesh& assembled) {
  PrintOrientation o;
  o.rotation = turn().transpose();
  Eigen::AlignedBox3d b;
  for (const auto& v : assembled.vertices) b.extend(o.rotation * v);
  o.translation = Eigen::Vector3d(2, 2, 0) - b.min();
  o.extent_mm = b.sizes();
  o.fits = true;
  return o;
}

const Printer& ultimaker() { return printers().front(); }

// A 120 mm hollow box (2.5 mm shell) cut at x = 60 with a 0.2 mm kerf into two closed halves.
struct Halves {
  static constexpr double L = 120, t = 2.5, gap = 0.2;
  TriangleMesh model = turned(test::make_cube(L));
  Frame frame = frame_at({37, 37, 37});
  std::vector<PrintedPiece> pieces;
  PiecesSummary summary;
  fs::path dir;

  explicit Halves(const std::string& test_name, double b_from = L / 2 + gap / 2) {
    dir = fs::temp_directory_path() / fmt::format("zomefab-pieces-{}-{}", test_name, ::getpid());
    fs::remove_all(dir);
    add(shell_piece(L, t, {0, 0, 0}, {L / 2 - gap / 2, L, L}, 10.0));
    add(shell_piece(L, t, {b_from, 0, 0}, {L, L, L}, 10.0));
    summary.printer = ultimaker();
    summary.thickness_mm = t;
    summary.kerf_mm = gap;
    summary.voxel_mm = 0.5;
    summary.model_volume_mm3 = L * L * L;
    summary.shell_volume_mm3 = L * L * L - std::pow(L - 2 * t, 3);
  }
  ~Halves() { fs::remove_all(dir); }
  void add(const TriangleMesh& local) {
    PrintedPiece p;
    p.name = piece_name(static_cast<int>(pieces.size()), 2);
    p.label = static_cast<int>(pieces.size());
    p.landing = {static_cast<int>(pieces.size()), 3, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1), 40.0};
    p.assembled = turned(local);
    p.print = best_print_orientation(p.assembled, ultimaker());
    p.outer_area_mm2 = 123.5 + static_cast<double>(pieces.size());
    pieces.push_back(std::move(p));
  }
  nlohmann::json json() const { return pieces_json(pieces, summary); }
  void write(const Frame& f) const {
    write_frame_folder(dir, model, f);
    write_pieces(dir, pieces, json());
  }
  void write() const { write(frame); }
  ValidationReport validate() const {
    auto r = validate_folder(dir);
    EXPECT_TRUE(r.ok()) << r.error().message;
    return r.ok() ? *r : ValidationReport{{"validate_folder failed"}};
  }
};

// libzip reading of one entry (for the 3MF checks).
struct ZipReader {
  zip_t* za = nullptr;
  explicit ZipReader(const std::string& bytes) {
    zip_error_t err;
    zip_error_init(&err);
    zip_source_t* src = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &err);
    za = src ? zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &err) : nullptr;
    if (!za && src) zip_source_free(src);
  }
  ~ZipReader() {
    if (za) zip_discard(za);
  }
  std::optional<std::string> read(const char* name, int* method = nullptr) const {
    zip_stat_t st;
    if (zip_stat(za, name, 0, &st) != 0) return std::nullopt;
    if (method) *method = st.comp_method;
    zip_file_t* f = zip_fopen(za, name, 0);
    if (!f) return std::nullopt;
    std::string s(static_cast<std::size_t>(st.size), '\0');
    const zip_int64_t got = zip_fread(f, s.data(), st.size);
    zip_fclose(f);
    if (got != static_cast<zip_int64_t>(st.size)) return std::nullopt;
    return s;
  }
};

}  // namespace

TEST(PiecesIo, Names) {
  EXPECT_EQ(piece_name(0, 2), "piece_01");
  EXPECT_EQ(piece_name(98, 99), "piece_99");
  EXPECT_EQ(piece_name(0, 100), "piece_001");
  EXPECT_EQ(piece_name(99, 100), "piece_100");
  PrintedPiece p;
  p.name = "piece_07";
  EXPECT_EQ(piece_file(p), "pieces/piece_07.stl");
}

TEST(PiecesIo, GeneratedHalvesAreClosedSolids) {
  Halves h("solids");
  for (const PrintedPiece& p : h.pieces) {
    const MeshReport r = analyze_mesh(p.assembled);
    EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented() && r.outward()) << p.name;
    EXPECT_EQ(r.components, 1u);
    // A cup: the outer box of the half minus its inner part.
    const double w = Halves::L / 2 - Halves::gap / 2;
    EXPECT_NEAR(r.signed_volume, w * Halves::L * Halves::L - (w - Halves::t) * std::pow(Halves::L - 2 * Halves::t, 2), 1e-6);
    EXPECT_TRUE(p.print.fits);
  }
  EXPECT_FALSE(solids_intersect(h.pieces[0].assembled, h.pieces[1].assembled));
}

TEST(PiecesIo, SolidsIntersectFindsCrossingTouchingAndContainment) {
  const TriangleMesh a = turned(test::make_box({0, 0, 0}, {10, 10, 10}));
  EXPECT_FALSE(solids_intersect(a, turned(test::make_box({10.2, 0, 0}, {20, 10, 10}))));
  EXPECT_TRUE(solids_intersect(a, turned(test::make_box({9, 2, 2}, {20, 8, 8}))));   // surfaces cross
  EXPECT_TRUE(solids_intersect(a, turned(test::make_box({3, 3, 3}, {6, 6, 6}))));    // b inside a
  EXPECT_TRUE(solids_intersect(turned(test::make_box({3, 3, 3}, {6, 6, 6})), a));    // a inside b
  EXPECT_TRUE(solids_intersect(test::make_box({0, 0, 0}, {10, 10, 10}), test::make_box({10, 0, 0}, {20, 10, 10})));  // touch
}

TEST(PiecesIo, TriangleBoxesMeetWhatSurfacesIntersectMeets) {
  // Boxed once, tested against many: the same answers as surfaces_intersect, which has no
  // containment test (a box inside another meets nothing).
  const TriangleMesh a = test::make_fine_box({0, 0, 0}, {10, 10, 10}, 8);
  const TriangleBoxes boxed(a);
  const std::vector<TriangleMesh> others{test::make_box({10.2, 0, 0}, {20, 10, 10}), test::make_box({9, 2, 2}, {20, 8, 8}),
                                         test::make_box({3, 3, 3}, {6, 6, 6}), test::make_box({10, 0, 0}, {20, 10, 10}),
                                         test::make_box({-5, -5, 4}, {15, 15, 5})};
  const std::vector<bool> expected{false, true, false, true, true};
  for (std::size_t k = 0; k < others.size(); ++k) {
    EXPECT_EQ(boxed.meets(others[k]), expected[k]) << k;
    EXPECT_EQ(surfaces_intersect(others[k], a), expected[k]) << k;
  }
  EXPECT_FALSE(TriangleBoxes(TriangleMesh{}).meets(others[1]));
}

TEST(PiecesIo, StlInPrintOrientationLiesOnTheBed) {
  Halves h("stl");
  for (const PrintedPiece& p : h.pieces) {
    const fs::path f = h.dir / piece_file(p);
    write_file(f, piece_stl(p));
    auto m = read_mesh(f);
    ASSERT_TRUE(m.ok()) << m.error().message;
    const MeshReport r = analyze_mesh(*m);
    EXPECT_EQ(r.triangles, p.assembled.triangles.size());
    EXPECT_TRUE(r.closed() && r.outward());
    EXPECT_NEAR(r.bbox.min().z(), 0.0, 1e-4);  // on the bed
    EXPECT_TRUE((r.bbox.min().array() >= -1e-3).all());
    EXPECT_TRUE((r.bbox.max().array() <= ultimaker().build_mm.array() + 1e-3).all());
    EXPECT_NEAR(r.signed_volume, volume_of(p.assembled), 1e-4 * volume_of(p.assembled));
    // Real unit normals in the file (the first triangle's).
    std::ifstream in(f, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    ASSERT_GE(bytes.size(), 84u + 50u);
    float n[3];
    std::memcpy(n, bytes.data() + 84, sizeof n);
    EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5);
  }
}

TEST(PiecesIo, JsonRoundTripsTheNumbers) {
  Halves h("json");
  const nlohmann::json j = nlohmann::json::parse(h.json().dump(1));
  EXPECT_EQ(j.at("format"), "zomefab-pieces");
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_EQ(j.at("printer").at("name"), "ultimaker3");
  EXPECT_EQ(j.at("printer").at("build_mm").at(2).get<double>(), 200.0);
  const auto& s = j.at("summary");
  EXPECT_EQ(s.at("pieces"), 2);
  EXPECT_EQ(s.at("pieces_fitting"), 2);
  EXPECT_EQ(s.at("thickness_mm").get<double>(), Halves::t);
  EXPECT_EQ(s.at("kerf_mm").get<double>(), Halves::gap);
  EXPECT_EQ(s.at("shell_volume_mm3").get<double>(), h.summary.shell_volume_mm3);
  EXPECT_EQ(s.at("model_volume_mm3").get<double>(), h.summary.model_volume_mm3);
  ASSERT_EQ(j.at("pieces").size(), 2u);
  double total = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const PrintedPiece& p = h.pieces[i];
    const auto& q = j.at("pieces").at(i);
    EXPECT_EQ(q.at("name"), p.name);
    EXPECT_EQ(q.at("file"), "pieces/" + p.name + ".stl");
    EXPECT_EQ(q.at("label"), p.label);
    EXPECT_EQ(q.at("ball"), p.landing.ball);
    EXPECT_EQ(q.at("hole"), 3);
    EXPECT_EQ(q.at("landing_point_mm").at(1).get<double>(), 2.0);
    EXPECT_EQ(q.at("peg_reach_mm").get<double>(), 40.0);
    EXPECT_NEAR(q.at("volume_mm3").get<double>(), volume_of(p.assembled), 1e-9 * volume_of(p.assembled));  // volume_mm3 was 0
    total += q.at("volume_mm3").get<double>();
    EXPECT_EQ(q.at("outer_area_mm2").get<double>(), p.outer_area_mm2);
    EXPECT_GT(q.at("surface_area_mm2").get<double>(), 2 * Halves::L * Halves::L);
    EXPECT_EQ(q.at("triangles"), p.assembled.triangles.size());
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(q.at("orientation").at("translation_mm").at(r).get<double>(), p.print.translation[r]);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(q.at("orientation").at("rotation").at(r).at(c).get<double>(), p.print.rotation(r, c));
    }
    Eigen::AlignedBox3d box;
    for (const auto& v : p.assembled.vertices) box.extend(v);
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(q.at("bbox_mm").at("min").at(r).get<double>(), box.min()[r]);
      EXPECT_EQ(q.at("bbox_mm").at("max").at(r).get<double>(), box.max()[r]);
      EXPECT_NEAR(q.at("extent_mm").at(r).get<double>(), p.print.extent_mm[r], 1e-6);
    }
    EXPECT_EQ(q.at("support_area_mm2").get<double>(), p.print.support_area_mm2);
    EXPECT_EQ(q.at("fits"), true);
  }
  EXPECT_DOUBLE_EQ(s.at("pieces_volume_mm3").get<double>(), total);
  // A listed volume is written as given.
  h.pieces[0].volume_mm3 = 4242.5;
  EXPECT_EQ(h.json().at("pieces").at(0).at("volume_mm3").get<double>(), 4242.5);
}

TEST(PiecesIo, ThreeMfIsAZipWithOneObjectPerPiece) {
  Halves h("3mf");
  const std::string bytes = assembled_3mf(h.pieces);
  ASSERT_FALSE(bytes.empty());
  EXPECT_TRUE(bytes == assembled_3mf(h.pieces));  // the same pieces give the same bytes
  ZipReader zip(bytes);
  ASSERT_NE(zip.za, nullptr);
  EXPECT_EQ(zip_get_num_entries(zip.za, 0), 3);
  const auto types = zip.read("[Content_Types].xml");
  const auto rels = zip.read("_rels/.rels");
  int method = -1;
  const auto model = zip.read("3D/3dmodel.model", &method);
  ASSERT_TRUE(types && rels && model);
  EXPECT_EQ(method, ZIP_CM_DEFLATE);
  pugi::xml_document t, r, m;
  ASSERT_TRUE(t.load_string(types->c_str()));
  ASSERT_TRUE(r.load_string(rels->c_str()));
  EXPECT_STREQ(r.child("Relationships").child("Relationship").attribute("Target").value(), "/3D/3dmodel.model");
  ASSERT_TRUE(m.load_string(model->c_str()));
  const pugi::xml_node root = m.child("model");
  EXPECT_STREQ(root.attribute("unit").value(), "millimeter");
  int objects = 0;
  for (pugi::xml_node o : root.child("resources").children("object")) {
    const PrintedPiece& p = h.pieces[static_cast<std::size_t>(objects)];
    EXPECT_EQ(std::string(o.attribute("name").value()), p.name);
    const auto nv = std::distance(o.child("mesh").child("vertices").children("vertex").begin(),
                                  o.child("mesh").child("vertices").children("vertex").end());
    const auto nt = std::distance(o.child("mesh").child("triangles").children("triangle").begin(),
                                  o.child("mesh").child("triangles").children("triangle").end());
    EXPECT_EQ(static_cast<std::size_t>(nv), p.assembled.vertices.size());
    EXPECT_EQ(static_cast<std::size_t>(nt), p.assembled.triangles.size());
    // As assembled: the first vertex is where the piece's first vertex is.
    const pugi::xml_node v0 = o.child("mesh").child("vertices").child("vertex");
    EXPECT_NEAR(v0.attribute("x").as_double(), p.assembled.vertices[0].x(), 1e-4);
    ++objects;
  }
  EXPECT_EQ(objects, 2);
  const auto items = root.child("build").children("item");
  EXPECT_EQ(std::distance(items.begin(), items.end()), 2);
  const auto bases = root.child("resources").child("basematerials").children("base");
  EXPECT_EQ(std::distance(bases.begin(), bases.end()), 2);
}

TEST(ValidatePieces, AcceptsTwoHalvesWithAKerf) {
  Halves h("valid");
  h.write();
  const ValidationReport r = h.validate();
  EXPECT_TRUE(r.ok()) << all(r);
  EXPECT_EQ(r.pieces, 2);
  EXPECT_EQ(r.checked_piece_pairs, 1);  // the turned halves' boxes overlap: the exact test ran
}

TEST(ValidatePieces, RejectsAHoleInAPiece) {
  Halves h("hole");
  h.pieces[0].assembled.triangles.pop_back();
  h.write();
  const ValidationReport r = h.validate();
  EXPECT_TRUE(mentions(r, "piece_01: pieces/piece_01.stl is not closed")) << all(r);
  EXPECT_FALSE(mentions(r, "piece_02")) << all(r);
}

TEST(ValidatePieces, RejectsAPieceOutsideTheBuildVolume) {
  Halves h("outside");
  h.pieces[1].print.translation.x() += 300;  // the STL and pieces.json agree, the bed does not
  h.write();
  const ValidationReport r = h.validate();
  EXPECT_TRUE(mentions(r, "piece_02: pieces/piece_02.stl does not fit the build volume of ultimaker3")) << all(r);
  EXPECT_EQ(r.problems.size(), 1u) << all(r);
}

TEST(ValidatePieces, RejectsAVolumeMismatch) {
  Halves h("volume");
  h.write();
  nlohmann::json j = h.json();
  j["pieces"][0]["volume_mm3"] = j["pieces"][0]["volume_mm3"].get<double>() * 1.01;
  write_file(h.dir / "pieces.json", j.dump(1));
  ValidationReport r = h.validate();
  EXPECT_TRUE(mentions(r, "piece_01: pieces/piece_01.stl holds")) << all(r);
  EXPECT_TRUE(mentions(r, "0.5 % allowed"));
  EXPECT_EQ(r.problems.size(), 1u) << all(r);
  // Pieces that do not add up to the shell.
  j = h.json();
  j["summary"]["shell_volume_mm3"] = h.summary.shell_volume_mm3 * 1.2;
  write_file(h.dir / "pieces.json", j.dump(1));
  r = h.validate();
  EXPECT_TRUE(mentions(r, "volumes add up to")) << all(r);
  // A missing piece file.
  fs::remove(h.dir / "pieces/piece_02.stl");
  r = h.validate();
  EXPECT_TRUE(mentions(r, "piece_02: pieces/piece_02.stl is missing")) << all(r);
}

TEST(ValidatePieces, RejectsOverlappingPieces) {
  Halves h("overlap", Halves::L / 2 - 5);  // the second half starts 5 mm inside the first
  h.write();
  const ValidationReport r = h.validate();
  EXPECT_TRUE(mentions(r, "pieces piece_01 and piece_02 overlap as assembled")) << all(r);
}

TEST(ValidatePieces, RejectsAPieceOverlappingABallOrAStrut) {
  Halves h("frame");
  h.write(frame_at({1.25, 37, 37}));  // ball 0's centre inside the wall at x = 0..2.5
  ValidationReport r = h.validate();
  EXPECT_TRUE(mentions(r, "piece_01 overlaps ball 0")) << all(r);
  EXPECT_TRUE(mentions(r, "its centre is inside the piece")) << all(r);
  // Ball 0 20 mm outside the model, ball 1 inside: the x strut between them crosses the wall.
  h.write(frame_at({-20, 37, 37}));
  r = h.validate();
  EXPECT_TRUE(mentions(r, "piece_01 overlaps strut 0 (B0, balls 0-1)")) << all(r);
  EXPECT_FALSE(mentions(r, "overlaps ball")) << all(r);
}

// 26 pieces of a 200 mm hollow box (cut in thirds along each axis), 12k-36k triangles each:
// the size of a real job's pieces. Prints the validator's time (no limit: timing is for
// benchmarks; a 60 s limit failed under AddressSanitizer at 65 s).
TEST(ValidatePieces, ManyLargePiecesValidate) {
  constexpr double L = 200, t = 2.5, gap = 0.2, step = 1.2;
  const fs::path dir = fs::temp_directory_path() / fmt::format("zomefab-pieces-large-{}", ::getpid());
  fs::remove_all(dir);
  const double c1 = L / 3, c2 = 2 * L / 3;
  const double from[3] = {0, c1 + gap / 2, c2 + gap / 2}, to[3] = {c1 - gap / 2, c2 - gap / 2, L};
  std::vector<PrintedPiece> pieces;
  std::size_t triangles = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) {
        if (a == 1 && b == 1 && c == 1) continue;  // the middle of the hollow box is empty
        PrintedPiece p;
        p.name = piece_name(static_cast<int>(pieces.size()), 26);
        p.label = static_cast<int>(pieces.size());
        p.assembled = turned(shell_piece(L, t, {from[a], from[b], from[c]}, {to[a], to[b], to[c]}, step));
        p.print = simple_orientation(p.assembled);
        triangles += p.assembled.triangles.size();
        pieces.push_back(std::move(p));
      }
  ASSERT_EQ(pieces.size(), 26u);
  EXPECT_GT(triangles, 500000u);
  PiecesSummary s;
  s.printer = ultimaker();
  s.thickness_mm = t;
  s.kerf_mm = gap;
  s.shell_volume_mm3 = L * L * L - std::pow(L - 2 * t, 3);
  write_frame_folder(dir, turned(test::make_cube(L)), frame_at({77, 77, 77}));
  write_pieces(dir, pieces, pieces_json(pieces, s));
  const auto start = std::chrono::steady_clock::now();
  const auto r = validate_folder(dir);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->ok()) << all(*r);
  EXPECT_EQ(r->pieces, 26);
  EXPECT_GT(r->checked_piece_pairs, 26);  // turned, the boxes of neighbours overlap
  std::cout << fmt::format("[ timing   ] validate_folder: 26 pieces, {} triangles, {} piece pairs tested: {:.2f} s "
                           "(pieces' checks {:.2f} s)\n",
                           triangles, r->checked_piece_pairs, seconds, r->pieces_seconds);
  RecordProperty("validate_seconds", fmt::format("{:.2f}", seconds));
  fs::remove_all(dir);
}
