// Round trips of every output format (vZome, VEF, frame JSON), the parts list, preview, STL
// and the staged output folder.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "zomefab/io.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab {
namespace {

namespace fs = std::filesystem;
using Pair = std::pair<GVec3, GVec3>;

int blue_hole_along(const GVec3& v) {
  const auto h = hole_along(v);
  EXPECT_TRUE(h.has_value());
  return h.value_or(0);
}

GVec3 b0(int axis) {
  GVec3 d{};
  (axis == 0 ? d.x : axis == 1 ? d.y : d.z) = Golden{1, 0};
  return strut_vector(blue_hole_along(d), *find_part("B0"));
}

// A B0 cube: 8 balls at i·B0x + j·B0y + k·B0z (i, j, k in {0, 1}), 12 B0 struts, offset by `at`.
Frame b0_cube(const GVec3& at = {}) {
  Frame f;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        GVec3 p = at;
        if (i) p = p + b0(0);
        if (j) p = p + b0(1);
        if (k) p = p + b0(2);
        f.add_ball(p);
      }
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      const int diff = a ^ b;
      if (diff == 1 || diff == 2 || diff == 4) EXPECT_TRUE(f.add_strut(a, b).has_value());
    }
  EXPECT_EQ(f.struts.size(), 12u);
  return f;
}

const Hole& first_hole(Color c) {
  for (const Hole& h : holes())
    if (h.color == c) return h;
  return hole(0);
}

// Origin ball plus a red R0, a red R00, a yellow Y1 and a blue B2, each to its own ball.
Frame mixed_frame() {
  Frame f;
  const int o = f.add_ball({});
  const Hole& red = first_hole(Color::kRed);
  const Hole& red2 = hole(red.index + 1);
  const Hole& yellow = first_hole(Color::kYellow);
  const int r0 = f.add_ball(strut_vector(red.index, *find_part("R0")));
  const int r00 = f.add_ball(strut_vector(red2.index, *find_part("R00")));
  const int y1 = f.add_ball(strut_vector(yellow.index, *find_part("Y1")));
  const int b2 = f.add_ball(strut_vector(blue_hole_along({{0, 0}, {0, 0}, {-1, 0}}), *find_part("B2")));
  for (int end : {r0, r00, y1, b2}) EXPECT_TRUE(f.add_strut(o, end).has_value());
  // One strut between two non-origin balls: from the R0 end along blue.
  const int extra = f.add_ball(f.balls[static_cast<std::size_t>(r0)].position + b0(0));
  EXPECT_TRUE(f.add_strut(r0, extra).has_value());
  return f;
}

std::set<GVec3> ball_set(const std::vector<GVec3>& v) { return {v.begin(), v.end()}; }
std::set<GVec3> ball_set(const Frame& f) {
  std::set<GVec3> s;
  for (const Ball& b : f.balls) s.insert(b.position);
  return s;
}
Pair unordered(const GVec3& a, const GVec3& b) { return b < a ? Pair{b, a} : Pair{a, b}; }
std::set<Pair> strut_set(const std::vector<Pair>& v) {
  std::set<Pair> s;
  for (const auto& [a, b] : v) s.insert(unordered(a, b));
  return s;
}
std::set<Pair> strut_set(const Frame& f) {
  std::set<Pair> s;
  for (const Strut& st : f.struts)
    s.insert(unordered(f.balls[static_cast<std::size_t>(st.ball_a)].position,
                       f.balls[static_cast<std::size_t>(st.ball_b)].position));
  return s;
}

void expect_same(const ParsedZome& z, const Frame& f) {
  EXPECT_EQ(z.balls.size(), f.balls.size());
  EXPECT_EQ(ball_set(z.balls), ball_set(f));
  EXPECT_EQ(z.struts.size(), f.struts.size());
  EXPECT_EQ(strut_set(z.struts), strut_set(f));
}

GVec3 v6(std::int64_t xa, std::int64_t xb, std::int64_t ya, std::int64_t yb, std::int64_t za, std::int64_t zb) {
  return {{xa, xb}, {ya, yb}, {za, zb}};
}

// ---------------------------------------------------------------- vZome

TEST(IoVzome, WriterUsesLiteralRootAndCountsEdits) {
  const Frame cube = b0_cube();  // has a ball at the origin
  const std::string doc = vzome_document(cube);
  EXPECT_EQ(doc.rfind("<?xml", 0), 0u);
  EXPECT_NE(doc.find("<vzome:vZome xmlns:vzome=\"http://xml.vzome.com/vZome/4.0.0/\" field=\"golden\">"),
            std::string::npos);
  EXPECT_NE(doc.find("<EditHistory editNumber=\"20\">"), std::string::npos);  // 8 + 12
  EXPECT_EQ(doc.find("<Delete/>"), std::string::npos);

  const Frame moved = b0_cube(b0(0) + b0(0));  // no ball at the origin
  const std::string doc2 = vzome_document(moved);
  EXPECT_NE(doc2.find("<EditHistory editNumber=\"22\">"), std::string::npos);  // 8 + 12 + select + delete
  EXPECT_NE(doc2.find("<SelectManifestation point=\"0 0 0 0 0 0\"/>"), std::string::npos);
  EXPECT_NE(doc2.find("<Delete/>"), std::string::npos);
}

TEST(IoVzome, RoundTripCubeWithOrigin) {
  const Frame f = b0_cube();
  auto z = parse_vzome(vzome_document(f));
  ASSERT_TRUE(z.ok()) << z.error().message;
  expect_same(*z, f);
}

TEST(IoVzome, RoundTripCubeWithoutOrigin) {
  const Frame f = b0_cube(v6(2, 4, 0, 0, 2, 2));
  ASSERT_FALSE(ball_set(f).count(GVec3{}));
  auto z = parse_vzome(vzome_document(f));
  ASSERT_TRUE(z.ok()) << z.error().message;
  expect_same(*z, f);
  EXPECT_FALSE(ball_set(z->balls).count(GVec3{}));
}

TEST(IoVzome, RoundTripRedYellowR00) {
  const Frame f = mixed_frame();
  auto z = parse_vzome(vzome_document(f));
  ASSERT_TRUE(z.ok()) << z.error().message;
  expect_same(*z, f);
}

