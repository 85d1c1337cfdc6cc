// The hull filter of the fit searches against its brute-force twin: CGAL's exact extreme points.
// Its version for unions of parts (the plan's clusters of pieces) against the filter of their
// concatenation, its shortcuts against the plain test of every point, and the extents of a union
// (box and rotation bound) from the parts against those of all the points and of the filtered
// ones, and the inner bounds on them from the parts' summaries alone.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>
#include <gtest/gtest.h>
#include <polyfab/fabrication/fit.h>

#include <Eigen/Geometry>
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

// Pieces of a model as the plan sees them: the surfaces of a row of boxes (grid points: coplanar
// faces, tied extremes, shared faces between neighbours) and of blobs (every point on the hull),
// turned (or not) and moved by @a seed, each piece one part; some parts empty or shorter than a
// run.
std::vector<std::vector<Vector3d>> pieceParts(unsigned seed, double offset) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  // Half the time axis-aligned: faces of coplanar points, ties along the frame's axes.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(seed % 2 ? 0.0 : 0.3 * u(rng), Vector3d(u(rng), u(rng), 1).normalized())
          .toRotationMatrix();
  std::vector<std::vector<Vector3d>> parts;
  const int boxes = 3 + int(rng() % 6);
  for (int b = 0; b < boxes; ++b) {
    std::vector<Vector3d> part;
    const int n = 1 + int(rng() % 6);
    for (int x = 0; x <= n; ++x)
      for (int y = 0; y <= n; ++y)
        for (int z = 0; z <= n; ++z)
          if (x == 0 || y == 0 || z == 0 || x == n || y == n || z == n)
            part.push_back(turn * Vector3d(b * 10 + 10.0 * x / n, 7.0 * y / n, 4.0 * z / n) +
                           Vector3d::Constant(offset));
    parts.push_back(std::move(part));
    if (rng() % 4 == 0) parts.emplace_back();  // an empty part
  }
  for (int b = 0; b < 3; ++b) {
    std::vector<Vector3d> part;
    const int n = int(rng() % 300);
    const Vector3d centre(30 * b, 10 * u(rng), 6);
    for (int i = 0; i < n; ++i)
      part.push_back(turn * (centre + 4 * Vector3d(u(rng), u(rng), u(rng)).normalized()) +
                     Vector3d::Constant(offset));
    parts.push_back(std::move(part));
  }
  // A drum: flat caps of random points (coplanar, and a near-identity frame's extremes on them
  // are no extremes along the 14 directions).
  std::vector<Vector3d> drum;
  for (int i = 0; i < 400; ++i) {
    const double a = 3.14159 * u(rng), r = 3 * std::sqrt(0.5 * (u(rng) + 1));
    const double x = i % 3 == 0 ? -8.0 : i % 3 == 1 ? -2.0 : -8.0 + 3 * (u(rng) + 1);
    drum.push_back(turn * Vector3d(x, r * std::cos(a), 4 + r * std::sin(a)) +
                   Vector3d::Constant(offset));
  }
  parts.push_back(std::move(drum));
  std::shuffle(parts.begin(), parts.end(), rng);
  return parts;
}

TEST(HullCandidates, UnionOfPartsIsTheFilterOfTheirConcatenation) {
  using namespace polyfab::fabrication;
  std::size_t skipped = 0, total = 0;
  for (unsigned seed = 0; seed < 60; ++seed) {
    const auto parts = pieceParts(seed, seed % 3 == 0 ? 1e4 : -20.0 * seed);
    std::vector<Vector3d> all;
    std::vector<detail::HullExtremes> summaries;
    for (const auto& p : parts) {
      all.insert(all.end(), p.begin(), p.end());
      summaries.push_back(detail::hullExtremes(p));
    }
    // Every prefix of parts is a union too (the small ones fall below the filter's minimum).
    for (std::size_t count = 1; count <= parts.size(); ++count) {
      std::vector<const std::vector<Vector3d>*> pointers;
      std::vector<const detail::HullExtremes*> extremes;
      std::vector<Vector3d> concatenation;
      for (std::size_t k = 0; k < count; ++k) {
        pointers.push_back(&parts[k]);
        extremes.push_back(&summaries[k]);
        concatenation.insert(concatenation.end(), parts[k].begin(), parts[k].end());
      }
      const std::vector<Vector3d> expected = detail::hullCandidates(concatenation);
      ASSERT_EQ(detail::hullCandidates(pointers, extremes, false), expected) << seed;
      ASSERT_EQ(detail::hullCandidates(pointers, extremes), expected) << seed << " " << count;
      total += concatenation.size();
      skipped += concatenation.size() - expected.size();
      // The extents in a frame, to the bit, from the parts, from the concatenation and from the
      // filtered points; the first three are the box: the lattice frame, slight and large turns.
      std::mt19937 rng(seed * 31 + unsigned(count));
      std::uniform_real_distribution<double> u(-1, 1);
      for (double angle : {0.0, 1e-9, 0.01, 0.7}) {
        const Eigen::Matrix3d axes =
            Eigen::AngleAxisd(angle, Vector3d(u(rng), u(rng), u(rng)).normalized())
                .toRotationMatrix();
        const detail::FrameExtents a = detail::frameExtents(concatenation, axes);
        const detail::FrameExtents b = detail::frameExtents(pointers, extremes, axes);
        const detail::FrameExtents c = detail::frameExtents(expected, axes);
        ASSERT_TRUE((a.lo == b.lo).all() && (a.hi == b.hi).all()) << seed << " " << angle;
        ASSERT_TRUE((a.lo == c.lo).all() && (a.hi == c.hi).all()) << seed << " " << angle;
        const OrientedBox box = boxInFrame(concatenation, axes);
        const detail::FrameExtents three = detail::frameExtents(pointers, extremes, axes, 3);
        ASSERT_EQ(detail::frameBox(three, axes).lo, box.lo);
        ASSERT_EQ(detail::frameBox(three, axes).hi, box.hi);
        // The extreme points' extents, from the summaries alone, lie inside.
        const detail::FrameExtents inner = detail::frameExtents(pointers, extremes, axes, 0);
        ASSERT_TRUE((a.lo <= inner.lo).all() && (inner.hi <= a.hi).all()) << seed;
      }
    }
  }
  EXPECT_GT(skipped, total / 4) << "the unions' filter dropped almost nothing: a weak test";
}

}  // namespace
