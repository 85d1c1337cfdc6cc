#include <gtest/gtest.h>
#include <polyfab/mapping/locate.h>

#include <limits>
#include <random>

namespace {

using Eigen::Vector3d;
using Eigen::Vector4d;
using polyfab::mapping::closestPointBarycentric;
using polyfab::mapping::SurfaceLocator;
using polyfab::mapping::tetBarycentric;
using polyfab::mapping::VolumeLocator;

Vector3d randomPoint(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

double triangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                        const Vector3d& c) {
  const Vector3d w = closestPointBarycentric(p, a, b, c);
  return (p - (w[0] * a + w[1] * b + w[2] * c)).norm();
}

// A structured tet mesh of an n^3 block of unit cubes, each split into 6 tets along its 0-6
// diagonal; interior vertices jittered by up to `jitter`.
void tetBlock(int n, double jitter, std::mt19937& rng, std::vector<Vector3d>& points,
              std::vector<std::array<int, 4>>& tets) {
  std::uniform_real_distribution<double> u(-jitter, jitter);
  auto id = [&](int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        Vector3d p(i, j, k);
        if (i > 0 && j > 0 && k > 0 && i < n && j < n && k < n)
          p += Vector3d(u(rng), u(rng), u(rng));
        points.push_back(p);
      }
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int v[8] = {
            id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        const int split[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                                 {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
        for (const auto& s : split) tets.push_back({v[s[0]], v[s[1]], v[s[2]], v[s[3]]});
      }
}

TEST(ClosestPoint, NoSampleOfTheTriangleIsCloser) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d a = randomPoint(rng, 0, 1), b = randomPoint(rng, 0, 1),
                   c = randomPoint(rng, 0, 1);
    const Vector3d p = randomPoint(rng, -1, 2);
    const Vector3d w = closestPointBarycentric(p, a, b, c);
    EXPECT_NEAR(w.sum(), 1.0, 1e-12);
    EXPECT_GE(w.minCoeff(), -1e-12);
    const double d = (p - (w[0] * a + w[1] * b + w[2] * c)).norm();
    const int n = 60;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double s = double(i) / n, t = double(j) / n;
        const Vector3d q = (1 - s - t) * a + s * b + t * c;
        ASSERT_LE(d, (p - q).norm() + 1e-12);
      }
  }
}

TEST(ClosestPoint, DegenerateTriangleIsItsSegment) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  const Vector3d w = closestPointBarycentric(Vector3d(1.5, 1, 0), a, b, c);
  const Vector3d q = w[0] * a + w[1] * b + w[2] * c;
  EXPECT_NEAR((q - Vector3d(1.5, 0, 0)).norm(), 0, 1e-12);
}

TEST(SurfaceLocator, AgreesWithBruteForceOnRandomTriangles) {
  std::mt19937 rng(1);
  std::vector<Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  for (int t = 0; t < 300; ++t) {
    const Vector3d c = randomPoint(rng, 0, 10);
    for (int k = 0; k < 3; ++k) points.push_back(c + randomPoint(rng, -1, 1));
    triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  SurfaceLocator locator(points, triangles);
  std::vector<Vector3d> queries;
  for (int i = 0; i < 3000; ++i) queries.push_back(randomPoint(rng, -3, 13));
  const auto hits = locator.locate(queries);
  ASSERT_EQ(hits.size(), queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    int bestTri = -1;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const auto& tri = triangles[t];
      const double d = triangleDistance(queries[i], points[tri[0]], points[tri[1]], points[tri[2]]);
      if (d < best) best = d, bestTri = int(t);
    }
    ASSERT_GE(hits[i].triangle, 0);
    EXPECT_TRUE(hits[i].triangle == bestTri || std::abs(hits[i].distance - best) < 1e-9)
        << "query " << i << ": " << hits[i].triangle << " vs " << bestTri;
    EXPECT_NEAR(hits[i].distance, best, 1e-9);
    const auto& tri = triangles[hits[i].triangle];
    const Vector3d q = hits[i].barycentric[0] * points[tri[0]] +
                       hits[i].barycentric[1] * points[tri[1]] +
                       hits[i].barycentric[2] * points[tri[2]];
    EXPECT_NEAR((q - queries[i]).norm(), hits[i].distance, 1e-9);
  }
}

