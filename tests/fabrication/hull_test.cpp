// The hull filter of the fit searches against its brute-force twin: CGAL's exact extreme points.
// Its version for unions of parts (the plan's clusters of pieces) against the filter of their
// concatenation, its shortcuts against the plain test of every point, and the extents of a union
// (box and rotation bound) from the parts against those of all the points and of the filtered
// ones, and the inner bounds on them from the parts' summaries alone; the points turned into a
// frame for the rotation searches (from the parts too), and those searches on all the points and
// on the filtered ones; the rotation bound that settles most fit tests, against a sweep of turns.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>
#include <gtest/gtest.h>
#include <polyfab/fabrication/fit.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <map>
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
  std::size_t skipped = 0, total = 0, fitting = 0, searched = 0;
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
        // Its other keys, and all those of the union's extreme points, lie inside (the rotation
        // bound reads them).
        ASSERT_TRUE((a.lo <= three.lo).all() && (three.hi <= a.hi).all()) << seed;
        const detail::FrameExtents seeds = detail::seedExtents(pointers, extremes, axes);
        ASSERT_TRUE((a.lo <= seeds.lo).all() && (seeds.hi <= a.hi).all()) << seed;
        ASSERT_TRUE((seeds.lo.tail(6) == three.lo.tail(6)).all()) << seed;
        ASSERT_TRUE((seeds.hi.tail(6) == three.hi.tail(6)).all()) << seed;
        // The extreme points' extents, from the summaries alone, lie inside.
        const detail::FrameExtents inner = detail::frameExtents(pointers, extremes, axes, 0);
        ASSERT_TRUE((a.lo <= inner.lo).all() && (inner.hi <= a.hi).all()) << seed;
        // The points turned into the frame once for the rotation searches: the same extents,
        // and the first point at each.
        const detail::FramedPoints framed = detail::inFrame(concatenation, axes);
        ASSERT_TRUE((framed.extents.lo == a.lo).all() && (framed.extents.hi == a.hi).all());
        const detail::FramedPoints fromParts = detail::inFrame(pointers, axes);
        ASSERT_EQ(fromParts.q, framed.q) << seed;
        ASSERT_TRUE((fromParts.extents.lo == a.lo).all() && (fromParts.extents.hi == a.hi).all());
        ASSERT_EQ(fromParts.low, framed.low) << seed;
        ASSERT_EQ(fromParts.high, framed.high) << seed;
        for (int j = 0; j < 9; ++j) {
          const auto key = [&](std::size_t i) { return detail::frameKeys(framed.q[i])[j]; };
          std::size_t low = 0, high = 0;
          for (std::size_t i = 1; i < concatenation.size(); ++i) {
            if (key(i) < key(low)) low = i;
            if (key(i) > key(high)) high = i;
          }
          ASSERT_EQ(framed.low[std::size_t(j)], low) << seed << " key " << j;
          ASSERT_EQ(framed.high[std::size_t(j)], high) << seed << " key " << j;
        }
        // The fit test about the frame sees the hull only: all the points or the filtered ones
        // give the same verdict and box (a usable box a little smaller than the union's box, or
        // as large, so that some unions fit and some do not).
        const Vector3d usable = box.size() * (0.9 + 0.05 * double(count % 4));
        const detail::FramedPoints filtered = detail::inFrame(expected, axes);
        const BoxSearch s1 = detail::firstFitAboutFrame(framed, usable, 30, box);
        const BoxSearch s2 = detail::firstFitAboutFrame(filtered, usable, 30, box);
        ASSERT_EQ(s1.fits, s2.fits) << seed << " " << angle;
        ASSERT_EQ(s1.fitting.lo, s2.fitting.lo) << seed << " " << angle;
        ASSERT_EQ(s1.fitting.hi, s2.fitting.hi) << seed << " " << angle;
        fitting += s1.fits;
        searched += 1;
      }
    }
  }
  EXPECT_GT(skipped, total / 4) << "the unions' filter dropped almost nothing: a weak test";
  EXPECT_GT(fitting, searched / 5) << "too few unions fit: a weak test";
  EXPECT_LT(fitting, searched * 4 / 5) << "too many unions fit: a weak test";
}

