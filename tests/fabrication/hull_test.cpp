// The hull filter of the fit searches against its brute-force twin: CGAL's exact extreme points.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "hull_points.h"

namespace {

using Eigen::Vector3d;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

std::vector<Vector3d> extremePoints(const std::vector<Vector3d>& points) {
  std::vector<Kernel::Point_3> in, out;
  for (const auto& p : points) in.emplace_back(p.x(), p.y(), p.z());
  CGAL::extreme_points_3(in, std::back_inserter(out));
  std::vector<Vector3d> result;
  for (const auto& p : out) result.emplace_back(p.x(), p.y(), p.z());
  return result;
}

// Kept points: a subsequence of the input holding every exact hull vertex (so the same hull).
void expectSameHull(const std::vector<Vector3d>& points, std::size_t* kept = nullptr) {
  const std::vector<Vector3d> candidates = polyfab::fabrication::detail::hullCandidates(points);
  std::size_t next = 0;
  for (const auto& c : candidates) {
    while (next < points.size() && points[next] != c) ++next;
    ASSERT_LT(next, points.size()) << "not a subsequence of the input";
    ++next;
  }
  for (const auto& e : extremePoints(points))
    EXPECT_NE(std::find(candidates.begin(), candidates.end(), e), candidates.end())
        << "dropped a hull vertex (" << e.transpose() << ")";
  if (kept) *kept = candidates.size();
}

TEST(HullCandidates, KeepsEveryHullVertexOfRandomClouds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector3d> points;
    const Vector3d scale(1 + 50 * (u(rng) + 1), 1 + 5 * (u(rng) + 1), 0.01 + (u(rng) + 1));
    for (int i = 0; i < 2000; ++i) {
      const Vector3d p(u(rng), u(rng), u(rng));
      // Half on a sphere (all hull vertices), half inside.
      points.push_back((i % 2 ? p.normalized() : p * 0.7).cwiseProduct(scale) +
                       Vector3d(1000, -3, 7));
    }
    std::size_t kept = 0;
    expectSameHull(points, &kept);
    EXPECT_LT(kept, points.size()) << "nothing dropped from a cloud half inside";
  }
}

TEST(HullCandidates, DegenerateSets) {
  // Lattice points of a box (many coplanar, collinear and tied extreme points), a flat square
  // grid and a segment: nothing on the hull may go.
  std::vector<Vector3d> grid, flat, line;
  for (int x = 0; x <= 6; ++x)
    for (int y = 0; y <= 5; ++y) {
      for (int z = 0; z <= 4; ++z) grid.emplace_back(x, y * 0.5, z * 3);
      flat.emplace_back(x, y, 2);
    }
  for (int i = 0; i < 40; ++i) line.emplace_back(i, 2 * i, -i);
  std::size_t kept = 0;
  expectSameHull(grid, &kept);
  EXPECT_LT(kept, grid.size());  // the inner lattice points go
  EXPECT_EQ(polyfab::fabrication::detail::hullCandidates(flat).size(), flat.size());
  EXPECT_EQ(polyfab::fabrication::detail::hullCandidates(line).size(), line.size());
}

}  // namespace