TEST(IoVzome, FormatsExampleStrutCreation) {
  const std::string xml = R"(<?xml version="1.0" encoding="UTF-8"?>
    <vzome:vZome xmlns:vzome="http://xml.vzome.com/vZome/4.0.0/" field="golden">
      <EditHistory editNumber="1">
        <StrutCreation anchor="0 0 0 0 0 0" index="0" len="2 4"/>
      </EditHistory>
    </vzome:vZome>)";
  auto z = parse_vzome(xml);
  ASSERT_TRUE(z.ok()) << z.error().message;
  EXPECT_EQ(ball_set(z->balls), (std::set<GVec3>{GVec3{}, v6(2, 4, 0, 0, 0, 0)}));
  EXPECT_EQ(strut_set(z->struts), (std::set<Pair>{unordered(GVec3{}, v6(2, 4, 0, 0, 0, 0))}));
  // That strut is a B1 along +x.
  const auto m = match_strut(v6(2, 4, 0, 0, 0, 0));
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->part.name, "B1");
}

TEST(IoVzome, FormatsExampleShowPointJoinPointPair) {
  const std::string xml = R"(<vzome:vZome xmlns:vzome="http://xml.vzome.com/vZome/4.0.0/" field="golden">
      <EditHistory editNumber="6">
        <ShowPoint point="2 4 0 0 0 0"/>
        <ShowPoint point="4 8 0 0 0 0"/>
        <ShowPoint point="4 7 1 2 0 0"/>
        <JoinPointPair start="0 0 0 0 0 0" end="2 4 0 0 0 0"/>
        <JoinPointPair start="2 4 0 0 0 0" end="4 8 0 0 0 0"/>
        <JoinPointPair start="2 4 0 0 0 0" end="4 7 1 2 0 0"/>
      </EditHistory>
    </vzome:vZome>)";
  auto z = parse_vzome(xml);
  ASSERT_TRUE(z.ok()) << z.error().message;
  EXPECT_EQ(z->balls.size(), 4u);
  EXPECT_EQ(ball_set(z->balls),
            (std::set<GVec3>{GVec3{}, v6(2, 4, 0, 0, 0, 0), v6(4, 8, 0, 0, 0, 0), v6(4, 7, 1, 2, 0, 0)}));
  EXPECT_EQ(strut_set(z->struts), (std::set<Pair>{unordered(GVec3{}, v6(2, 4, 0, 0, 0, 0)),
                                                  unordered(v6(2, 4, 0, 0, 0, 0), v6(4, 8, 0, 0, 0, 0)),
                                                  unordered(v6(2, 4, 0, 0, 0, 0), v6(4, 7, 1, 2, 0, 0))}));
  // vZome counts blue 1 ×2 and red 1 ×1.
  std::multiset<std::string> parts;
  for (const auto& [a, b] : z->struts) {
    const auto m = match_strut(b - a);
    ASSERT_TRUE(m.has_value());
    parts.insert(m->part.name);
  }
  EXPECT_EQ(parts, (std::multiset<std::string>{"B1", "B1", "R1"}));
}

TEST(IoVzome, StrutCreationMatchesHoleTableForEveryColour) {
  // For every hole: StrutCreation with its vZome index and the size-1 len lands on the same
  // point as strut_vector(hole, size 1), and sense="minus" on the opposite point.
  const char* len[] = {"2 4", "1 1", "1 2"};  // blue B1, yellow Y1, red R1
  for (const Hole& h : holes()) {
    const int c = static_cast<int>(h.color);
    const StrutPart part = *find_part(h.color, 1);
    for (bool minus : {false, true}) {
      const std::string xml = std::string("<vzome:vZome xmlns:vzome=\"http://xml.vzome.com/vZome/4.0.0/\" field=\"golden\">") +
                              "<EditHistory editNumber=\"1\"><StrutCreation anchor=\"0 0 0 0 0 0\" dir=\"" +
                              color_name(h.color) + "\" index=\"" + std::to_string(h.vzome_index) + "\" len=\"" + len[c] +
                              "\"" + (minus ? " sense=\"minus\"" : "") + "/></EditHistory></vzome:vZome>";
      auto z = parse_vzome(xml);
      ASSERT_TRUE(z.ok()) << z.error().message;
      const GVec3 expected = minus ? -strut_vector(h.index, part) : strut_vector(h.index, part);
      EXPECT_EQ(ball_set(z->balls), (std::set<GVec3>{GVec3{}, expected})) << "hole " << h.index << " minus " << minus;
    }
  }
}

TEST(IoVzome, StrutCreationDefaultsToBlueAndChains) {
  const std::string xml = R"(<vzome:vZome xmlns:vzome="http://xml.vzome.com/vZome/4.0.0/" field="golden">
      <EditHistory editNumber="2">
        <StrutCreation anchor="0 0 0 0 0 0" index="0" len="2 2"/>
        <StrutCreation anchor="2 2 0 0 0 0" index="1" len="2 2"/>
      </EditHistory></vzome:vZome>)";
  auto z = parse_vzome(xml);
  ASSERT_TRUE(z.ok()) << z.error().message;
  EXPECT_EQ(ball_set(z->balls), (std::set<GVec3>{GVec3{}, v6(2, 2, 0, 0, 0, 0), v6(2, 2, 2, 2, 0, 0)}));
  EXPECT_EQ(z->struts.size(), 2u);
}

TEST(IoVzome, DeleteRemovesSelectedBall) {
  const std::string xml = R"(<vzome:vZome xmlns:vzome="http://xml.vzome.com/vZome/4.0.0/" field="golden">
      <EditHistory editNumber="4">
        <ShowPoint point="2 2 0 0 0 0"/>
        <ShowPoint point="4 4 0 0 0 0"/>
        <SelectManifestation point="2 2 0 0 0 0"/>
        <Delete/>
      </EditHistory></vzome:vZome>)";
  auto z = parse_vzome(xml);
  ASSERT_TRUE(z.ok()) << z.error().message;
  EXPECT_EQ(ball_set(z->balls), (std::set<GVec3>{GVec3{}, v6(4, 4, 0, 0, 0, 0)}));
}

