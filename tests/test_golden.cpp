#include <gtest/gtest.h>

#include <cmath>
#include <unordered_set>

#include "zomefab/golden.hpp"

using namespace zomefab;

TEST(Golden, PhiSquaredIsPhiPlusOne) {
  const Golden phi = Golden::phi();
  EXPECT_EQ(phi * phi, (phi + Golden{1, 0}));
}

TEST(Golden, PhiPowersFollowFibonacci) {
  // φ^k = F(k-1) + F(k) φ
  EXPECT_EQ(Golden::phi_pow(0), (Golden{1, 0}));
  EXPECT_EQ(Golden::phi_pow(1), (Golden{0, 1}));
  EXPECT_EQ(Golden::phi_pow(2), (Golden{1, 1}));
  EXPECT_EQ(Golden::phi_pow(5), (Golden{3, 5}));
  EXPECT_EQ(Golden::phi_pow(-1), (Golden{-1, 1}));
  EXPECT_EQ(Golden::phi_pow(-2), (Golden{2, -1}));
  for (int k = -8; k <= 12; ++k) {
    EXPECT_EQ(Golden::phi_pow(k + 1), Golden::phi_pow(k) + Golden::phi_pow(k - 1)) << k;
    EXPECT_EQ(Golden::phi_pow(k) * Golden::phi_pow(-k), (Golden{1, 0})) << k;
    EXPECT_NEAR(Golden::phi_pow(k).to_double(), std::pow(kPhi, k), 1e-9 * std::pow(kPhi, std::abs(k)));
  }
}

TEST(Golden, SignIsExactWhereDoublesAreClose) {
  // F(n) - F(n-1)·φ = ψ^(n-1) with ψ = 1 - φ = -1/φ: tiny, alternating in sign, far below
  // what a double can resolve once n is large.
  std::int64_t f_prev = 1, f = 1;  // F(1), F(2)
  for (int n = 2; n < 80; ++n) {
    const Golden g{f, -f_prev};
    EXPECT_EQ(g.sign(), (n - 1) % 2 == 0 ? 1 : -1) << n;
    const std::int64_t next = f + f_prev;
    f_prev = f;
    f = next;
  }
}

TEST(Golden, SignMatchesDoublesOnAGrid) {
  for (int a = -30; a <= 30; ++a)
    for (int b = -30; b <= 30; ++b) {
      const Golden g{a, b};
      const double d = g.to_double();
      const int s = d > 1e-9 ? 1 : (d < -1e-9 ? -1 : 0);
      EXPECT_EQ(g.sign(), s) << a << " " << b;
    }
}

TEST(Golden, OrderingIsByValue) {
  EXPECT_LT((Golden{0, 1}), (Golden{2, 0}));   // φ < 2
  EXPECT_GT((Golden{0, 1}), (Golden{1, 0}));   // φ > 1
  EXPECT_LT((Golden{-1, 1}), (Golden{1, 0}));  // 1/φ < 1
}

TEST(Golden, ExactDivision) {
  const Golden x{3, 5};
  EXPECT_EQ(x.divide_exact(Golden::phi()), (Golden::phi_pow(4)));
  EXPECT_EQ((Golden{6, 4}).divide_exact(Golden{2, 0}), (Golden{3, 2}));
  EXPECT_FALSE((Golden{1, 0}).divide_exact(Golden{2, 0}).has_value());
  EXPECT_FALSE((Golden{1, 0}).divide_exact(Golden{0, 0}).has_value());
  for (int a = -5; a <= 5; ++a)
    for (int b = -5; b <= 5; ++b) {
      const Golden d{a, b};
      if (d.is_zero()) continue;
      const Golden q{7, -3};
      EXPECT_EQ((q * d).divide_exact(d), q);
    }
}

TEST(Golden, ParseAndPrint) {
  EXPECT_EQ(*Golden::parse("2", "4"), (Golden{2, 4}));
  EXPECT_EQ(*Golden::parse("-4/2", "6/3"), (Golden{-2, 2}));
  EXPECT_FALSE(Golden::parse("1/2", "0").has_value());
  EXPECT_FALSE(Golden::parse("x", "0").has_value());
  EXPECT_EQ((Golden{-3, 7}).to_string(), "-3 7");
  const GVec3 v{{1, 2}, {3, 4}, {-5, 6}};
  EXPECT_EQ(v.to_string(), "1 2 3 4 -5 6");
}

TEST(Golden, HashDistinguishesAndAgrees) {
  std::unordered_set<GVec3, GVec3Hash> set;
  for (int a = -4; a <= 4; ++a)
    for (int b = -4; b <= 4; ++b)
      for (int c = -4; c <= 4; ++c) set.insert(GVec3{{a, b}, {c, 0}, {b, a}});
  EXPECT_EQ(set.size(), 9u * 9u * 9u);
  EXPECT_TRUE(set.count(GVec3{{1, 2}, {3, 0}, {2, 1}}));
  EXPECT_EQ(GVec3Hash{}(GVec3{{1, 2}, {3, 0}, {2, 1}}), GVec3Hash{}(GVec3{{1, 2}, {3, 0}, {2, 1}}));
}

TEST(Golden, VectorDotAndNorm) {
  const GVec3 v{{0, 1}, {1, 0}, {0, 0}};  // red axis (φ, 1, 0)
  EXPECT_EQ(v.norm2(), (Golden{2, 1}));    // φ² + 1 = φ + 2
  EXPECT_NEAR(std::sqrt(v.norm2().to_double()), 1.902113, 1e-6);
}
