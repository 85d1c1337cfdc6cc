// White-box tests of the plane clipper (private header) against a brute-force twin.
#include "clip.h"

#include <gtest/gtest.h>
#include <polyfab/examples/examples.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <random>
#include <set>

namespace {

using polyfab::mapping::detail::ClipResult;
using polyfab::mapping::detail::clipTriangles;
using polyfab::mapping::detail::fanFragment;
using polyfab::mapping::detail::mapVertex;
using Points = std::vector<Eigen::Vector3d>;
using Triangles = std::vector<std::array<int, 3>>;
using Planes = std::array<std::vector<double>, 3>;
using Slab = std::array<int, 3>;

Eigen::Vector3d areaVector(const Points& poly) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) a += poly[i].cross(poly[(i + 1) % poly.size()]);
  return a / 2;
}

// The twin: each triangle clipped by the six half-spaces of every slab box independently
// (Sutherland-Hodgman, recomputing every crossing, no sharing).
Points clipToHalfSpace(const Points& poly, int axis, double c, double side) {
  Points out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d &s = poly[i], &e = poly[(i + 1) % poly.size()];
    const double ds = side * (s[axis] - c), de = side * (e[axis] - c);
    if (ds >= 0) out.push_back(s);
    if ((ds > 0 && de < 0) || (ds < 0 && de > 0)) {
      Eigen::Vector3d x = s + (c - s[axis]) / (e[axis] - s[axis]) * (e - s);
      x[axis] = c;
      out.push_back(x);
    }
  }
  return out;
}

std::map<std::pair<int, Slab>, Points> bruteForce(const Points& points, const Triangles& tris,
                                                  const Planes& planes) {
  std::map<std::pair<int, Slab>, Points> out;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    Points tri{points[tris[t][0]], points[tris[t][1]], points[tris[t][2]]};
    Slab lo, hi;
    for (int a = 0; a < 3; ++a) {
      double mn = std::min({tri[0][a], tri[1][a], tri[2][a]});
      double mx = std::max({tri[0][a], tri[1][a], tri[2][a]});
      lo[a] = int(std::lower_bound(planes[a].begin(), planes[a].end(), mn) - planes[a].begin());
      hi[a] = int(std::lower_bound(planes[a].begin(), planes[a].end(), mx) - planes[a].begin());
    }
    Slab s;
    for (s[0] = lo[0]; s[0] <= hi[0]; ++s[0])
      for (s[1] = lo[1]; s[1] <= hi[1]; ++s[1])
        for (s[2] = lo[2]; s[2] <= hi[2]; ++s[2]) {
          Points poly = tri;
          for (int a = 0; a < 3 && !poly.empty(); ++a) {
            if (s[a] > 0) poly = clipToHalfSpace(poly, a, planes[a][s[a] - 1], 1);
            if (s[a] < int(planes[a].size()) && !poly.empty())
              poly = clipToHalfSpace(poly, a, planes[a][s[a]], -1);
          }
          if (poly.size() >= 3 && areaVector(poly).norm() > 1e-12) out[{int(t), s}] = poly;
        }
  }
  return out;
}

// Fast path against the twin: the same (triangle, slab box) fragments of nonzero area, the same
// area vectors and the same distinct vertex positions.
void expectTwin(const Points& points, const Triangles& tris, const Planes& planes) {
  const ClipResult fast = clipTriangles(points, tris, planes);
  EXPECT_EQ(fast.unsplit, 0u);
  const auto twin = bruteForce(points, tris, planes);
  std::map<std::pair<int, Slab>, Points> got;
  for (const auto& f : fast.fragments) {
    Points poly;
    for (int v : f.polygon) poly.push_back(fast.vertices[v].point);
    if (areaVector(poly).norm() <= 1e-12) continue;
    auto [it, inserted] = got.emplace(std::make_pair(f.element, f.slab), poly);
    EXPECT_TRUE(inserted) << "two fragments of triangle " << f.element << " in one box";
  }
  ASSERT_EQ(got.size(), twin.size());
  auto distinct = [](Points p) {
    Points d;
    for (const auto& x : p)
      if (std::none_of(d.begin(), d.end(), [&](const auto& y) { return (x - y).norm() < 1e-9; }))
        d.push_back(x);
    return d;
  };
  for (const auto& [key, poly] : twin) {
    auto it = got.find(key);
    ASSERT_NE(it, got.end()) << "triangle " << key.first << " misses a fragment";
    EXPECT_LT((areaVector(it->second) - areaVector(poly)).norm(), 1e-10);
    const Points a = distinct(it->second), b = distinct(poly);
    EXPECT_EQ(a.size(), b.size()) << "triangle " << key.first;
    for (const auto& x : b)
      EXPECT_TRUE(
          std::any_of(a.begin(), a.end(), [&](const auto& y) { return (x - y).norm() < 1e-9; }));
  }
}

