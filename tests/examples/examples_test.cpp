#include <gtest/gtest.h>
#include <polyfab/examples/examples.h>
#include <polyfab/io/error.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace polyfab::vdbcore {
using namespace polyfab::io;        // NOLINT: tests use the stage types unqualified
using namespace polyfab::examples;  // NOLINT
namespace {

using Triangle = std::array<int, 3>;

std::vector<std::string> fixedNames() { return {"u", "l", "cubespike", "stairs"}; }

/// Every fixed example and a few random seeds.
std::vector<std::string> someNames() {
  std::vector<std::string> names = fixedNames();
  for (const char* seed : {"0", "1", "7", "42", "2024", "4294967295"})
    names.push_back(std::string("random:") + seed);
  return names;
}

std::vector<Triangle> triangles(const Mesh& mesh) {
  std::vector<Triangle> result;
  for (const auto f : mesh.faces) {
    EXPECT_EQ(f.size(), 3u);
    result.push_back({f[0], f[1], f[2]});
  }
  return result;
}

/// The triangle rotated so that its smallest index comes first (orientation kept).
Triangle canonical(Triangle t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

double tetVolume(const std::vector<Eigen::Vector3d>& p, const std::array<int, 4>& t) {
  return (p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])) / 6.0;
}

/// Closed and 2-manifold: every directed edge once and its reverse once (closed, consistently
/// oriented, no edge shared by four triangles), and the triangles around every vertex form a
/// single fan (no pinched vertex).
void expectClosedManifold(const std::vector<Triangle>& tris, std::size_t pointCount,
                          const std::string& what) {
  std::map<std::pair<int, int>, int> directed;
  for (const Triangle& t : tris)
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(t[i], 0) << what;
      ASSERT_LT(std::size_t(t[i]), pointCount) << what;
      ++directed[{t[i], t[(i + 1) % 3]}];
    }
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << what << ": edge " << edge.first << "-" << edge.second;
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u)
        << what << ": edge " << edge.first << "-" << edge.second << " is a border";
  }
  // Around vertex v each triangle (v, a, b) links a -> b; a manifold vertex gives one cycle.
  std::vector<std::map<int, int>> link(pointCount);
  for (const Triangle& t : tris)
    for (int i = 0; i < 3; ++i) link[std::size_t(t[i])][t[(i + 1) % 3]] = t[(i + 2) % 3];
  for (std::size_t v = 0; v < pointCount; ++v) {
    ASSERT_FALSE(link[v].empty()) << what << ": vertex " << v << " is unused";
    int steps = 0;
    const int start = link[v].begin()->first;
    int at = start;
    do {
      at = link[v].at(at);
      ++steps;
    } while (at != start && steps <= int(link[v].size()));
    ASSERT_EQ(steps, int(link[v].size())) << what << ": vertex " << v << " is pinched";
  }
}

bool isInteger(double x) { return x == std::round(x); }

TEST(Examples, NamesAreListed) {
  const std::vector<std::string> names = exampleNames();
  for (const std::string& name : fixedNames())
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  EXPECT_NE(std::find(names.begin(), names.end(), "random:SEED"), names.end());
  EXPECT_EQ(exampleFileStem("random:12"), "random-12");
  EXPECT_EQ(exampleFileStem("cubespike"), "cubespike");
}

TEST(Examples, CellCounts) {
  const std::map<std::string, int> expected = {
      {"u", 7}, {"l", 10}, {"cubespike", 33}, {"stairs", 20}};
  for (const auto& [name, cells] : expected) {
    const ExamplePair pair = makeExample(name, {1});
    EXPECT_EQ(pair.name, name);
    EXPECT_EQ(pair.cellCount, cells) << name;
  }
}

TEST(Examples, SurfacesAreClosedManifoldAndOutward) {
  for (int refine : {1, 2, 4})
    for (const std::string& name : someNames()) {
      SCOPED_TRACE(name + " refine " + std::to_string(refine));
      const ExamplePair pair = makeExample(name, {refine});
      const Mesh& poly = pair.polycubeSurface;
      EXPECT_FALSE(poly.isVolume());
      expectClosedManifold(triangles(poly), poly.points.size(), name);
      EXPECT_NEAR(signedVolume(poly.points, triangles(poly)), pair.cellCount, 1e-9);
      EXPECT_GT(signedVolume(pair.modelSurface.points, triangles(pair.modelSurface)), 0);
      // Shared vertices, no duplicates.
      std::set<std::array<double, 3>> unique;
      for (const Eigen::Vector3d& p : poly.points) unique.insert({p.x(), p.y(), p.z()});
      EXPECT_EQ(unique.size(), poly.points.size());
    }
}