TEST(IoVzome, EditNumberLimitsReplay) {
  const std::string xml = R"(<vzome:vZome xmlns:vzome="http://xml.vzome.com/vZome/4.0.0/" field="golden">
      <EditHistory editNumber="1">
        <ShowPoint point="2 2 0 0 0 0"/>
        <ShowPoint point="4 4 0 0 0 0"/>
      </EditHistory></vzome:vZome>)";
  auto z = parse_vzome(xml);
  ASSERT_TRUE(z.ok()) << z.error().message;
  EXPECT_EQ(z->balls.size(), 2u);
}

TEST(IoVzome, RejectsMalformedInput) {
  const std::string head = R"(<vzome:vZome xmlns:vzome="http://xml.vzome.com/vZome/4.0.0/" field="golden"><EditHistory>)";
  const std::string tail = "</EditHistory></vzome:vZome>";
  const std::vector<std::string> bad = {
      "not xml at all <",
      "<other/>",
      R"(<vzome:vZome field="golden"/>)",
      R"(<vzome:vZome field="snub"><EditHistory/></vzome:vZome>)",
      head + R"(<ShowPoint point="1 2 3"/>)" + tail,
      head + R"(<ShowPoint point="1/2 0 0 0 0 0"/>)" + tail,
      head + R"(<ShowPoint/>)" + tail,
      head + R"(<StrutCreation anchor="0 0 0 0 0 0" index="3" len="1 1"/>)" + tail,  // blue halves: off lattice
      head + R"(<StrutCreation anchor="0 0 0 0 0 0" index="60" len="2 2"/>)" + tail,
      head + R"(<StrutCreation anchor="0 0 0 0 0 0" index="0" dir="green" len="2 2"/>)" + tail,
      head + R"(<StrutCreation anchor="2 2 0 0 0 0" index="0" len="2 2"/>)" + tail,  // anchor not a ball
      head + R"(<StrutCreation anchor="0 0 0 0 0 0" index="0"/>)" + tail,
      head + R"(<SelectManifestation point="2 2 0 0 0 0"/>)" + tail,
      head + R"(<ShowPoint point="4000000000000000000 0 0 0 0 0"/>)" + tail,  // past the bound
      head + R"(<ShowPoint point="0 1000000 0 0 0 0"/><StrutCreation anchor="0 1000000 0 0 0 0" index="0" len="2 2"/>)" + tail,
      head + R"(<Symmetry/>)" + tail,
  };
  for (const std::string& xml : bad) {
    auto z = parse_vzome(xml);
    ASSERT_FALSE(z.ok()) << xml;
    EXPECT_EQ(z.error().code, ErrorCode::kFormat);
    EXPECT_FALSE(z.error().message.empty());
  }
}

// ---------------------------------------------------------------- VEF

TEST(IoVef, PhiCoefficientComesFirst) {
  auto z = parse_vef("vZome VEF 6 field golden\n2\n(0,1) (0,0) (0,0) (0,0)\n(0,1) (4,2) (0,0) (0,0)\n1\n0 1\n0\n2\n0 1\n");
  ASSERT_TRUE(z.ok()) << z.error().message;
  // (4,2) = 2 + 4φ: a blue B1 end point on +x.
  EXPECT_EQ(ball_set(z->balls), (std::set<GVec3>{GVec3{}, v6(2, 4, 0, 0, 0, 0)}));
  EXPECT_EQ(strut_set(z->struts), (std::set<Pair>{unordered(GVec3{}, v6(2, 4, 0, 0, 0, 0))}));
}

TEST(IoVef, WriterWritesPhiFirst) {
  Frame f;
  f.add_ball({});
  f.add_ball(v6(2, 4, 0, 0, 0, 0));
  ASSERT_TRUE(f.add_strut(0, 1).has_value());
  const std::string doc = vef_document(f);
  EXPECT_EQ(doc.rfind("vZome VEF 6 field golden", 0), 0u);
  EXPECT_NE(doc.find("(0,1) (4,2) (0,0) (0,0)"), std::string::npos);
}

TEST(IoVef, PlainIntegersAndMissingBallSection) {
  auto z = parse_vef("vZome VEF 6 field golden 3  1 0 0 0  1 2 0 0  1 0 (1,0) 0  1 0 1");
  ASSERT_TRUE(z.ok()) << z.error().message;
  // No ball section: every vertex is a ball.
  EXPECT_EQ(ball_set(z->balls), (std::set<GVec3>{GVec3{}, v6(2, 0, 0, 0, 0, 0), v6(0, 0, 0, 1, 0, 0)}));
  EXPECT_EQ(z->struts.size(), 1u);
}

TEST(IoVef, BallSectionSelectsBalls) {
  auto z = parse_vef("vZome VEF 6 field golden 3  1 0 0 0  1 2 0 0  1 4 0 0  2 0 1 1 2  0  1 2");
  ASSERT_TRUE(z.ok()) << z.error().message;
  EXPECT_EQ(ball_set(z->balls), (std::set<GVec3>{v6(4, 0, 0, 0, 0, 0)}));
  EXPECT_EQ(z->struts.size(), 2u);
}

TEST(IoVef, RoundTrips) {
  for (const Frame& f : {b0_cube(), b0_cube(v6(2, 4, 0, 0, 2, 2)), mixed_frame()}) {
    auto z = parse_vef(vef_document(f));
    ASSERT_TRUE(z.ok()) << z.error().message;
    expect_same(*z, f);
  }
}