Planes randomPlanes(std::mt19937& rng, int count, double lo, double hi) {
  Planes planes;
  std::uniform_real_distribution<double> u(lo, hi);
  for (int a = 0; a < 3; ++a) {
    std::set<double> s;
    for (int i = 0; i < count; ++i) s.insert(std::round(u(rng)));  // integers: vertices on them
    planes[a].assign(s.begin(), s.end());
  }
  return planes;
}

TEST(Clip, AgreesWithTheBruteForceTwinOnRandomSoups) {
  std::mt19937 rng(12345);
  for (int round = 0; round < 40; ++round) {
    Points points;
    std::uniform_int_distribution<int> q(0, 24);  // quarter-integers: many vertices on planes
    std::uniform_real_distribution<double> u(0, 6);
    for (int i = 0; i < 30; ++i)
      points.emplace_back(round % 2 ? Eigen::Vector3d(q(rng) / 4.0, q(rng) / 4.0, q(rng) / 4.0)
                                    : Eigen::Vector3d(u(rng), u(rng), u(rng)));
    Triangles tris;
    std::uniform_int_distribution<int> v(0, int(points.size()) - 1);
    for (int i = 0; i < 40; ++i) {
      std::array<int, 3> t{v(rng), v(rng), v(rng)};
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) tris.push_back(t);
    }
    SCOPED_TRACE("round " + std::to_string(round));
    expectTwin(points, tris, randomPlanes(rng, 4, 0, 6));
  }
}

// Every undirected edge of the fanned fragments used once in each direction.
void expectClosedOriented(const ClipResult& r) {
  Triangles out;
  for (const auto& f : r.fragments) fanFragment(f.polygon, r.vertices, out);
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : out)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second << " used " << n << " times";
    auto it = directed.find({e.second, e.first});
    EXPECT_TRUE(it != directed.end() && it->second == 1)
        << "edge " << e.first << "-" << e.second << " has no twin (T-junction or hole)";
  }
}

TEST(Clip, ClosedSurfacesStayClosedAndAgreeWithTheTwin) {
  std::mt19937 rng(7);
  for (const std::string name : {"u", "stairs", "random:3", "random:11"}) {
    const auto ex = polyfab::examples::makeExample(name, {2});
    Points points = ex.polycubeSurface.points;
    Triangles tris;
    for (const auto& f : ex.polycubeSurface.faces) tris.push_back({f[0], f[1], f[2]});
    for (int jitter = 0; jitter < 2; ++jitter) {
      if (jitter) {  // generic positions: crossings everywhere, no vertex on a plane
        std::uniform_real_distribution<double> u(-0.2, 0.2);
        for (auto& p : points) p += Eigen::Vector3d(u(rng), u(rng), u(rng));
      }
      Planes planes;
      for (int a = 0; a < 3; ++a)
        for (int c = -3; c <= 8; ++c) planes[a].push_back(c + (jitter ? 0.0 : 0.25 * (c % 2)));
      const ClipResult r = clipTriangles(points, tris, planes);
      SCOPED_TRACE(name + (jitter ? " jittered" : " on the lattice"));
      EXPECT_GT(r.cutElements, 0u);
      expectClosedOriented(r);
      expectTwin(points, tris, planes);
      // New vertices lie exactly on a plane and map by their weights.
      for (std::size_t i = points.size(); i < r.vertices.size(); ++i) {
        const auto& v = r.vertices[i];
        bool on = false;
        for (int a = 0; a < 3; ++a)
          on |= std::binary_search(planes[a].begin(), planes[a].end(), v.point[a]);
        EXPECT_TRUE(on) << "vertex " << i;
        EXPECT_LT((mapVertex(v, points) - v.point).norm(), 1e-12);
      }
    }
  }
}