TEST(Examples, PolycubeTrianglesLieOnIntegerPlanes) {
  for (const std::string& name : someNames()) {
    const int refine = 3;
    const ExamplePair pair = makeExample(name, {refine});
    const auto& p = pair.polycubeSurface.points;
    for (const Eigen::Vector3d& v : p)
      for (int a = 0; a < 3; ++a) ASSERT_TRUE(isInteger(v[a] * refine)) << name;
    for (const Triangle& t : triangles(pair.polycubeSurface)) {
      int planes = 0;
      for (int a = 0; a < 3; ++a)
        if (p[t[0]][a] == p[t[1]][a] && p[t[0]][a] == p[t[2]][a] && isInteger(p[t[0]][a])) ++planes;
      ASSERT_EQ(planes, 1) << name;
    }
  }
}

TEST(Examples, ModelIsTheWarpOfThePolycube) {
  for (const std::string& name : someNames()) {
    const ExamplePair pair = makeExample(name, {2});
    const std::pair<const Mesh*, const Mesh*> both[] = {{&pair.polycubeSurface, &pair.modelSurface},
                                                        {&pair.polycubeVolume, &pair.modelVolume}};
    for (const auto& [poly, model] : both) {
      ASSERT_EQ(model->points.size(), poly->points.size()) << name;
      EXPECT_EQ(model->faces, poly->faces) << name;
      EXPECT_EQ(model->tets, poly->tets) << name;
      for (std::size_t i = 0; i < poly->points.size(); ++i)
        ASSERT_EQ(model->points[i], exampleWarp(poly->points[i])) << name << " vertex " << i;
    }
  }
}

TEST(Examples, WarpHasPositiveJacobianAndIsNotAffine) {
  const double h = 1e-5;
  double worstDeviation = 0;
  for (int i = -2; i <= 8; ++i)
    for (int j = -2; j <= 8; ++j)
      for (int k = -2; k <= 8; ++k) {
        const Eigen::Vector3d p(i + 0.37, j + 0.11, k + 0.73);
        Eigen::Matrix3d jacobian;
        for (int a = 0; a < 3; ++a) {
          Eigen::Vector3d d = Eigen::Vector3d::Zero();
          d[a] = h;
          jacobian.col(a) = (exampleWarp(p + d) - exampleWarp(p - d)) / (2 * h);
        }
        ASSERT_GT(jacobian.determinant(), 0.1) << p.transpose();
        const Eigen::Vector3d affine = exampleWarp(Eigen::Vector3d::Zero()) + jacobian * p;
        worstDeviation = std::max(worstDeviation, (exampleWarp(p) - affine).norm());
      }
  EXPECT_GT(worstDeviation, 0.1);  // a bent, wavy shape, not a scaled polycube
}

TEST(Examples, TetsArePositiveAndFillThePolycube) {
  for (int refine : {1, 2, 4})
    for (const std::string& name : someNames()) {
      SCOPED_TRACE(name + " refine " + std::to_string(refine));
      const ExamplePair pair = makeExample(name, {refine});
      const Mesh& poly = pair.polycubeVolume;
      ASSERT_EQ(poly.kind(), ElementKind::Tetrahedra);
      EXPECT_TRUE(poly.faces.empty());
      EXPECT_EQ(poly.tets.size(), std::size_t(pair.cellCount) * 6 * refine * refine * refine);
      double volume = 0;
      std::vector<bool> used(poly.points.size(), false);
      for (const auto& t : poly.tets) {
        const double v = tetVolume(poly.points, t);
        ASSERT_NEAR(v, 1.0 / (6.0 * refine * refine * refine), 1e-12);
        ASSERT_GT(tetVolume(pair.modelVolume.points, t), 0);
        volume += v;
        for (int i : t) used[std::size_t(i)] = true;
      }
      EXPECT_NEAR(volume, pair.cellCount, 1e-9);
      EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
    }
}

TEST(Examples, TetBoundaryIsTheSurface) {
  for (const std::string& name : someNames()) {
    SCOPED_TRACE(name);
    const ExamplePair pair = makeExample(name, {2});
    const Mesh& vol = pair.polycubeVolume;
    const Mesh& surf = pair.polycubeSurface;
    // The volume starts with the surface's points.
    ASSERT_GE(vol.points.size(), surf.points.size());
    for (std::size_t i = 0; i < surf.points.size(); ++i) ASSERT_EQ(vol.points[i], surf.points[i]);
    // Outward faces of positive tets; an inner face appears twice, in opposite orientations.
    std::map<std::array<int, 3>, int> faceCount;
    for (const auto& t : vol.tets)
      for (const Triangle& f : {Triangle{t[1], t[2], t[3]}, Triangle{t[0], t[3], t[2]},
                                Triangle{t[0], t[1], t[3]}, Triangle{t[0], t[2], t[1]}})
        ++faceCount[canonical(f)];
    std::multiset<std::array<double, 9>> boundary, surface;
    auto positions = [](const std::vector<Eigen::Vector3d>& p, const Triangle& t) {
      const Triangle c = canonical(t);
      std::array<double, 9> key;
      for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 3; ++a) key[std::size_t(3 * i + a)] = p[c[i]][a];
      return key;
    };
    for (const auto& [f, count] : faceCount) {
      const Triangle reversed = canonical({f[0], f[2], f[1]});
      const bool paired = faceCount.count(reversed) != 0;
      ASSERT_EQ(count, 1) << "face used twice in one orientation";
      if (!paired) boundary.insert(positions(vol.points, f));
    }
    for (const Triangle& t : triangles(surf)) surface.insert(positions(surf.points, t));
    EXPECT_EQ(boundary, surface);
  }
}