// Whether a box turned about axis k of the identity frame by one of @a samples even angles fits
// @a usable: every point's extent along the turned sides, by brute force.
bool someTurnFits(const std::vector<Vector3d>& points, int k, const Vector3d& usable, int samples) {
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  for (int s = 0; s < samples; ++s) {
    const double t = M_PI * s / samples, c = std::cos(t), n = std::sin(t);
    Vector3d lo = Vector3d::Constant(INFINITY), hi = -lo;
    for (const auto& p : points) {
      const Vector3d q(c * p[a] + n * p[b], -n * p[a] + c * p[b], p[k]);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    if (polyfab::fabrication::fitsIn(hi - lo, usable)) return true;
  }
  return false;
}

// The rotation bound that settles most fit tests before any hull: it never refuses a set that
// some turn about an axis fits (a brute-force sweep of turns), and it is tighter than the
// rectangle's diagonal alone: a round section of diameter d fits no square of side s below d,
// and the four directions it reads refuse every d above 1.307 s (the diagonal only above 1.414 s).
TEST(RotationBound, NeverRefusesAFittingTurnAndRefusesRoundSections) {
  using namespace polyfab::fabrication;
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  std::size_t refused = 0;
  for (unsigned seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> u(0.3, 1.6);
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(u(rng) * 2, Vector3d(g(rng), g(rng), g(rng)).normalized())
            .toRotationMatrix();
    const Vector3d scale(u(rng) * 3, u(rng) * 2, u(rng));
    std::vector<Vector3d> points(40);
    for (auto& p : points) p = turn * Vector3d(g(rng), g(rng), g(rng)).cwiseProduct(scale);
    const detail::FrameExtents e = detail::inFrame(points, identity).extents;
    const Vector3d size = e.hi.head<3>() - e.lo.head<3>();
    const Vector3d usable = Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(size) * 1.1;
    if (!detail::noRotationFits(e, usable)) continue;
    ++refused;
    for (int k = 0; k < 3; ++k) ASSERT_FALSE(someTurnFits(points, k, usable, 3600)) << seed;
  }
  EXPECT_GT(refused, 30u) << "the bound refused almost nothing: a weak test";
  // Points around a circle of diameter 1 in (x, y), a long axis along z.
  std::vector<Vector3d> round;
  for (int i = 0; i < 720; ++i) {
    const double t = 2 * M_PI * i / 720;
    round.emplace_back(0.5 * std::cos(t), 0.5 * std::sin(t), i % 2 ? 0.0 : 10.0);
  }
  const detail::FrameExtents e = detail::inFrame(round, identity).extents;
  EXPECT_TRUE(detail::noRotationFits(e, Vector3d(1 / 1.32, 1 / 1.32, 20)));
  EXPECT_FALSE(detail::noRotationFits(e, Vector3d(1 / 1.30, 1 / 1.30, 20)));
  EXPECT_FALSE(someTurnFits(round, 2, Vector3d(1 / 1.30, 1 / 1.30, 20), 3600));
  EXPECT_TRUE(someTurnFits(round, 2, Vector3d(1, 1, 20), 3600));
}

}  // namespace

namespace {

// The surface of the cube [0, n]^3, every face an n x n grid of squares split in two, outward,
// vertices shared (integer coordinates: flat faces are exactly flat).
struct GridCube {
  std::vector<Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
};

GridCube gridCube(int n) {
  GridCube c;
  std::map<std::array<int, 3>, int> index;
  const auto vertex = [&](const std::array<int, 3>& p) {
    const auto [it, added] = index.emplace(p, int(c.points.size()));
    if (added) c.points.emplace_back(p[0], p[1], p[2]);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          std::array<int, 4> q;
          const int corners[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> p{};
            p[axis] = side * n;
            p[u] = corners[k][0];
            p[v] = corners[k][1];
            q[k] = vertex(p);
          }
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            c.triangles.push_back({q[0], q[1], q[2]});
            c.triangles.push_back({q[0], q[2], q[3]});
          } else {
            c.triangles.push_back({q[0], q[2], q[1]});
            c.triangles.push_back({q[0], q[3], q[2]});
          }
        }
    }
  return c;
}

TEST(SurfaceHullPoints, DropsTheInsideOfFlatFacesAndKeepsEdgesAndCorners) {
  const int n = 6;
  const GridCube cube = gridCube(n);
  const std::vector<Vector3d> kept =
      polyfab::fabrication::detail::surfaceHullPoints(cube.points, cube.triangles);
  // The vertices on the cube's edges remain (their fans bend), in input order; none inside a face.
  std::vector<Vector3d> edges;
  for (const auto& p : cube.points) {
    int onBorder = 0;
    for (int a = 0; a < 3; ++a) onBorder += p[a] == 0 || p[a] == n;
    if (onBorder >= 2) edges.push_back(p);
  }
  EXPECT_EQ(kept, edges);
  EXPECT_EQ(kept.size(), std::size_t(12 * (n - 1) + 8));
  // The brute-force twin: every exact extreme point of the whole surface is kept.
  for (const auto& e : extremePoints(cube.points))
    EXPECT_NE(std::find(kept.begin(), kept.end(), e), kept.end()) << e.transpose();
}

TEST(SurfaceHullPoints, TurnedCubeKeepsTheHullToRounding) {
  const GridCube cube = gridCube(5);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  const Eigen::Matrix3d turn =
      Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().matrix();
  std::vector<Vector3d> points;
  for (const auto& p : cube.points) points.push_back(turn * p + Vector3d(3, -7, 11));
  const std::vector<Vector3d> kept =
      polyfab::fabrication::detail::surfaceHullPoints(points, cube.triangles);
  EXPECT_EQ(kept.size(), std::size_t(12 * 4 + 8));  // rounding leaves the faces flat to 1e-9
  // Every direction's support is the same to rounding, and every exact extreme point is kept
  // or within rounding of a kept point's support.
  for (int k = 0; k < 2000; ++k) {
    const Vector3d d = Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    double all = -INFINITY, some = -INFINITY;
    for (const auto& p : points) all = std::max(all, d.dot(p));
    for (const auto& p : kept) some = std::max(some, d.dot(p));
    ASSERT_LE(some, all);
    ASSERT_GE(some, all - 1e-12 * 20) << k;
  }
}

TEST(SurfaceHullPoints, KeepsOpenAndBentFans) {
  // A flat square grid (open: its border fans are not closed) and the same grid folded along
  // its middle line: only the flat closed fans go.
  const int n = 4;
  std::vector<Vector3d> flat, folded;
  std::vector<std::array<int, 3>> triangles;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      flat.emplace_back(i, j, 0);
      folded.emplace_back(i, j, i <= n / 2 ? 0.0 : double(i - n / 2));
    }
  const auto id = [&](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const auto keptOf = [&](const std::vector<Vector3d>& points) {
    return polyfab::fabrication::detail::surfaceHullPoints(points, triangles).size();
  };
  EXPECT_EQ(keptOf(flat), std::size_t(4 * n));              // the border only
  EXPECT_EQ(keptOf(folded), std::size_t(4 * n + (n - 1)));  // and the fold's inner vertices
}

}  // namespace
