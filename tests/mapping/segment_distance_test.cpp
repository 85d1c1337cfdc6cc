// White-box test of the bucketed point-to-segments distance (private header) against the
// minimum over every segment.
#include "segment_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using polyfab::mapping::detail::pointSegmentDistance;
using polyfab::mapping::detail::SegmentDistance;

TEST(SegmentDistance, EqualsTheMinimumOverEverySegment) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-50, 50), len(0, 8);
  for (int round = 0; round < 20; ++round) {
    std::vector<Eigen::Vector2d> points;
    std::vector<std::array<int, 2>> segments;
    const int n = 1 + int(rng() % 200);
    for (int s = 0; s < n; ++s) {
      const Eigen::Vector2d a(u(rng), u(rng) * (round % 2 ? 0.1 : 1));  // thin boxes too
      const Eigen::Vector2d b = a + Eigen::Vector2d(len(rng), len(rng) - 4);
      points.push_back(a), points.push_back(s % 7 ? b : a);  // some of zero length
      segments.push_back({2 * s, 2 * s + 1});
    }
    const SegmentDistance distance(points, segments, 0.5 + round % 5);
    for (int q = 0; q < 200; ++q) {
      const Eigen::Vector2d p(2 * u(rng), 2 * u(rng));
      double best = HUGE_VAL;
      for (const auto& s : segments)
        best = std::min(best, pointSegmentDistance(p, points[s[0]], points[s[1]]));
      ASSERT_EQ(distance(p, HUGE_VAL), best);
      for (double cap : {0.5 * best, 2 * best}) ASSERT_EQ(distance(p, cap), std::min(cap, best));
    }
  }
}

TEST(SegmentDistance, NoSegmentsIsTheCap) {
  const std::vector<Eigen::Vector2d> points;
  const SegmentDistance distance(points, {}, 1);
  EXPECT_EQ(distance({1, 2}, 7.5), 7.5);
}

TEST(SegmentDistance, ClosestPointOnTheSegment) {
  EXPECT_DOUBLE_EQ(pointSegmentDistance({1, 1}, {0, 0}, {2, 0}), 1);
  EXPECT_DOUBLE_EQ(pointSegmentDistance({5, 4}, {0, 0}, {2, 0}), 5);
  EXPECT_DOUBLE_EQ(pointSegmentDistance({3, 4}, {0, 0}, {0, 0}), 5);
}

}  // namespace