TEST(SurfaceLocator, FarPointsGrowTheRadius) {
  std::vector<Vector3d> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  SurfaceLocator locator(points, {{0, 1, 2}});
  const auto hit = locator.locate(Vector3d(0.2, 0.2, 500), 1e-3);
  EXPECT_EQ(hit.triangle, 0);
  EXPECT_NEAR(hit.distance, 500, 1e-9);
}

TEST(TetBarycentric, ReproducesThePointAndRefusesFlatTets) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vector3d a = randomPoint(rng, 0, 1), b = randomPoint(rng, 0, 1),
                   c = randomPoint(rng, 0, 1), d = randomPoint(rng, 0, 1),
                   p = randomPoint(rng, 0, 1);
    Vector4d w;
    ASSERT_TRUE(tetBarycentric(p, a, b, c, d, w));
    EXPECT_NEAR((w[0] * a + w[1] * b + w[2] * c + w[3] * d - p).norm(), 0, 1e-8);
  }
  Vector4d w;
  EXPECT_FALSE(tetBarycentric(Vector3d(0, 0, 0), Vector3d(0, 0, 0), Vector3d(1, 0, 0),
                              Vector3d(0, 1, 0), Vector3d(1, 1, 0), w));
}

TEST(VolumeLocator, AgreesWithBruteForceContainment) {
  std::mt19937 rng(5);
  std::vector<Vector3d> points;
  std::vector<std::array<int, 4>> tets;
  tetBlock(5, 0.2, rng, points, tets);
  VolumeLocator locator(points, tets);
  std::vector<Vector3d> queries;
  for (int i = 0; i < 3000; ++i) queries.push_back(randomPoint(rng, 0, 5));
  const auto hits = locator.locate(queries);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    int containing = 0;
    for (const auto& t : tets) {
      Vector4d w;
      if (tetBarycentric(queries[i], points[t[0]], points[t[1]], points[t[2]], points[t[3]], w) &&
          w.minCoeff() >= -1e-9)
        ++containing;
    }
    ASSERT_GE(containing, 1) << "the block covers [0,5]^3";
    ASSERT_TRUE(hits[i].contained) << "query " << i;
    const auto& t = tets[hits[i].tet];
    Vector4d w;
    ASSERT_TRUE(
        tetBarycentric(queries[i], points[t[0]], points[t[1]], points[t[2]], points[t[3]], w));
    EXPECT_GE(w.minCoeff(), -1e-9);
    EXPECT_NEAR((w - hits[i].barycentric).norm(), 0, 1e-9);
  }
}

TEST(VolumeLocator, PointsOutsideFallBackToTheNearestTet) {
  std::mt19937 rng(9);
  std::vector<Vector3d> points;
  std::vector<std::array<int, 4>> tets;
  tetBlock(3, 0.0, rng, points, tets);
  // An inverted and a flat tet do not disturb the search.
  points.push_back({1.5, 1.5, 1.5});
  tets.push_back({0, 1, 2, int(points.size()) - 1});
  tets.push_back({0, 1, 2, 3});
  VolumeLocator locator(points, tets);
  for (int i = 0; i < 300; ++i) {
    Vector3d q = randomPoint(rng, -2, 5);
    if (q.minCoeff() >= 0 && q.maxCoeff() <= 3) q.x() = 3.5;  // outside the block
    const auto hit = locator.locate(q);
    ASSERT_GE(hit.tet, 0);
    EXPECT_FALSE(hit.contained);
    EXPECT_GE(hit.barycentric.minCoeff(), 0.0);
    EXPECT_NEAR(hit.barycentric.sum(), 1.0, 1e-12);
    // Distance equals the distance to the clamped block [0,3]^3.
    const Vector3d clamped = q.cwiseMax(Vector3d::Zero()).cwiseMin(Vector3d::Constant(3));
    EXPECT_NEAR(hit.distance, (q - clamped).norm(), 1e-9);
    const auto& t = tets[hit.tet];
    Vector3d c = Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += hit.barycentric[k] * points[t[k]];
    EXPECT_NEAR((c - q).norm(), hit.distance, 1e-9);
  }
}

}  // namespace
