#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "frame/work_frame.hpp"
#include "shapes.hpp"
#include "zomefab/cube_lattice.hpp"
#include "zomefab/io.hpp"
#include "zomefab/optimize.hpp"
#include "zomefab/validate.hpp"

using namespace zomefab;

namespace {

struct Scene {
  TriangleMesh mesh;
  SurfaceDistance surface;
  FreeRegion region;
  SurfaceSamples samples;
  Frame initial;
  Scene(TriangleMesh m, std::size_t n_samples)
      : mesh(std::move(m)), surface(mesh), region(surface, FreeRegionSpec{}), samples(sample_surface(mesh, n_samples, 7)) {
    auto r = cube_lattice_frame(mesh, surface, CubeLatticeOptions{});
    if (!r) throw std::runtime_error(r.error().message);
    initial = r->frame;
  }
};

bool close(double a, double b) { return std::abs(a - b) <= 1e-7 * std::max(1.0, std::abs(b)); }

}  // namespace

TEST(Anneal, ForbiddenZoneAsTheAuthors) {
  const double L = 47.3;
  EXPECT_NEAR(forbidden_zone(L / 3, L), 0.0, 1e-12);             // minimum at L/3
  EXPECT_NEAR(forbidden_zone(L, L), L, 1e-9);                    // a·(2L/3)² = L at d = L
  EXPECT_DOUBLE_EQ(forbidden_zone(L + 1, L), 70.0);              // flat beyond L
  EXPECT_NEAR(distance_cost(10, L), 100 * (1 + forbidden_zone(10, L)), 1e-9);
}

TEST(Anneal, IncrementalEnergyEqualsFullRecomputationAfterThousandsOfMoves) {
  Scene sc(test::make_ellipsoid({0, 0, 0}, {140, 110, 90}), 400);
  AnnealOptions opt;
  detail::WorkFrame work(sc.initial, sc.region, sc.samples, opt);
  detail::Rng rng(11);
  int accepted = 0, rolled_back = 0;
  for (int i = 0; i < 6000; ++i) {
    const auto kind = static_cast<MoveKind>(rng.below(kMoveKinds));
    auto c = work.propose(kind, rng);
    if (!c || !work.valid(*c)) continue;
    work.apply(*c);
    if (rng.uniform() < 0.6) {
      work.commit();
      ++accepted;
    } else {
      work.rollback();
      ++rolled_back;
    }
    if (i % 500 == 0) {
      const auto problems = work.check_invariants();
      ASSERT_TRUE(problems.empty()) << problems.front();
    }
  }
  EXPECT_GT(accepted, 300);
  EXPECT_GT(rolled_back, 200);
  const auto problems = work.check_invariants();
  ASSERT_TRUE(problems.empty()) << problems.front();
  const EnergyTerms inc = work.energy();
  const EnergyTerms full = frame_energy(work.to_frame(), sc.samples, sc.region, opt.energy);
  EXPECT_TRUE(close(inc.dist, full.dist)) << inc.dist << " vs " << full.dist;
  EXPECT_TRUE(close(inc.reg, full.reg)) << inc.reg << " vs " << full.reg;
  EXPECT_TRUE(close(inc.val, full.val)) << inc.val << " vs " << full.val;
  EXPECT_TRUE(close(inc.sim, full.sim)) << inc.sim << " vs " << full.sim;
  EXPECT_TRUE(close(inc.total, full.total));
}

TEST(Anneal, RandomMovesOnRandomShapesKeepEveryInvariant) {
  detail::Rng shape_rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Vector3d radii(100 + 80 * shape_rng.uniform(), 100 + 80 * shape_rng.uniform(), 90 + 60 * shape_rng.uniform());
    Scene sc(trial % 2 ? test::make_ellipsoid({0, 0, 0}, radii) : test::make_box({0, 0, 0}, 2 * radii), 150);
    AnnealOptions opt;
    detail::WorkFrame work(sc.initial, sc.region, sc.samples, opt);
    detail::Rng rng(100 + static_cast<std::uint64_t>(trial));
    int accepted = 0;
    for (int i = 0; i < 1500; ++i) {
      auto c = work.propose(static_cast<MoveKind>(rng.below(kMoveKinds)), rng);
      if (!c || !work.valid(*c)) continue;
      work.apply(*c);
      if (rng.uniform() < 0.5) {
        work.rollback();
        continue;
      }
      work.commit();
      ++accepted;
      const auto problems = work.check_invariants();
      ASSERT_TRUE(problems.empty()) << "trial " << trial << " move " << i << ": " << problems.front();
      // The frame itself: real parts, holes, no collisions, inside, connected.
      if (accepted % 10 == 0) {
        const ValidationReport v = validate_frame(work.to_frame(), &sc.surface);
        ASSERT_TRUE(v.ok()) << "trial " << trial << " after " << accepted << " moves: " << v.problems.front();
      }
    }
    EXPECT_GT(accepted, 50) << trial;
    const ValidationReport v = validate_frame(work.to_frame(), &sc.surface);
    EXPECT_TRUE(v.ok()) << v.problems.front();
  }
}