TEST(IoVef, RejectsMalformedInput) {
  const std::vector<std::string> bad = {
      "",
      "hello",
      "vZome VEF 6 field snub 0 0 0 0",
      "vZome VEF 6 field golden 2 (0,1) (0,0) (0,0) (0,0)",                          // too few vertices
      "vZome VEF 6 field golden 1 (0,1) (0,0) (0,0) (0,0) 1 0 1",                    // edge index out of range
      "vZome VEF 6 field golden 1 (0,1) (0,0) (0,0) (0,0) 0 0 1 5",                  // ball index out of range
      "vZome VEF 6 field golden 1 (0,1) (0,0) (x,0) (0,0) 0",                        // bad number
      "vZome VEF 6 field golden 1 (0,1) (1/2,0) (0,0) (0,0) 0",                      // not integral
      "vZome VEF 6 field golden 1 (0,1) (0,4000000000000) (0,0) (0,0) 0",            // past the bound
      "vZome VEF 6 field golden 1 (0,1) (0,0) (0,0) (0,0) -1",                       // negative count
      "vZome VEF 6 field golden 1 (0,1) (0,0) (0,0) (0,0) 0 0 1 0 trailing",         // junk
  };
  for (const std::string& text : bad) {
    auto z = parse_vef(text);
    ASSERT_FALSE(z.ok()) << text;
    EXPECT_EQ(z.error().code, ErrorCode::kFormat);
  }
}

// ---------------------------------------------------------------- frame.json

Frame decorated(Frame f) {
  f.transform.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  f.transform.translation = {12.25, -3.0 / 7.0, 100.1};
  f.free_region.shell_thickness_mm = 3.1;
  f.free_region.clearance_mm = 1.7;
  f.geometry.ball_radius = 9.5;
  f.geometry.blue_radius = 3.3;
  f.geometry.yellow_radius = 3.2;
  f.geometry.red_radius = 2.9;
  f.geometry.clearance = 0.4;
  return f;
}

TEST(IoFrameJson, RoundTripIsExact) {
  for (const Frame& f : {decorated(b0_cube()), decorated(mixed_frame())}) {
    const nlohmann::json j = nlohmann::json::parse(frame_to_json(f).dump(2));
    auto r = frame_from_json(j);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Frame& g = *r;
    ASSERT_EQ(g.balls.size(), f.balls.size());
    for (std::size_t i = 0; i < f.balls.size(); ++i) EXPECT_EQ(g.balls[i].position, f.balls[i].position);
    ASSERT_EQ(g.struts.size(), f.struts.size());
    for (std::size_t i = 0; i < f.struts.size(); ++i) {
      EXPECT_EQ(g.struts[i].ball_a, f.struts[i].ball_a);
      EXPECT_EQ(g.struts[i].ball_b, f.struts[i].ball_b);
      EXPECT_EQ(g.struts[i].hole_a, f.struts[i].hole_a);
      EXPECT_EQ(g.struts[i].hole_b, f.struts[i].hole_b);
      EXPECT_EQ(g.struts[i].color, f.struts[i].color);
      EXPECT_EQ(g.struts[i].size, f.struts[i].size);
    }
    EXPECT_EQ(g.transform.rotation, f.transform.rotation);
    EXPECT_EQ(g.transform.translation, f.transform.translation);
    EXPECT_EQ(g.transform.mm_per_unit, f.transform.mm_per_unit);
    EXPECT_EQ(g.free_region.shell_thickness_mm, f.free_region.shell_thickness_mm);
    EXPECT_EQ(g.free_region.clearance_mm, f.free_region.clearance_mm);
    EXPECT_EQ(g.geometry.ball_radius, f.geometry.ball_radius);
    EXPECT_EQ(g.geometry.blue_radius, f.geometry.blue_radius);
    EXPECT_EQ(g.geometry.yellow_radius, f.geometry.yellow_radius);
    EXPECT_EQ(g.geometry.red_radius, f.geometry.red_radius);
    EXPECT_EQ(g.geometry.clearance, f.geometry.clearance);
  }
}

TEST(IoFrameJson, SchemaFields) {
  const Frame f = decorated(mixed_frame());
  const nlohmann::json j = frame_to_json(f);
  EXPECT_EQ(j["format"], "zomefab-frame");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["transform"]["mm_per_unit"], kMmPerUnit);
  EXPECT_TRUE(j["transform"]["note"].is_string());
  EXPECT_EQ(j["balls"].size(), f.balls.size());
  EXPECT_EQ(j["balls"][0]["position"], nlohmann::json::parse("[[0,0],[0,0],[0,0]]"));
  EXPECT_EQ(j["balls"][0]["valence"], 4);
  for (std::size_t i = 0; i < f.balls.size(); ++i) {
    const Eigen::Vector3d mm = f.ball_mm(static_cast<int>(i));
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(j["balls"][i]["position_mm"][static_cast<std::size_t>(k)].get<double>(), mm[k]);
  }
  std::set<std::string> parts;
  for (const auto& s : j["struts"]) {
    parts.insert(s["part"].get<std::string>());
    const auto p = find_part(s["part"].get<std::string>());
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(s["color"], color_name(p->color));
    EXPECT_EQ(s["size"], p->size);
    EXPECT_DOUBLE_EQ(s["length_mm"].get<double>(), p->length_mm);
    EXPECT_EQ(s["holes"].size(), 2u);
  }
  EXPECT_EQ(parts, (std::set<std::string>{"R0", "R00", "Y1", "B2", "B0"}));
  EXPECT_EQ(j["counts"]["balls"], f.balls.size());
  EXPECT_EQ(j["counts"]["struts"], f.struts.size());
  EXPECT_EQ(j["counts"]["parts"]["R00"], 1);
}

TEST(IoFrameJson, IgnoresUnknownKeys) {
  nlohmann::json j = frame_to_json(b0_cube());
  j["model"] = {{"path", "x.stl"}};
  j["settings"] = {{"anything", 1}};
  j["balls"][0]["note"] = "hello";
  auto r = frame_from_json(j);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->balls.size(), 8u);
}

