#include <gtest/gtest.h>
#include <polyfab/mapping/interfaces.h>

#include <Eigen/Dense>
#include <random>

namespace {

using Eigen::Vector3d;
using polyfab::mapping::fitPlane;
using polyfab::mapping::harmonicExtension;
using polyfab::mapping::planarizePatches;

TEST(HarmonicExtension, MatchesADenseSolveOnASmallGraph) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 30;
  std::vector<std::array<int, 2>> edges;
  for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1});  // connected path
  for (int e = 0; e < 40; ++e) {
    int a = int(rng() % n), b = int(rng() % n);
    edges.push_back({a, b});  // extra edges, self loops and duplicates allowed
  }
  std::vector<std::uint8_t> fixed(n, 0);
  std::vector<Vector3d> values(n);
  for (int i = 0; i < n; ++i) values[i] = Vector3d(u(rng), u(rng), u(rng));
  for (int i : {0, 7, 19, 29}) fixed[i] = 1;
  const auto input = values;
  const auto stats = harmonicExtension(edges, fixed, values);
  EXPECT_EQ(stats.unknowns, std::size_t(n - 4));
  EXPECT_EQ(stats.isolatedComponents, 0u);

  // Dense twin: Laplacian rows of free vertices over the distinct non-loop edges.
  Eigen::MatrixXd adjacency = Eigen::MatrixXd::Zero(n, n);
  for (auto e : edges)
    if (e[0] != e[1]) adjacency(e[0], e[1]) = adjacency(e[1], e[0]) = 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);
  for (int i = 0; i < n; ++i) {
    if (fixed[i]) {
      a(i, i) = 1;
      b.row(i) = input[i].transpose();
    } else {
      a(i, i) = adjacency.row(i).sum();
      a.row(i) -= adjacency.row(i);
    }
  }
  const Eigen::MatrixXd x = a.fullPivLu().solve(b);
  for (int i = 0; i < n; ++i) EXPECT_NEAR((x.row(i).transpose() - values[i]).norm(), 0, 1e-10);
  for (int i : {0, 7, 19, 29}) EXPECT_EQ(values[i], input[i]);
}

TEST(HarmonicExtension, ReproducesAffineFunctionsOnAGrid) {
  // Harmonic functions on a uniform grid graph include the affine ones.
  const int n = 12;
  auto id = [&](int i, int j) { return i + n * j; };
  std::vector<std::array<int, 2>> edges;
  std::vector<std::uint8_t> fixed(n * n, 0);
  std::vector<Vector3d> values(n * n, Vector3d::Zero());
  auto f = [](int i, int j) { return Vector3d(2.0 * i - j + 3, 0.5 * j, i + j); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n) edges.push_back({id(i, j), id(i + 1, j)});
      if (j + 1 < n) edges.push_back({id(i, j), id(i, j + 1)});
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
        fixed[id(i, j)] = 1;
        values[id(i, j)] = f(i, j);
      }
    }
  harmonicExtension(edges, fixed, values);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) EXPECT_NEAR((values[id(i, j)] - f(i, j)).norm(), 0, 1e-9);
}

TEST(HarmonicExtension, ComponentsWithoutDirichletKeepTheirGuess) {
  std::vector<std::array<int, 2>> edges{{0, 1}, {1, 2}, {3, 4}};
  std::vector<std::uint8_t> fixed{1, 0, 1, 0, 0};
  std::vector<Vector3d> values{{0, 0, 0}, {9, 9, 9}, {2, 2, 2}, {5, 5, 5}, {6, 6, 6}};
  const auto stats = harmonicExtension(edges, fixed, values);
  EXPECT_EQ(stats.isolatedComponents, 1u);
  EXPECT_EQ(values[1], Vector3d(1, 1, 1));
  EXPECT_EQ(values[3], Vector3d(5, 5, 5));
  EXPECT_EQ(values[4], Vector3d(6, 6, 6));
}

TEST(FitPlane, RecoversANoisyPlane) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vector3d normal = Vector3d(1, 2, 3).normalized();
  const Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 200; ++i)
    pts.push_back(Vector3d(1, 1, 1) + 5 * u(rng) * e1 + 5 * u(rng) * e2 + 1e-4 * u(rng) * normal);
  const auto plane = fitPlane(pts);
  ASSERT_TRUE(plane.valid());
  EXPECT_GT(std::abs(plane.normal.dot(normal)), 1 - 1e-6);
  EXPECT_FALSE(fitPlane({Vector3d(0, 0, 0), Vector3d(1, 1, 1), Vector3d(2, 2, 2)}).valid());
}

TEST(PlanarizePatches, ProjectsInteriorOntoPlanesAndSharedOntoLines) {
  // Two patches: z ~ 0 (vertices 0..8 of a 3x3 grid), x ~ 0 (vertices 6..8 + 9..14); vertex 7
  // is shared by both, vertices 6 and 8 are pinned.
  std::vector<Vector3d> pos;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) pos.push_back(Vector3d(2 - i, j, 0));  // x in 0..2, x=0 at i=2
  for (int k = 1; k < 3; ++k)
    for (int j = 0; j < 3; ++j) pos.push_back(Vector3d(0, j, k));
  pos[4] += Vector3d(0, 0, 0.1);             // interior of patch 0, off its plane
  pos[2 + 3] += Vector3d(0.05, 0.02, 0.03);  // vertex 5: shared (x=0 column, j=1)
  std::vector<std::vector<int>> patches(2);
  for (int v = 0; v < 9; ++v) patches[0].push_back(v);
  patches[1] = {2, 5, 8, 9, 10, 11, 12, 13, 14};
  std::vector<std::uint8_t> pinned(pos.size(), 0);
  pinned[2] = pinned[8] = 1;
  const auto before = pos;
  planarizePatches(patches, pinned, pos);
  EXPECT_EQ(pos[2], before[2]);
  EXPECT_EQ(pos[8], before[8]);
  // Interior vertex 4 lies on patch 0's fitted plane now.
  std::vector<Vector3d> p0;
  for (int v : patches[0]) p0.push_back(before[v]);
  const auto plane0 = fitPlane(p0);
  EXPECT_NEAR(plane0.normal.dot(pos[4] - plane0.centroid), 0, 1e-12);
  // Vertex 5 lies on both fitted planes.
  std::vector<Vector3d> p1;
  for (int v : patches[1]) p1.push_back(before[v]);
  const auto plane1 = fitPlane(p1);
  EXPECT_NEAR(plane0.normal.dot(pos[5] - plane0.centroid), 0, 1e-12);
  EXPECT_NEAR(plane1.normal.dot(pos[5] - plane1.centroid), 0, 1e-12);
}

}  // namespace
