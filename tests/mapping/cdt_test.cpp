// White-box tests of the constrained Delaunay triangulation of nested polygons (private header).
#include "cdt.h"

#include <gtest/gtest.h>
#include <polyfab/io/error.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "segment_distance.h"

namespace {

using polyfab::mapping::detail::CdtInput;
using polyfab::mapping::detail::CdtResult;
using polyfab::mapping::detail::triangulateRegion;

// Append a closed loop of an axis-aligned square [x0, x1]^2 with n points per side.
void addSquare(CdtInput& in, double x0, double x1, int n, bool reverse) {
  const int first = int(in.points.size());
  std::vector<Eigen::Vector2d> loop;
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < n; ++i) {
      const double t = x0 + (x1 - x0) * i / n, u = x1 - (x1 - x0) * i / n;
      loop.push_back(s == 0   ? Eigen::Vector2d(t, x0)
                     : s == 1 ? Eigen::Vector2d(x1, t)
                     : s == 2 ? Eigen::Vector2d(u, x1)
                              : Eigen::Vector2d(x0, u));
    }
  if (reverse) std::reverse(loop.begin(), loop.end());
  for (std::size_t i = 0; i < loop.size(); ++i) {
    in.points.push_back(loop[i]);
    in.segments.push_back({first + int(i), first + int((i + 1) % loop.size())});
  }
}

double signedArea(const CdtResult& r, const std::array<int, 3>& t) {
  const auto &a = r.points[t[0]], &b = r.points[t[1]], &c = r.points[t[2]];
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

TEST(Cdt, NestedLoopsAreTriangulatedByParityWithTheBoundaryKept) {
  for (double spacing : {0.0, 0.5}) {
    CdtInput in;
    addSquare(in, 0, 10, 5, false);  // outer
    addSquare(in, 2, 8, 3, true);    // hole (either orientation)
    addSquare(in, 4, 6, 1, false);   // island in the hole
    in.steinerSpacing = spacing;
    const CdtResult r = triangulateRegion(in);
    double area = 0;
    std::set<std::pair<int, int>> edges;
    for (const auto& t : r.triangles) {
      const double a = signedArea(r, t);
      EXPECT_GT(a, 0);
      area += a;
      for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    }
    EXPECT_NEAR(area, 100 - 36 + 4, 1e-9);
    for (const auto& s : in.segments) EXPECT_TRUE(edges.count(std::minmax(s[0], s[1])));
    if (spacing > 0) {
      EXPECT_GT(r.steinerPoints, 50u);
      EXPECT_EQ(r.points.size(), in.points.size() + r.steinerPoints);
    } else {
      EXPECT_EQ(r.steinerPoints, 0u);
    }
  }
}

TEST(Cdt, DuplicatePointsAreOneVertex) {
  CdtInput in;
  addSquare(in, 0, 1, 1, false);
  in.points.push_back(in.points[2]);
  const CdtResult r = triangulateRegion(in);
  EXPECT_EQ(r.mergedInto[4], 2);
  EXPECT_EQ(r.triangles.size(), 2u);
}

TEST(Cdt, CrossingBoundariesAreRefused) {
  CdtInput in;
  in.points = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  in.segments = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};  // a bow tie
  EXPECT_THROW(triangulateRegion(in), polyfab::GeometryError);
}

// Asked to, the triangulation leaves the crossing segments out (a fold of the skin's cut curve)
// and keeps every other one as an edge; a brute-force twin of the crossing test (every pair, exact
// integer cross products) agrees on random segments over an integer grid, where touching,
// collinear and shared-endpoint pairs are common and do not count.
TEST(Cdt, CrossingSegmentsAreLeftOutWhenAsked) {
  CdtInput bowTie;
  bowTie.points = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  bowTie.segments = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  bowTie.skipCrossings = true;
  EXPECT_EQ(triangulateRegion(bowTie).crossingSegments, (std::vector<int>{0, 2}));

  std::mt19937 rng(5);
  std::size_t crossings = 0;
  for (int round = 0; round < 200; ++round) {
    CdtInput in;
    in.skipCrossings = true;
    in.allFaces = true;
    const int n = 4 + int(rng() % 40);
    for (int i = 0; i < n; ++i) in.points.emplace_back(double(rng() % 12), double(rng() % 12));
    for (int i = 0; i < n; ++i) in.segments.push_back({int(rng() % n), int(rng() % n)});
    std::vector<int> twin;
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      const double c = (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
      return (c > 0) - (c < 0);
    };
    for (std::size_t s = 0; s < in.segments.size(); ++s)
      for (std::size_t t = 0; t < in.segments.size(); ++t) {
        const auto &a = in.points[in.segments[s][0]], &b = in.points[in.segments[s][1]];
        const auto &c = in.points[in.segments[t][0]], &d = in.points[in.segments[t][1]];
        const int o1 = cross(a, b, c), o2 = cross(a, b, d), o3 = cross(c, d, a),
                  o4 = cross(c, d, b);
        if (s != t && o1 * o2 == -1 && o3 * o4 == -1) {
          twin.push_back(int(s));
          break;
        }
      }
    SCOPED_TRACE("round " + std::to_string(round));
    CdtResult r;
    ASSERT_NO_THROW(r = triangulateRegion(in));
    EXPECT_EQ(r.crossingSegments, twin);
    crossings += twin.size();
    // Every segment left in is an edge of the triangulation (split at the points on it).
    std::set<std::pair<int, int>> edges;
    for (const auto& t : r.triangles)
      for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    for (std::size_t s = 0; s < in.segments.size(); ++s) {
      if (std::binary_search(twin.begin(), twin.end(), int(s))) continue;
      const int u = r.mergedInto[in.segments[s][0]], v = r.mergedInto[in.segments[s][1]];
      if (u == v) continue;
      // Points on the segment's interior split it: walk from u to v along collinear points.
      std::vector<std::pair<double, int>> on;
      const Eigen::Vector2d a = in.points[u], b = in.points[v];
      for (std::size_t i = 0; i < in.points.size(); ++i) {
        if (r.mergedInto[i] != int(i)) continue;
        const Eigen::Vector2d& p = in.points[i];
        if (cross(a, b, p) != 0) continue;
        const double t = (p - a).dot(b - a) / (b - a).squaredNorm();
        if (t >= 0 && t <= 1) on.push_back({t, int(i)});
      }
      std::sort(on.begin(), on.end());
      for (std::size_t i = 0; i + 1 < on.size(); ++i)
        EXPECT_TRUE(edges.count(std::minmax(on[i].second, on[i + 1].second)))
            << "segment " << s << " is not an edge";
    }
  }
  EXPECT_GT(crossings, 100u);  // the rounds do cross
}