TEST(IoFrameJson, RejectsMalformedInput) {
  const nlohmann::json good = frame_to_json(b0_cube());
  std::vector<std::pair<std::string, nlohmann::json>> cases;
  auto with = [&](const std::string& name, auto edit) {
    nlohmann::json j = good;
    edit(j);
    cases.emplace_back(name, j);
  };
  with("missing balls", [](nlohmann::json& j) { j.erase("balls"); });
  with("strut index out of range", [](nlohmann::json& j) { j["struts"][3]["balls"][1] = 8; });
  with("negative strut index", [](nlohmann::json& j) { j["struts"][3]["balls"][0] = -1; });
  with("unknown part", [](nlohmann::json& j) { j["struts"][0]["part"] = "B9"; });
  with("part disagrees", [](nlohmann::json& j) { j["struts"][0]["part"] = "B1"; });
  with("unknown colour/size", [](nlohmann::json& j) { j["struts"][0]["size"] = 7; });
  with("yellow R00-like size", [](nlohmann::json& j) { j["struts"][0]["color"] = "yellow", j["struts"][0]["size"] = -1; });
  with("bad colour", [](nlohmann::json& j) { j["struts"][0]["color"] = "green"; });
  with("hole out of range", [](nlohmann::json& j) { j["struts"][0]["holes"][0] = 62; });
  with("position not integers", [](nlohmann::json& j) { j["balls"][1]["position"][0][0] = 1.5; });
  with("position wrong shape", [](nlohmann::json& j) { j["balls"][1]["position"] = "0 0 0 0 0 0"; });
  // Coordinates past the bound (golden.hpp): they overflowed 64-bit arithmetic in validate.
  with("position too far", [](nlohmann::json& j) { j["balls"][1]["position"][0][0] = 4000000000000000000LL; });
  with("position just past the bound", [](nlohmann::json& j) { j["balls"][1]["position"][2][1] = kMaxFileCoordinate + 1; });
  with("missing transform", [](nlohmann::json& j) { j.erase("transform"); });
  with("bad rotation", [](nlohmann::json& j) { j["transform"]["rotation"][0][0] = 2.0; });
  with("rotation wrong type", [](nlohmann::json& j) { j["transform"]["rotation"] = 1; });
  with("missing free_region", [](nlohmann::json& j) { j.erase("free_region"); });
  with("missing part geometry radius", [](nlohmann::json& j) { j["part_geometry"]["strut_radius_mm"].erase("red"); });
  with("wrong format", [](nlohmann::json& j) { j["format"] = "other"; });
  with("wrong version", [](nlohmann::json& j) { j["version"] = 2; });
  with("balls not array", [](nlohmann::json& j) { j["balls"] = nlohmann::json::object(); });
  with("strut not object", [](nlohmann::json& j) { j["struts"][0] = 5; });
  cases.emplace_back("not an object", nlohmann::json::array());
  for (const auto& [name, j] : cases) {
    auto r = frame_from_json(j);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().code, ErrorCode::kFormat) << name;
    EXPECT_NE(r.error().message.find("frame.json"), std::string::npos) << name << ": " << r.error().message;
  }
}

// ---------------------------------------------------------------- parts list

const KitCoverage& kit_of(const Bom& bom, const std::string& name) {
  for (const KitCoverage& k : bom.kits)
    if (k.kit == name) return k;
  ADD_FAILURE() << "no kit " << name;
  return bom.kits.front();
}

TEST(IoBom, CubeCountsAndWeight) {
  const Bom bom = compute_bom(b0_cube());
  EXPECT_EQ(bom.balls, 8);
  EXPECT_EQ(bom.struts, 12);
  ASSERT_EQ(bom.lines.size(), 2u);
  EXPECT_EQ(bom.lines[0].part, "ball");
  EXPECT_EQ(bom.lines[0].count, 8);
  EXPECT_EQ(bom.lines[1].part, "B0");
  EXPECT_EQ(bom.lines[1].count, 12);
  EXPECT_NEAR(bom.total_weight_g, 8 * 3.0 + 12 * 1.7, 1e-9);
  const KitCoverage& basic = kit_of(bom, "basic");
  EXPECT_EQ(basic.kits_needed, 1);
  EXPECT_TRUE(basic.missing_from_one.empty());
  EXPECT_EQ(kit_of(bom, "creator1").kits_needed, 1);
}

TEST(IoBom, SixteenB0NeedTwoBasicKits) {
  Frame f;
  f.add_ball({});
  for (int i = 1; i <= 16; ++i) {
    f.add_ball(Golden{i, 0} * b0(0));
    ASSERT_TRUE(f.add_strut(i - 1, i).has_value());
  }
  const Bom bom = compute_bom(f);
  const KitCoverage& basic = kit_of(bom, "basic");
  EXPECT_EQ(basic.kits_needed, 2);
  EXPECT_EQ(basic.missing_from_one, (std::vector<std::pair<std::string, int>>{{"B0", 1}}));
  EXPECT_EQ(kit_of(bom, "creator1").kits_needed, 1);
  const nlohmann::json j = bom_json(bom);
  bool seen = false;
  for (const auto& k : j["kits"])
    if (k["kit"] == "basic") {
      seen = true;
      EXPECT_EQ(k["kits_needed"], 2);
      EXPECT_EQ(k["covers"], false);
      EXPECT_EQ(k["missing_from_one_kit"]["B0"], 1);
    }
  EXPECT_TRUE(seen);
}

TEST(IoBom, PartAbsentFromKitMeansItCannotCover) {
  const Bom bom = compute_bom(mixed_frame());  // has an R00
  for (const KitCoverage& k : bom.kits) {
    EXPECT_EQ(k.kits_needed, -1) << k.kit;
    bool r00 = false;
    for (const auto& [name, n] : k.missing_from_one)
      if (name == "R00") r00 = n == 1;
    EXPECT_TRUE(r00) << k.kit;
  }
  // Catalogue order: blue, yellow, red.
  std::vector<std::string> order;
  for (const BomLine& l : bom.lines) order.push_back(l.part);
  EXPECT_EQ(order, (std::vector<std::string>{"ball", "B0", "B2", "Y1", "R00", "R0"}));
}