TEST(Anneal, LowersTheEnergyAndStaysValid) {
  Scene sc(test::make_ellipsoid({0, 0, 0}, {160, 120, 100}), 800);
  AnnealOptions opt;
  opt.cooling_every = 100;  // the paper's schedule: 1 → 0.001, x0.99 every 100 = 68,800 proposals
  auto r = anneal_frame(sc.initial, sc.region, sc.samples, opt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_LT(r->after.total, r->before.total);
  EXPECT_LT(r->after.dist, r->before.dist);
  EXPECT_EQ(r->proposals, 68800);
  const ValidationReport v = validate_frame(r->frame, &sc.surface);
  EXPECT_TRUE(v.ok()) << v.problems.front();
  std::int64_t accepted = 0;
  for (const auto& m : r->moves) accepted += m.accepted;
  EXPECT_GT(accepted, 100);
}

TEST(Anneal, SameSeedSameFrameOtherSeedOtherFrame) {
  Scene sc(test::make_ellipsoid({0, 0, 0}, {150, 120, 100}), 500);
  AnnealOptions opt;
  opt.cooling_every = 100;
  opt.t_end = 0.2;
  auto a = anneal_frame(sc.initial, sc.region, sc.samples, opt);
  auto b = anneal_frame(sc.initial, sc.region, sc.samples, opt);
  opt.seed = 2;
  auto c = anneal_frame(sc.initial, sc.region, sc.samples, opt);
  ASSERT_TRUE(a && b && c);
  EXPECT_TRUE(frame_to_json(a->frame).dump() == frame_to_json(b->frame).dump());
  EXPECT_FALSE(frame_to_json(a->frame).dump() == frame_to_json(c->frame).dump());
}

TEST(Anneal, InventoryCapsAreRespected) {
  Scene sc(test::make_ellipsoid({0, 0, 0}, {160, 120, 100}), 500);
  AnnealOptions opt;
  opt.cooling_every = 100;
  opt.t_end = 0.05;
  auto inv = parse_inventory("basic");
  ASSERT_TRUE(inv);
  EXPECT_EQ(*inv->balls, 30);
  EXPECT_EQ(inv->struts.at("B0"), 15);
  opt.inventory = *inv;
  auto r = anneal_frame(sc.initial, sc.region, sc.samples, opt);
  ASSERT_TRUE(r);
  EXPECT_TRUE(inventory_excess(r->frame, *inv).empty());
  EXPECT_TRUE(validate_frame(r->frame, &sc.surface).ok());
}

TEST(Anneal, ParseInventory) {
  const auto dir = std::filesystem::temp_directory_path() / ("zomefab-inv-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "kit.csv") << "part,count\nball,40\nB0,20\nY1,5\n"; }
  { std::ofstream(dir / "kit.json") << R"({"ball": 10, "R00": 4})"; }
  { std::ofstream(dir / "bad.csv") << "B9,3\n"; }
  auto csv = parse_inventory((dir / "kit.csv").string());
  ASSERT_TRUE(csv) << csv.error().message;
  EXPECT_EQ(*csv->balls, 40);
  EXPECT_EQ(csv->struts.at("Y1"), 5);
  auto js = parse_inventory((dir / "kit.json").string());
  ASSERT_TRUE(js);
  EXPECT_EQ(js->struts.at("R00"), 4);
  EXPECT_FALSE(parse_inventory((dir / "bad.csv").string()));
  EXPECT_FALSE(parse_inventory("nosuchkit"));
  EXPECT_EQ(*parse_inventory("creator1:2")->balls, 120);
  EXPECT_FALSE(parse_inventory("basic:0"));
  { std::ofstream(dir / "trailing.csv") << "part,count\nball,12abc\n"; }
  { std::ofstream(dir / "crlf.csv") << "part,count\r\nball,12 \r\n"; }
  EXPECT_FALSE(parse_inventory((dir / "trailing.csv").string()));  // not read as 12
  auto crlf = parse_inventory((dir / "crlf.csv").string());
  ASSERT_TRUE(crlf) << crlf.error().message;
  EXPECT_EQ(*crlf->balls, 12);
  // Counts past an int overflowed it (UBSan: 30 * 99999999 in "basic:99999999"; a file's
  // 5000000000 wrapped to 705032704): more than a million of a part is refused.
  const auto many_kits = parse_inventory("basic:99999999");
  ASSERT_FALSE(many_kits);
  EXPECT_NE(many_kits.error().message.find("from 1 to 33333"), std::string::npos) << many_kits.error().message;
  EXPECT_EQ(*parse_inventory("basic:33333")->balls, 999990);
  { std::ofstream(dir / "huge.csv") << "ball,5000000000\n"; }
  { std::ofstream(dir / "huge.json") << R"({"B0": 5000000000})"; }
  for (const char* f : {"huge.csv", "huge.json"}) {
    const auto huge = parse_inventory((dir / f).string());
    ASSERT_FALSE(huge) << f;
    EXPECT_NE(huge.error().message.find("more than 1000000 of a part"), std::string::npos) << huge.error().message;
  }
  std::filesystem::remove_all(dir);
}