// A square of side 64 h with its boundary at spacing h, minus a square hole.
CdtInput gradedSquare(double h) {
  CdtInput in;
  addSquare(in, 0, 64 * h, 64, false);
  addSquare(in, 24 * h, 40 * h, 16, true);
  in.steinerSpacing = h;
  in.grading = 0.5;
  return in;
}

int trailingZeros(long i) {
  if (i == 0) return 64;
  int k = 0;
  while (i % 2 == 0) i /= 2, ++k;
  return k;
}

// Twin of the graded points' rule: a Steiner point of the h-grid sits on grids up to h 2^k
// and is kept only when the spacing wanted there, max(h, grading x distance to the boundary),
// is at most h 2^k; every such grid point inside the region and a quarter of that spacing
// away from every segment is kept.
TEST(Cdt, GradedPointsFollowTheRule) {
  const double h = 0.75;
  const CdtInput in = gradedSquare(h);
  const CdtResult r = triangulateRegion(in);
  const polyfab::mapping::detail::SegmentDistance distance(in.points, in.segments, h);
  auto wanted = [&](const Eigen::Vector2d& p) { return std::max(h, 0.5 * distance(p, HUGE_VAL)); };
  auto inside = [&](const Eigen::Vector2d& p) {
    auto in = [&](double a, double b) { return p.x() > a && p.x() < b && p.y() > a && p.y() < b; };
    return in(0, 64 * h) && !in(24 * h, 40 * h);
  };
  std::set<std::pair<long, long>> kept;
  for (std::size_t i = in.points.size(); i < r.points.size(); ++i) {
    const long gi = std::lround(r.points[i].x() / h), gj = std::lround(r.points[i].y() / h);
    ASSERT_EQ(r.points[i], Eigen::Vector2d(double(gi) * h, double(gj) * h));
    const int level = std::min({trailingZeros(gi), trailingZeros(gj), 6});  // 2^6: the top
    EXPECT_LE(wanted(r.points[i]), h * double(1L << level)) << r.points[i].transpose();
    EXPECT_TRUE(inside(r.points[i]));
    kept.insert({gi, gj});
  }
  std::size_t required = 0;
  for (long gj = 0; gj <= 64; ++gj)
    for (long gi = 0; gi <= 64; ++gi) {
      const Eigen::Vector2d p(double(gi) * h, double(gj) * h);
      const int level = std::min({trailingZeros(gi), trailingZeros(gj), 6});
      const double w = wanted(p);
      if (!inside(p) || w > h * double(1L << level) || distance(p, HUGE_VAL) < 0.25 * w) continue;
      ++required;
      EXPECT_TRUE(kept.count({gi, gj})) << "grid point " << gi << " " << gj << " missing";
    }
  EXPECT_GT(required, 100u);
  // Graded: far fewer points than the uniform grid's 64^2 - 16^2 interior ones.
  EXPECT_LT(r.steinerPoints, 1500u);
}

// The interface triangulation of a region scaled by 4 with its spacing is the same mesh
// scaled: its size follows the boundary's resolution, not the units (the lattice's R).
TEST(Cdt, GradedMeshIsTheSameAtEveryScale) {
  const CdtResult a = triangulateRegion(gradedSquare(0.5)), b = triangulateRegion(gradedSquare(2));
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(4 * a.points[i], b.points[i]);
  std::set<std::array<int, 3>> ta(a.triangles.begin(), a.triangles.end());
  const std::set<std::array<int, 3>> tb(b.triangles.begin(), b.triangles.end());
  EXPECT_EQ(ta, tb);
}

}  // namespace