TEST(IoBom, CsvAndJson) {
  const Bom bom = compute_bom(b0_cube());
  const std::string csv = bom_csv(bom);
  std::istringstream in(csv);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "part,color,size,count,unit_weight_g,total_weight_g,length_mm");
  EXPECT_EQ(lines[1].rfind("ball,white,,8,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("B0,blue,0,12,", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("total,", 0), 0u) << lines[3];
  EXPECT_NE(lines[3].find("44.40"), std::string::npos) << lines[3];

  const nlohmann::json j = bom_json(bom);
  EXPECT_EQ(j["balls"], 8);
  EXPECT_EQ(j["struts"], 12);
  EXPECT_NEAR(j["total_weight_g"].get<double>(), 44.4, 1e-9);
  ASSERT_EQ(j["parts"].size(), 2u);
  EXPECT_EQ(j["parts"][1]["part"], "B0");
  EXPECT_EQ(j["parts"][1]["count"], 12);
  EXPECT_EQ(j["kits"].size(), kits().size());
  EXPECT_EQ(j["kits"][0]["covers"], true);
}

// ---------------------------------------------------------------- preview and STL

TEST(IoPreview, PlyHeaderCountsAndClosedOutwardMesh) {
  Frame f = decorated(b0_cube());
  const std::string ply = preview_ply(f);
  std::istringstream in(ply);
  std::string line;
  std::size_t nv = 0, nf = 0;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  while (std::getline(in, line) && line != "end_header") {
    if (line.rfind("element vertex ", 0) == 0) nv = std::stoul(line.substr(15));
    if (line.rfind("element face ", 0) == 0) nf = std::stoul(line.substr(13));
  }
  EXPECT_EQ(nv, 8u * 42 + 12u * 12);
  EXPECT_EQ(nf, 8u * 80 + 12u * 20);
  std::vector<Eigen::Vector3d> v(nv);
  std::set<std::array<int, 3>> colours;
  for (std::size_t i = 0; i < nv; ++i) {
    std::array<int, 3> c{};
    in >> v[i].x() >> v[i].y() >> v[i].z() >> c[0] >> c[1] >> c[2];
    colours.insert(c);
  }
  EXPECT_EQ(colours, (std::set<std::array<int, 3>>{{230, 230, 230}, {30, 90, 200}}));
  double volume = 0;
  std::map<std::pair<int, int>, int> edges;
  for (std::size_t i = 0; i < nf; ++i) {
    int k = 0, a = 0, b = 0, c = 0;
    in >> k >> a >> b >> c;
    ASSERT_EQ(k, 3);
    volume += v[static_cast<std::size_t>(a)].dot(v[static_cast<std::size_t>(b)].cross(v[static_cast<std::size_t>(c)])) / 6;
    ++edges[{a, b}], ++edges[{b, c}], ++edges[{c, a}];
  }
  ASSERT_TRUE(in.good());
  // Every directed edge has its reverse: closed and consistently oriented.
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
  EXPECT_GT(volume, 0);
  // Ball 0 sits at its transformed position: the centroid of its 42 vertices.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 42; ++i) centroid += v[i] / 42.0;
  EXPECT_LT((centroid - f.ball_mm(0)).norm(), 1e-3);
}

TEST(IoPreview, StrutColours) {
  const std::string ply = preview_ply(mixed_frame());
  EXPECT_NE(ply.find(" 240 200 20\n"), std::string::npos);
  EXPECT_NE(ply.find(" 200 30 30\n"), std::string::npos);
  EXPECT_NE(ply.find(" 30 90 200\n"), std::string::npos);
}

TEST(IoStl, SizeAndUnitNormals) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {5, 0, 0}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 1, 4}};  // the last is degenerate
  const std::string stl = stl_binary(m, "solid-looking header");
  ASSERT_EQ(stl.size(), 84u + 50u * m.triangles.size());
  EXPECT_NE(stl.rfind("solid", 0), 0u);  // not mistaken for ASCII STL
  std::uint32_t count = 0;
  std::memcpy(&count, stl.data() + 80, 4);
  EXPECT_EQ(count, m.triangles.size());
  for (std::size_t t = 0; t < count; ++t) {
    float f[12];
    std::memcpy(f, stl.data() + 84 + 50 * t, sizeof f);
    const Eigen::Vector3d n(f[0], f[1], f[2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6) << "triangle " << t;
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(f[3 + 3 * k + c], static_cast<float>(m.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])][c]));
    EXPECT_EQ(stl[84 + 50 * t + 48], '\0');
    EXPECT_EQ(stl[84 + 50 * t + 49], '\0');
  }
  float n0[3];
  std::memcpy(n0, stl.data() + 84, sizeof n0);
  EXPECT_FLOAT_EQ(n0[2], -1.0f);  // (0,2,1) faces -z
}