TEST(Clip, UncutTrianglesAreUnchanged) {
  Points points{{0.1, 0.1, 0}, {0.9, 0.1, 0}, {0.1, 0.9, 0}, {2, 2, 0}};
  Triangles tris{{0, 1, 2}, {1, 3, 2}};
  Planes planes{{{1.0}, {1.0}, {0.0}}};  // z = 0 contains both, x = y = 1 cut only the second
  const ClipResult r = clipTriangles(points, tris, planes);
  ASSERT_GE(r.fragments.size(), 2u);
  EXPECT_EQ(r.fragments[0].element, 0);
  EXPECT_EQ(r.fragments[0].polygon, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.fragments[0].slab, (Slab{0, 0, 0}));
  EXPECT_EQ(r.cutElements, 1u);
  for (std::size_t i = 1; i < r.fragments.size(); ++i) EXPECT_EQ(r.fragments[i].element, 1);
}

}  // namespace

namespace {

using polyfab::mapping::detail::ClipFragment;
using polyfab::mapping::detail::PlaneClipper;

// Cut a volume into the boxes of the plane grid with the shared clipper: every box's skin
// fragments plus the tet sections on its walls must form a closed, oriented surface.
void expectClosedBoxes(const Points& points, const Triangles& skin,
                       const std::vector<std::array<int, 4>>& tets, const Planes& planes) {
  PlaneClipper clipper(points, planes);
  std::vector<ClipFragment> skinFrags, sections;
  for (std::size_t t = 0; t < skin.size(); ++t) clipper.clipTriangle(int(t), skin[t], skinFrags);
  for (std::size_t t = 0; t < tets.size(); ++t) clipper.sectionTet(int(t), tets[t], sections);
  const auto& verts = clipper.vertices();
  std::set<std::array<int, 3>> boundaryFaces;
  for (auto f : skin) {
    std::sort(f.begin(), f.end());
    boundaryFaces.insert(f);
  }
  std::map<Slab, Triangles> boxes;
  auto add = [&](Slab box, std::vector<int> poly, bool reverse) {
    if (reverse) std::reverse(poly.begin(), poly.end());
    fanFragment(poly, verts, boxes[box]);
  };
  for (const auto& f : skinFrags) {
    Points poly;
    for (int v : f.polygon) poly.push_back(verts[v].point);
    const Eigen::Vector3d area = areaVector(poly);
    Slab box = f.slab;
    for (int a = 0; a < 3; ++a) {  // flat on a plane with the inside above: the box above
      const bool flat = std::all_of(poly.begin(), poly.end(), [&](const auto& p) {
        return f.slab[a] < int(planes[a].size()) && p[a] == planes[a][f.slab[a]];
      });
      if (flat && area[a] < 0) ++box[a];
    }
    add(box, f.polygon, false);
  }
  std::size_t inPlane = 0;
  for (const auto& f : sections) {
    if (f.faceInPlane && boundaryFaces.count(f.face)) continue;
    inPlane += f.faceInPlane;
    Slab high = f.slab;
    ++high[f.sectionAxis];
    add(f.slab, f.polygon, false);
    add(high, f.polygon, true);
  }
  EXPECT_GT(sections.size(), 0u);
  EXPECT_EQ(clipper.stats().unsplit, 0u);
  EXPECT_EQ(clipper.stats().singular, 0u);
  for (const auto& [box, tris] : boxes) {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    std::size_t bad = 0;
    for (const auto& [e, n] : directed) {
      auto it = directed.find({e.second, e.first});
      bad += n != 1 || it == directed.end() || it->second != 1;
    }
    EXPECT_EQ(bad, 0u) << "box " << box[0] << " " << box[1] << " " << box[2] << " is not closed";
  }
}

TEST(Clip, TetSectionsCloseEveryBoxWithTheSkin) {
  std::mt19937 rng(3);
  for (const std::string name : {"u", "l", "random:5"}) {
    const auto ex = polyfab::examples::makeExample(name, {2});
    Points points = ex.polycubeVolume.points;
    Triangles skin;
    for (const auto& f : ex.polycubeSurface.faces) skin.push_back({f[0], f[1], f[2]});
    for (int jitter = 0; jitter < 2; ++jitter) {
      SCOPED_TRACE(name + (jitter ? " jittered" : " on the lattice"));
      if (jitter) {
        std::uniform_real_distribution<double> u(-0.06, 0.06);
        for (auto& p : points) p += Eigen::Vector3d(u(rng), u(rng), u(rng));
      }
      Planes planes;
      for (int a = 0; a < 3; ++a)
        for (int c = -3; c <= 8; ++c) planes[a].push_back(c + 0.25 * (c % 2));
      expectClosedBoxes(points, skin, ex.polycubeVolume.tets, planes);
    }
  }
}

}  // namespace

