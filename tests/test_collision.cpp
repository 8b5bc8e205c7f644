#include <gtest/gtest.h>

#include <random>

#include "shapes.hpp"
#include "zomefab/collision.hpp"

using namespace zomefab;
using Eigen::Vector3d;

TEST(Collision, SegmentDistances) {
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}), 1.0, 1e-12);   // parallel
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {2, 0, 0}, {1, -1, 3}, {1, 1, 3}), 3.0, 1e-12);  // skew
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {4, 0, 0}), 2.0, 1e-12);   // collinear
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {0, 0, 0}, {0, 2, 0}, {0, 2, 0}), 2.0, 1e-12);   // points
  EXPECT_NEAR(point_segment_distance({0.5, 2, 0}, {0, 0, 0}, {1, 0, 0}), 2.0, 1e-12);
  EXPECT_NEAR(point_segment_distance({-3, 4, 0}, {0, 0, 0}, {1, 0, 0}), 5.0, 1e-12);
}

TEST(Collision, RulesForIncidentParts) {
  const PartShape ball{{0, 0, 0}, {0, 0, 0}, 9.4, 0, 0};
  const PartShape own{{0, 0, 0}, {46, 0, 0}, 3.2, 0, 1};
  const PartShape other{{0, 0, 0}, {0, 46, 0}, 3.2, 0, 2};
  const PartShape through{{-20, 0, 0}, {20, 0, 0}, 3.2, 5, 6};
  EXPECT_FALSE(parts_collide(ball, own, 1.0));       // a strut in its own ball
  EXPECT_FALSE(parts_collide(own, other, 1.0));      // two struts of one ball
  EXPECT_TRUE(parts_collide(ball, through, 1.0));    // a strut through a foreign ball
  EXPECT_TRUE(parts_collide(own, through, 1.0));     // crossing struts
  const PartShape far{{0, 0, 30}, {46, 0, 30}, 3.2, 7, 8};
  EXPECT_FALSE(parts_collide(own, far, 1.0));
  // Clearance decides: axes 7.4 mm apart, radii 3.2 + 3.2 = 6.4.
  const PartShape near{{0, 7.4, 10}, {46, 7.4, 10}, 3.2, 7, 8};
  const PartShape near2{{0, 0, 10}, {46, 0, 10}, 3.2, 9, 10};
  EXPECT_FALSE(parts_collide(near, near2, 0.5));
  EXPECT_TRUE(parts_collide(near, near2, 1.5));
}

TEST(Collision, CubeFrameIsFreeOfCollisions) {
  const Frame f = test::make_cube_frame();
  const CollisionIndex index = index_frame(f);
  EXPECT_EQ(index.size(), 8u + 12u);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(index.is_free(ball_shape(f, i))) << i;
  for (int s = 0; s < 12; ++s) EXPECT_TRUE(index.is_free(strut_shape(f, s))) << s;
  // A foreign ball in the middle of the cube's bottom face touches nothing; one on an edge does.
  const Eigen::Vector3d face = 0.5 * (f.ball_mm(0) + f.ball_mm(3));
  EXPECT_TRUE(index.is_free({face, face, 9.4, 100, 100}));
  const Eigen::Vector3d edge = 0.5 * (f.ball_mm(0) + f.ball_mm(1));
  EXPECT_FALSE(index.is_free({edge, edge, 9.4, 100, 100}));
}

TEST(Collision, IndexAgreesWithBruteForceOnRandomParts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 200);
  std::vector<PartShape> parts;
  for (int i = 0; i < 300; ++i) {
    const Vector3d a(u(rng), u(rng), u(rng));
    const Vector3d d = Vector3d(u(rng) - 100, u(rng) - 100, u(rng) - 100).normalized() * (i % 3 == 0 ? 0.0 : 20 + u(rng) / 4);
    parts.push_back({a, a + d, i % 3 == 0 ? 9.4 : 3.2, 2 * i, i % 3 == 0 ? 2 * i : 2 * i + 1});
  }
  CollisionIndex index(24.0, 1.0);
  for (int i = 0; i < 200; ++i) index.insert(i, parts[static_cast<std::size_t>(i)]);
  index.remove(17);
  index.remove(18);
  for (std::size_t q = 200; q < parts.size(); ++q) {
    std::vector<int> brute;
    for (int i = 0; i < 200; ++i)
      if (i != 17 && i != 18 && parts_collide(parts[q], parts[static_cast<std::size_t>(i)], 1.0)) brute.push_back(i);
    EXPECT_EQ(index.colliding(parts[q]), brute) << q;
  }
}