TEST(Examples, TetsAreFaceConnected) {
  for (const std::string& name : someNames()) {
    const ExamplePair pair = makeExample(name, {1});
    const auto& tets = pair.polycubeVolume.tets;
    std::map<std::array<int, 3>, std::vector<int>> byFace;
    for (std::size_t i = 0; i < tets.size(); ++i)
      for (int skip = 0; skip < 4; ++skip) {
        std::array<int, 3> f;
        for (int j = 0, n = 0; j < 4; ++j)
          if (j != skip) f[std::size_t(n++)] = tets[i][std::size_t(j)];
        std::sort(f.begin(), f.end());
        byFace[f].push_back(int(i));
      }
    std::vector<std::vector<int>> neighbours(tets.size());
    for (const auto& [f, owners] : byFace) {
      ASSERT_LE(owners.size(), 2u) << name;
      if (owners.size() == 2) {
        neighbours[std::size_t(owners[0])].push_back(owners[1]);
        neighbours[std::size_t(owners[1])].push_back(owners[0]);
      }
    }
    std::vector<bool> seen(tets.size(), false);
    std::vector<int> stack = {0};
    seen[0] = true;
    std::size_t reached = 1;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int n : neighbours[std::size_t(t)])
        if (!seen[std::size_t(n)]) {
          seen[std::size_t(n)] = true;
          ++reached;
          stack.push_back(n);
        }
    }
    EXPECT_EQ(reached, tets.size()) << name;
  }
}

TEST(Examples, ManyRandomSeedsAreValidPolycubes) {
  for (int seed = 0; seed < 60; ++seed) {
    const std::string name = "random:" + std::to_string(seed);
    SCOPED_TRACE(name);
    const ExamplePair pair = makeExample(name, {1});
    ASSERT_GE(pair.boxes.size(), 2u);
    Eigen::Vector3i lo = pair.boxes.front().min;
    for (const ExampleBox& b : pair.boxes) {
      ASSERT_TRUE((b.max.array() > b.min.array()).all());
      lo = lo.cwiseMin(b.min);
    }
    EXPECT_EQ(lo, Eigen::Vector3i::Zero());
    expectClosedManifold(triangles(pair.polycubeSurface), pair.polycubeSurface.points.size(), name);
    EXPECT_NEAR(signedVolume(pair.polycubeSurface.points, triangles(pair.polycubeSurface)),
                pair.cellCount, 1e-9);
  }
}

TEST(Examples, RandomIsDeterministicAndSeedsDiffer) {
  const ExamplePair a = makeExample("random:5", {2}), b = makeExample("random:5", {2});
  EXPECT_EQ(a.polycubeSurface.points, b.polycubeSurface.points);
  EXPECT_EQ(a.polycubeSurface.faces, b.polycubeSurface.faces);
  EXPECT_EQ(a.modelVolume.points, b.modelVolume.points);
  EXPECT_EQ(a.modelVolume.tets, b.modelVolume.tets);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].min, b.boxes[i].min);
    EXPECT_EQ(a.boxes[i].max, b.boxes[i].max);
  }
  // Different seeds give different shapes (a few may coincide by chance; most must not).
  std::set<std::vector<std::array<double, 3>>> shapes;
  for (int seed = 0; seed < 20; ++seed) {
    std::vector<std::array<double, 3>> points;
    for (const Eigen::Vector3d& p :
         makeExample("random:" + std::to_string(seed), {1}).polycubeSurface.points)
      points.push_back({p.x(), p.y(), p.z()});
    std::sort(points.begin(), points.end());
    shapes.insert(points);
  }
  EXPECT_GE(shapes.size(), 15u);
  EXPECT_NE(makeExample("random:1", {1}).polycubeSurface.points,
            makeExample("random:2", {1}).polycubeSurface.points);
}

TEST(Examples, BadNamesAndOptionsThrowInputError) {
  for (const char* name : {"", "v", "U", "cube", "random", "random:", "random:x", "random:-1",
                           "random:1.5", "random:4294967296", "random:99999999999"})
    EXPECT_THROW(makeExample(name), InputError) << name;
  try {
    makeExample("teapot");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("teapot"), std::string::npos) << message;
    for (const std::string& known : exampleNames())
      EXPECT_NE(message.find(known), std::string::npos) << message;
  }
  EXPECT_THROW(makeExample("u", {0}), InputError);
  EXPECT_THROW(makeExample("u", {-3}), InputError);
  EXPECT_THROW(makeExample("u", {1000}), InputError);
}

}  // namespace
}  // namespace polyfab::vdbcore