namespace {

// Two planes crossing an edge a rounding apart (cherchi2016 bunny at R = 1024: the edge from a
// hex corner to its centre crosses x = 394 and z = 118 at parameters 1.9e-16 apart) are two
// vertices, not one: a tolerance that merged them made the faces beside the edge disagree with
// the sections through it. Each fragment lies in the slab its exact signs say, and the
// fragments still tile the triangle.
TEST(Clip, PlanesCrossingAnEdgeARoundingApartAreTwoVertices) {
  Points points{{399.53085046153853, 466.93068800000003, 112.46914953846149},
                {375.73471999999998, 449.24114707692314, 136.2652799999999},
                {400.80844800000006, 465.65309046153851, 157.53846153846155}};
  Triangles tris{{0, 1, 2}};
  Planes planes{{{394.0}, {}, {118.0}}};
  const ClipResult r = clipTriangles(points, tris, planes);
  std::vector<const polyfab::mapping::detail::ClipVertex*> onEdge;
  for (const auto& v : r.vertices)
    if (v.source[0] == 0 && v.source[1] == 1 && v.source[2] < 0) onEdge.push_back(&v);
  ASSERT_EQ(onEdge.size(), 2u);
  EXPECT_NE(onEdge[0]->planes, onEdge[1]->planes);
  // x = 394 comes first from vertex 0 (exactly: 0.23242646406221350 < 0.23242646406221369).
  double area = 0;
  for (const auto& f : r.fragments) {
    ASSERT_GE(f.polygon.size(), 3u);
    for (std::size_t k = 1; k + 1 < f.polygon.size(); ++k)
      area += (r.vertices[f.polygon[k]].point - r.vertices[f.polygon[0]].point)
                  .cross(r.vertices[f.polygon[k + 1]].point - r.vertices[f.polygon[0]].point)
                  .norm() /
              2;
  }
  const double whole = (points[1] - points[0]).cross(points[2] - points[0]).norm() / 2;
  EXPECT_NEAR(area, whole, 1e-12 * whole);
}

// clipSurface() (the triangles no plane reaches tested and placed in parallel) against
// clipTriangle() one triangle after another: the same fragments and the same vertex pool, bit
// for bit, on a jittered grid large enough to be split among threads.
TEST(Clip, SurfaceIsTheSerialClippingBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const int n = 160;
  Points points;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x)
      points.emplace_back(x / 8.0 + (x % 3 ? jitter(rng) / 8 : 0), y / 8.0, jitter(rng));
  Triangles tris;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      tris.push_back({a, b, d});
      tris.push_back({a, d, c});
    }
  const Planes planes{{{2.0, 7.5, 13.25}, {5.0, 11.0}, {0.0}}};
  polyfab::mapping::detail::PlaneClipper serial(points, planes), surface(points, planes);
  std::vector<polyfab::mapping::detail::ClipFragment> one, all;
  for (std::size_t t = 0; t < tris.size(); ++t) serial.clipTriangle(int(t), tris[t], one);
  surface.clipSurface(tris, all);
  ASSERT_EQ(all.size(), one.size());
  ASSERT_GT(one.size(), tris.size()) << "some triangles are cut";
  for (std::size_t f = 0; f < one.size(); ++f) {
    EXPECT_EQ(all[f].element, one[f].element) << f;
    EXPECT_EQ(all[f].slab, one[f].slab) << f;
    EXPECT_EQ(all[f].polygon, one[f].polygon) << f;
  }
  ASSERT_EQ(surface.vertices().size(), serial.vertices().size());
  for (std::size_t v = 0; v < serial.vertices().size(); ++v) {
    const auto &a = surface.vertices()[v], &b = serial.vertices()[v];
    EXPECT_TRUE(a.point == b.point && a.source == b.source && a.weight == b.weight &&
                a.planes == b.planes)
        << v;
  }
  EXPECT_EQ(surface.stats().cutElements, serial.stats().cutElements);
}

}  // namespace