// What a reader gets back from the STL: float32 corners, corners that round to one point joined.
TEST(IoStl, AsWrittenIsWhatReadingTheFileGivesBack) {
  TriangleMesh m;
  // 0 and 4 lie 1e-9 mm apart (one float step at 100 mm is 7.6e-6 mm): the file holds one point.
  m.vertices = {{100, 0, 0}, {110, 0, 0}, {100, 10, 0}, {100, 0, 10}, {100 + 1e-9, 0, 0}, {100.1234567891, 3.3, 1.1}};
  m.triangles = {{0, 2, 1}, {4, 1, 3}, {0, 3, 2}, {1, 2, 3}, {1, 2, 5}, {0, 1, 9}};  // the last has a bad index
  const TriangleMesh w = as_written_to_stl(m);
  ASSERT_EQ(w.triangles.size(), 5u);
  EXPECT_EQ(w.vertices.size(), 5u);  // 0 and 4 joined
  EXPECT_EQ(w.triangles[0][0], w.triangles[1][0]);
  EXPECT_EQ(w.vertices[static_cast<std::size_t>(w.triangles[4][2])].x(), static_cast<double>(static_cast<float>(100.1234567891)));
  EXPECT_NE(w.vertices[static_cast<std::size_t>(w.triangles[4][2])].x(), 100.1234567891);
  // Written again, it is what it was: the rounding is done once.
  EXPECT_EQ(stl_binary(as_written_to_stl(w)), stl_binary(w));
  const auto dir = std::filesystem::temp_directory_path() / ("zomefab_as_written_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "m.stl", std::ios::binary) << stl_binary(m); }
  const auto back = read_mesh(dir / "m.stl");
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->triangles.size(), w.triangles.size());
  EXPECT_EQ(back->vertices.size(), w.vertices.size());
  for (std::size_t t = 0; t < w.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(back->vertices[static_cast<std::size_t>(back->triangles[t][static_cast<std::size_t>(k)])],
                w.vertices[static_cast<std::size_t>(w.triangles[t][static_cast<std::size_t>(k)])]) << t << " " << k;
}

// An edge shorter than a float step: rounding joins its ends, and the two triangles on it (now
// with a repeated corner) go, leaving the tetrahedron it split.
TEST(IoStl, RoundingCollapsesAnEdgeShorterThanAFloatStep) {
  TriangleMesh m;
  m.vertices = {{100, 0, 0}, {110, 0, 0}, {100, 10, 0}, {100, 0, 10}, {100 + 1e-9, 0, 0}};
  m.triangles = {{0, 2, 4}, {4, 2, 1}, {0, 4, 3}, {4, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ASSERT_TRUE(analyze_mesh(m).closed() && analyze_mesh(m).manifold());
  const MeshReport read_back = analyze_mesh(as_written_to_stl(m));
  EXPECT_FALSE(read_back.manifold() && read_back.degenerate_triangles == 0);  // what writing it as it is gives
  const TriangleMesh r = rounded_for_stl(m);
  EXPECT_EQ(r.triangles.size(), 4u);
  const MeshReport after = analyze_mesh(r);
  EXPECT_TRUE(after.closed() && after.manifold() && after.consistently_oriented());
  EXPECT_EQ(after.degenerate_triangles, 0u);
  EXPECT_NEAR(after.signed_volume, 1000.0 / 6, 1e-3);
  EXPECT_EQ(analyze_mesh(as_written_to_stl(r)).triangles, r.triangles.size());  // read back unchanged
}

// A fold flattened by the rounding: the tetrahedron A B P Q with Q 1e-9 mm above P. P and Q
// become one point: (A, P, Q) and (B, P, Q) get a repeated corner, (A, P, B) and (A, B, Q) the
// same corners turned opposite ways; all four go (in a piece, such a fold is a sliver of it).
TEST(IoStl, RoundingDropsAFoldItFlattened) {
  TriangleMesh m;
  m.vertices = {{100, 0, 0}, {110, 0, 0}, {105, 5, 1}, {105, 5, 1 + 1e-9}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ASSERT_TRUE(analyze_mesh(m).closed() && analyze_mesh(m).manifold());
  EXPECT_EQ(as_written_to_stl(m).triangles.size(), 4u);
  EXPECT_EQ(rounded_for_stl(m).triangles.size(), 0u);
  // Two triangles on the same corners turned the same way are not a fold: kept.
  TriangleMesh twice;
  twice.vertices = m.vertices;
  twice.triangles = {{0, 2, 1}, {2, 1, 0}};
  EXPECT_EQ(rounded_for_stl(twice).triangles.size(), 2u);
}

// ---------------------------------------------------------------- output folder

class IoStagedOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("zomefab-io-test-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(root_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  fs::path root_;
};

TEST_F(IoStagedOutput, AbsentUntilCommit) {
  const fs::path target = root_ / "out";
  auto s = StagedOutput::begin(target, false);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->staging().parent_path(), target.parent_path());
  EXPECT_EQ(s->staging().filename().string().rfind(".out.partial-", 0), 0u);
  ASSERT_TRUE(s->write("frame.json", "{}").ok());
  ASSERT_TRUE(s->write("sub/dir/file.txt", "hello").ok());
  EXPECT_FALSE(fs::exists(target));
  ASSERT_TRUE(s->commit().ok());
  EXPECT_TRUE(fs::is_directory(target));
  auto text = read_text_file(target / "sub/dir/file.txt");
  ASSERT_TRUE(text.ok()) << text.error().message;
  EXPECT_EQ(*text, "hello");
  EXPECT_EQ(entries(), (std::vector<std::string>{"out"}));
}

TEST_F(IoStagedOutput, NoPartialFolderLeftWithoutCommit) {
  {
    auto s = StagedOutput::begin(root_ / "out", false);
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_TRUE(s->write("a.txt", "x").ok());
    EXPECT_TRUE(fs::exists(s->staging()));
    StagedOutput moved = std::move(s.value());  // the move keeps one owner
    EXPECT_TRUE(fs::exists(moved.staging()));
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(IoStagedOutput, ExistingFolderRefusedWithoutReplace) {
  const fs::path target = root_ / "out";
  fs::create_directories(target);
  std::ofstream(target / "old.txt") << "old";
  auto s = StagedOutput::begin(target, false);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIo);
  EXPECT_NE(s.error().message.find("--force"), std::string::npos);
  EXPECT_TRUE(fs::exists(target / "old.txt"));
  EXPECT_EQ(entries(), (std::vector<std::string>{"out"}));
}

TEST_F(IoStagedOutput, ExistingFolderReplacedWithReplace) {
  const fs::path target = root_ / "out";
  fs::create_directories(target);
  std::ofstream(target / "old.txt") << "old";
  auto s = StagedOutput::begin(target, true);
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_TRUE(s->write("new.txt", "new").ok());
  EXPECT_TRUE(fs::exists(target / "old.txt"));  // untouched until commit
  ASSERT_TRUE(s->commit().ok());
  EXPECT_FALSE(fs::exists(target / "old.txt"));
  EXPECT_TRUE(fs::exists(target / "new.txt"));
  EXPECT_EQ(entries(), (std::vector<std::string>{"out"}));  // no .old- or .partial- left
}

TEST_F(IoStagedOutput, CreatesMissingParentAndRejectsEscapingNames) {
  const fs::path target = root_ / "a" / "b" / "out";
  auto s = StagedOutput::begin(target, false);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_FALSE(s->write("../escape.txt", "x").ok());
  EXPECT_FALSE(s->write("/abs.txt", "x").ok());
  ASSERT_TRUE(s->commit().ok());
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_FALSE(s->write("late.txt", "x").ok());
}

TEST_F(IoStagedOutput, ReadTextFileErrors) {
  auto r = read_text_file(root_ / "missing.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
  auto d = read_text_file(root_);
  ASSERT_FALSE(d.ok());
}

// Readers of untrusted input: inputs fuzz/ found (docs/robustness.md), each a clear error or a
// mesh, never a crash.
class IoFuzzFindings : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& bytes) {
    const fs::path p = fs::temp_directory_path() / ("zomefab-fuzzfound-" + std::to_string(::getpid()) + "-" + name);
    std::ofstream(p, std::ios::binary) << bytes;
    written_.push_back(p);
    return p;
  }
  ~IoFuzzFindings() override {
    for (const fs::path& p : written_) fs::remove(p);
  }
  std::vector<fs::path> written_;
};

// CGAL's ASCII OFF scanner read a COFF's colours out of bounds when the vertex lines held
// different numbers of entries (ASan: heap-buffer-overflow in File_scanner_OFF::scan_color), a
// negative colour index before its table, and cast a face index of 2.9e30 to size_t (UBSan).
// ASCII OFF is read by read_mesh itself: colours, normals and texture coordinates are ignored.
TEST_F(IoFuzzFindings, OffColoursAndTexturesAreIgnored) {
  const std::string body = "0 0 0 255 0 0\n1 0 0 7\n0 1 0\n0 0 1 -5\n3 0 2 1 -3\n3 0 1 3 1 2\n3 0 3 2\n3 1 2 3 0.5 0.5 0.5 1\n";
  for (const std::string& kw : {"COFF", "STCOFF", "CNOFF", "STOFF"}) {
    const std::string lines = kw == "CNOFF" ? "0 0 0 0 0 1 9\n1 0 0 0 0 1\n0 1 0 0 0 1 1 2 3\n0 0 1 0 0 1 -4\n"
                                              "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
                                            : body;
    auto m = read_mesh(write("tet.off", "# a comment\n" + kw + "\n4 4 0\n" + lines));
    ASSERT_TRUE(m.ok()) << kw << ": " << m.error().message;
    ASSERT_EQ(m->vertices.size(), 4u) << kw;
    EXPECT_EQ(m->vertices[3], Eigen::Vector3d(0, 0, 1)) << kw;
    EXPECT_EQ(m->triangles.size(), 4u) << kw;
  }
  // The input the fuzzer found: a COFF whose second vertex line has two numbers.
  auto bad = read_mesh(write("short.off", "COFF\n3 1 0\n0 0 0 1 1 1\n0 0 !\n1 0 0\n3 0 1 2\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kFormat);
  EXPECT_NE(bad.error().message.find("line 4: vertex 2 needs 3 numbers"), std::string::npos) << bad.error().message;
  auto huge = read_mesh(write("huge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 28888888888888888888888888888888\n"));
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.error().message.find("line 6: face 1 refers to a vertex that does not exist"), std::string::npos)
      << huge.error().message;
  // Binary OFF is refused (CGAL trusted its counts: 3.7e8 vertices in a 300-byte file).
  std::string binary = "OFF BINARY\n";
  binary.append("\x16\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x00", 12);
  binary += "\n0 0 0\n";
  auto bin = read_mesh(write("binary.off", binary));
  ASSERT_FALSE(bin.ok());
  EXPECT_NE(bin.error().message.find("binary OFF is not supported"), std::string::npos) << bin.error().message;
  // Counts on the keyword's line, homogeneous coordinates, a comment after the numbers.
  auto h = read_mesh(write("4off.off", "4OFF 3 1 0\n0 0 0 2\n2 0 0 2 # x = 1\n\n0 4 0 2\n3 0 1 2\n"));
  ASSERT_TRUE(h.ok()) << h.error().message;
  EXPECT_EQ(h->vertices[2], Eigen::Vector3d(0, 2, 0));
}

// read_stl looked for "solid" after the header's leading blanks: after 80 of them memcmp read
// past the 84 bytes it had (ASan: stack-buffer-overflow). A blank header is a binary STL's.
TEST_F(IoFuzzFindings, StlHeaderOfBlanks) {
  std::string bytes(80, ' ');
  const std::uint32_t count = 1;
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};  // normal, then three corners
  bytes.append(reinterpret_cast<const char*>(tri), sizeof tri);
  bytes.append(2, '\0');
  auto m = read_mesh(write("blanks.stl", bytes));
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->vertices.size(), 3u);
  EXPECT_EQ(m->triangles.size(), 1u);
  // The header alone (no room for "solid" after the blanks), with a count of 0.
  auto empty = read_mesh(write("blanks0.stl", std::string(80, ' ') + std::string(4, '\0')));
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("no triangles"), std::string::npos) << empty.error().message;
}

// CGAL's PLY reader gives a property to the last element: a property line before any element
// took back() of an empty vector (UBSan).
TEST_F(IoFuzzFindings, PlyPropertyBeforeAnyElement) {
  auto m = read_mesh(write("prop.ply", "ply\nformat ascii 1.0\nproperty float y\nelement vertex 3\nproperty float x\n"
                                       "element face 0\nend_header\n0\n1\n2\n"));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kFormat);
  EXPECT_NE(m.error().message.find("PLY header has a property before any element"), std::string::npos) << m.error().message;
}

// CGAL's PLY reader resizes a list to its count before reading it: a 497-byte file whose face
// said 1,172,321,806 indices made it allocate 4.7 GB (libFuzzer out-of-memory). A list count
// larger than the file (or negative) is refused, ASCII and binary.
TEST_F(IoFuzzFindings, PlyListCountLargerThanTheFile) {
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  for (const std::string& face : {"1172321806 0 1 2\n", "-3 0 1 2\n"}) {
    auto m = read_mesh(write("list.ply", header + face));
    ASSERT_FALSE(m.ok()) << face;
    EXPECT_NE(m.error().message.find("a PLY list count of"), std::string::npos) << m.error().message;
  }
  auto ok = read_mesh(write("list3.ply", header + "3 0 1 2\n"));
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->triangles.size(), 1u);
  // Binary little-endian: a uint32 count of 0xFFFFFFF0.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  bin.append(reinterpret_cast<const char*>(v), sizeof v);
  const std::uint32_t n = 0xFFFFFFF0u;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  bin.append(12, '\0');
  auto b = read_mesh(write("list.ply", bin));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("a PLY list count of 4294967280"), std::string::npos) << b.error().message;
}

}  // namespace
}  // namespace zomefab
