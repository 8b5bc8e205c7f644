// The calibration coupon: one solid whose nubs, after the union and the STL's float rounding,
// still fit their holes with exactly the clearance their labels say.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "zomefab/coupon.hpp"
#include "zomefab/label_text.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/peg.hpp"
#include "zomefab/printer.hpp"

using namespace zomefab;

namespace {

const CouponResult& default_coupon() {
  static const CouponResult r = [] {
    auto job = run_coupon_job({});
    if (!job) throw std::runtime_error(job.error().message);
    return std::move(*job);
  }();
  return r;
}

}  // namespace

TEST(Coupon, IsOneClosedSolidThatFitsEveryPrinter) {
  const CouponResult& c = default_coupon();
  ASSERT_TRUE(c.one_solid);
  MeshReport r = analyze_mesh(c.mesh);
  check_self_intersections(c.mesh, r);
  EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented() && r.outward());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_TRUE(r.self_intersections_checked);
  EXPECT_EQ(r.self_intersecting_pairs, 0u);
  for (const auto& v : c.mesh.vertices) EXPECT_EQ(v, v.cast<float>().cast<double>()) << "what is checked is what the STL holds";
  EXPECT_NEAR(r.bbox.min().z(), 0, 1e-12);
  for (const Printer& p : printers()) {
    EXPECT_LE(r.bbox.sizes().x() + 4, p.build_mm.x()) << p.name;
    EXPECT_LE(r.bbox.sizes().y() + 4, p.build_mm.y()) << p.name;
  }
  ASSERT_EQ(c.pegs.size(), 18u);
  ASSERT_EQ(c.files.size(), 2u);
  EXPECT_EQ(c.files[0].first, "coupon.stl");
  EXPECT_EQ(c.files[0].second.size(), 84 + 50 * c.mesh.triangles.size());
}

TEST(Coupon, NubsFitTheirHolesWithTheLabelledClearance) {
  const CouponResult& c = default_coupon();
  std::set<std::string> labels;
  for (const CouponPeg& peg : c.pegs) {
    labels.insert(std::string(color_name(peg.color)) + peg.label);
    EXPECT_EQ(peg.label, (peg.clearance_mm < 0.095 ? "0" : "") + std::to_string(std::lround(peg.clearance_mm * 100)));
    // The hole's outline in plate coordinates: the peg stands upside down (a half turn about x),
    // so its local y is the plate's -y.
    std::vector<Eigen::Vector2d> hole;
    for (const auto& q : hole_outline(peg.color)) hole.emplace_back(q.x(), -q.y());
    const std::size_t n = hole.size();
    std::vector<double> closest(n, 1e300);
    int nub_vertices = 0;
    for (const auto& v : c.mesh.vertices) {
      const Eigen::Vector2d d = v.head<2>() - peg.axis_mm;
      if (v.z() < peg.shoulder_z_mm + 1e-4 || d.norm() > 5) continue;  // above the shoulder: the nub
      ++nub_vertices;
      EXPECT_LE(v.z(), peg.tip_z_mm + 1e-5);
      for (std::size_t i = 0; i < n; ++i) {
        // The flipped outline runs clockwise: inward is to the right of each edge.
        const Eigen::Vector2d a = hole[i], b = hole[(i + 1) % n], e = (b - a).normalized();
        const double inside = -(e.x() * (d.y() - a.y()) - e.y() * (d.x() - a.x()));
        EXPECT_GE(inside, peg.clearance_mm - 1e-5) << color_name(peg.color) << " " << peg.label;
        closest[i] = std::min(closest[i], inside);
      }
    }
    EXPECT_GE(nub_vertices, static_cast<int>(2 * n)) << color_name(peg.color) << " " << peg.label;
    for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(closest[i], peg.clearance_mm, 1e-5) << color_name(peg.color) << " " << peg.label;
  }
  EXPECT_EQ(labels.size(), 18u);
}

TEST(Coupon, LayoutKeepsBallsAndLabelsApart) {
  const CouponResult& c = default_coupon();
  // Balls (18.8 mm across) on neighbouring pegs do not touch; every peg is inside the plate.
  for (std::size_t i = 0; i < c.pegs.size(); ++i)
    for (std::size_t j = i + 1; j < c.pegs.size(); ++j)
      EXPECT_GE((c.pegs[i].axis_mm - c.pegs[j].axis_mm).norm(), 18.8);
  const auto& plate = c.layout["plate_mm"];
  for (const CouponPeg& p : c.pegs) {
    EXPECT_GT(p.axis_mm.x() - peg_boss_radius(p.color), 0);
    EXPECT_LT(p.axis_mm.x() + peg_boss_radius(p.color), plate[0].get<double>());
    EXPECT_GT(p.axis_mm.y(), 0);
    EXPECT_LT(p.axis_mm.y() + peg_boss_radius(p.color), plate[1].get<double>());
  }
  EXPECT_EQ(c.layout["pegs"].size(), 18u);
  EXPECT_EQ(c.layout["rows"][0]["letter"], "B");
  EXPECT_EQ(c.layout["rows"][2]["letter"], "R");
}

TEST(Coupon, SameOptionsSameBytes) {
  auto again = run_coupon_job({});
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->files == default_coupon().files);
}

TEST(Coupon, BadListsAreRefused) {
  EXPECT_TRUE(parse_clearance_list("0.05,0.1,0.15").ok());
  EXPECT_EQ(parse_clearance_list("0.1, 0.2").ok(), false) << "no spaces: one item each";
  EXPECT_FALSE(parse_clearance_list("0.36").ok());
  EXPECT_FALSE(parse_clearance_list("nan").ok());
  EXPECT_FALSE(parse_clearance_list("0.1,0.10").ok());
  CouponOptions o;
  o.clearances_mm.clear();
  EXPECT_FALSE(run_coupon_job(o).ok());
  o.clearances_mm = {0.1};
  o.sink_mm = 3;  // deeper than the plate
  EXPECT_FALSE(run_coupon_job(o).ok());
}
