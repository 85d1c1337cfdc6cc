// Pieces of bare closed models by exact planar cuts: closed, outward pieces whose volumes add up
// to the model's, interfaces on lattice planes shared triangle for triangle, skins that are the
// model's surface; and a brute-force twin that clips the model by every grid box on its own.
#include <gtest/gtest.h>
#include <polyfab/examples/bare_examples.h>
#include <polyfab/examples/examples.h>
#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/mapping/checks.h>
#include <polyfab/mapping/planar_pieces.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/closed_surface.h>
#include <polyfab/vdbcore/voxel_polycube.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <functional>
#include <map>
#include <numeric>
#include <set>

#include "test_common.h"

namespace {

using namespace polyfab;
using io::TriMesh;

struct BareRun {
  TriMesh model;
  vdbcore::VoxelPolycube polycube;
  sweep::Decomposition decomposition;
  mapping::PlanarPieces pieces;
};

BareRun bareRun(TriMesh model, int cells = 12, vdbcore::Align align = vdbcore::Align::Auto,
                sweep::CutMode mode = sweep::CutMode::Paper) {
  BareRun r;
  vdbcore::checkClosedSurface(model);
  r.model = std::move(model);
  vdbcore::VoxelOptions options;
  options.cells = cells;
  options.align = align;
  r.polycube = vdbcore::buildVoxelPolycube(r.model, options);
  sweep::SweepOptions sweepOptions;
  sweepOptions.mode = mode;
  r.decomposition = sweep::decompose(r.polycube.lattice, sweepOptions);
  r.pieces = mapping::cutPlanarPieces(r.model, r.polycube.frame, r.decomposition);
  return r;
}

double modelVolume(const TriMesh& m) { return io::signedVolume(m.points, m.triangles); }

double area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

// Closed (every edge twice, opposite directions), vertex-manifold, Euler characteristic.
struct SurfaceCheck {
  bool closedOriented = true;
  bool vertexManifold = true;
  int euler = 0;
};

SurfaceCheck checkSurface(const std::vector<std::array<int, 3>>& tris) {
  SurfaceCheck check;
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  std::set<int> vertices;
  for (const auto& [e, n] : directed) {
    vertices.insert(e.first);
    auto back = directed.find({e.second, e.first});
    if (n != 1 || back == directed.end() || back->second != 1) check.closedOriented = false;
  }
  // One fan per vertex: walk the corners around each vertex through the directed edges.
  std::map<int, std::vector<std::pair<int, int>>> fans;  // vertex -> (prev, next) per corner
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) fans[t[k]].push_back({t[(k + 2) % 3], t[(k + 1) % 3]});
  for (const auto& [v, corners] : fans) {
    std::map<int, int> nextOf;
    for (const auto& [p, n] : corners) nextOf[n] = p;  // around v: from next to prev
    int steps = 0, cur = corners[0].second;
    do {
      auto it = nextOf.find(cur);
      if (it == nextOf.end()) break;
      cur = it->second;
      ++steps;
    } while (cur != corners[0].second && steps <= int(corners.size()));
    if (steps != int(corners.size())) check.vertexManifold = false;
  }
  check.euler = int(vertices.size()) - int(directed.size() / 2) + int(tris.size());
  return check;
}

// Every property the issue asks for, on one run.
void expectExactPieces(const BareRun& r) {
  const auto& P = r.pieces;
  const double volume = modelVolume(r.model);
  double sum = 0;
  for (std::size_t p = 0; p < P.pieces.size(); ++p) {
    const auto& piece = P.pieces[p];
    if (piece.triangles.empty()) continue;
    const SurfaceCheck c = checkSurface(piece.triangles);
    EXPECT_TRUE(c.closedOriented) << "piece " << p;
    EXPECT_TRUE(c.vertexManifold) << "piece " << p;
    // One connected closed part of genus 0 (V - E + F = 2), unless its other parts touch no
    // other piece (the partition's rule leaves those in place, counted).
    if (P.isolatedParts == 0) {
      EXPECT_EQ(c.euler, 2) << "piece " << p << " is not a ball";
    }
    EXPECT_GT(piece.volume, 0) << "piece " << p;
    sum += piece.volume;
  }
  EXPECT_NEAR(sum, volume, 1e-9 * volume);

  // Interfaces: on one integer lattice plane (the stored lattice points exactly; the model-frame
  // points mapped back to 1e-9 of a cell), and shared triangle for triangle, reversed.
  std::multiset<std::array<int, 5>> faces;
  for (std::size_t p = 0; p < P.pieces.size(); ++p) {
    const auto& piece = P.pieces[p];
    for (std::size_t t = 0; t < piece.triangles.size(); ++t) {
      if (piece.neighbour[t] < 0) continue;
      const auto& tri = piece.triangles[t];
      int onPlane = 0;
      for (int a = 0; a < 3; ++a) {
        const double c = P.latticePoints[tri[0]][a];
        bool exact = c == std::round(c);
        for (int v : tri) exact = exact && P.latticePoints[v][a] == c;
        if (!exact) continue;
        ++onPlane;
        for (int v : tri) EXPECT_NEAR(r.polycube.frame.toLattice(P.points[v])[a], c, 1e-9);
      }
      EXPECT_EQ(onPlane, 1) << "piece " << p << " interface triangle " << t;
      // Canonical rotation of the triangle, with the pair of pieces.
      std::array<int, 3> v = tri;
      std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
      faces.insert({int(p), piece.neighbour[t], v[0], v[1], v[2]});
    }
  }
  EXPECT_GT(faces.size(), 0u) << "no interface at all";
  for (const auto& f : faces)
    EXPECT_EQ(faces.count({f[1], f[0], f[2], f[4], f[3]}), 1u) << "unshared interface";

  // Skin: per model triangle the fragments' area is the triangle's area; the model's vertices
  // are written with their own coordinates.
  std::vector<double> skinArea(r.model.triangles.size(), 0);
  for (const auto& piece : P.pieces)
    for (std::size_t t = 0; t < piece.triangles.size(); ++t)
      if (piece.source[t] >= 0) {
        const auto& tri = piece.triangles[t];
        skinArea[piece.source[t]] += area(P.points[tri[0]], P.points[tri[1]], P.points[tri[2]]);
      }
  for (std::size_t t = 0; t < r.model.triangles.size(); ++t) {
    const auto& tri = r.model.triangles[t];
    const double a = area(r.model.points[tri[0]], r.model.points[tri[1]], r.model.points[tri[2]]);
    ASSERT_NEAR(skinArea[t], a, 1e-9 * a + 1e-300) << "model triangle " << t;
  }
  for (std::size_t v = 0; v < r.model.points.size(); ++v) ASSERT_EQ(P.points[v], r.model.points[v]);
}

// ---- the brute-force twin: clip the model by each grid box on its own, nothing shared ----

using Poly = std::vector<Eigen::Vector3d>;

Poly clipHalf(const Poly& in, int axis, double c, bool keepBelow) {
  Poly out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % in.size()];
    const double da = keepBelow ? c - a[axis] : a[axis] - c;
    const double db = keepBelow ? c - b[axis] : b[axis] - c;
    if (da >= 0) out.push_back(a);
    if ((da > 0 && db < 0) || (da < 0 && db > 0)) out.push_back(a + da / (da - db) * (b - a));
  }
  return out;
}

double polyArea(const Poly& p) {
  double s = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) s += area(p[0], p[k], p[k + 1]);
  return s;
}

void expectTwinAgrees(const BareRun& r) {
  const auto& S = r.pieces.partition;
  const auto& frame = r.polycube.frame;
  // (piece, model triangle) -> skin area, by the twin and by the fast path (model units).
  std::map<std::pair<int, int>, double> twin, fast;
  const Eigen::Vector3i d = S.dims();
  for (std::size_t t = 0; t < r.model.triangles.size(); ++t) {
    Poly tri;
    for (int v : r.model.triangles[t]) tri.push_back(frame.toLattice(r.model.points[v]));
    Eigen::Vector3d lo = tri[0], hi = tri[0];
    for (const auto& p : tri) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    Eigen::Vector3i clo, chi;
    for (int a = 0; a < 3; ++a) clo[a] = S.cellAlong(a, lo[a]), chi[a] = S.cellAlong(a, hi[a]);
    for (int k = clo[2]; k <= chi[2]; ++k)
      for (int j = clo[1]; j <= chi[1]; ++j)
        for (int i = clo[0]; i <= chi[0]; ++i) {
          Poly p = tri;
          const int idx[3] = {i, j, k};
          for (int a = 0; a < 3 && p.size() >= 3; ++a) {
            p = clipHalf(p, a, S.planes[a][idx[a]], false);
            if (p.size() >= 3) p = clipHalf(p, a, S.planes[a][idx[a] + 1], true);
          }
          if (p.size() < 3) continue;
          for (auto& q : p) q = frame.toModel(q);
          twin[{S.label[S.cellIndex(i, j, k)], int(t)}] += polyArea(p);
        }
  }
  (void)d;
  for (std::size_t p = 0; p < r.pieces.pieces.size(); ++p) {
    const auto& piece = r.pieces.pieces[p];
    for (std::size_t t = 0; t < piece.triangles.size(); ++t)
      if (piece.source[t] >= 0) {
        const auto& tri = piece.triangles[t];
        fast[{piece.region[t], piece.source[t]}] +=
            area(r.pieces.points[tri[0]], r.pieces.points[tri[1]], r.pieces.points[tri[2]]);
      }
  }
  double total = 0;
  for (const auto& [key, a] : twin) total += a;
  for (const auto& [key, a] : twin) {
    const auto it = fast.find(key);
    const double f = it == fast.end() ? 0 : it->second;
    EXPECT_NEAR(f, a, 1e-9 * total) << "piece " << key.first << " model triangle " << key.second;
  }
  for (const auto& [key, a] : fast)
    if (!twin.count(key)) {
      EXPECT_NEAR(a, 0, 1e-9 * total) << "piece " << key.first;
    }
}

TEST(PlanarPieces, BlobPiecesAreClosedAndExact) {
  const BareRun r = bareRun(examples::makeBareExample("blob"));
  EXPECT_GT(r.pieces.pieces.size(), 1u);
  EXPECT_GT(r.pieces.clippedTriangles, 0u);
  expectExactPieces(r);
  expectTwinAgrees(r);
}

TEST(PlanarPieces, TiltedTorusIsAlignedAndExact) {
  const BareRun r = bareRun(examples::makeBareExample("torus"));
  EXPECT_TRUE(r.polycube.aligned);
  EXPECT_GT(r.polycube.boxVolumeGain, 1.2);
  expectExactPieces(r);
  expectTwinAgrees(r);
  const BareRun plain = bareRun(examples::makeBareExample("torus"), 12, vdbcore::Align::None);
  EXPECT_FALSE(plain.polycube.aligned);
  expectExactPieces(plain);
}

TEST(PlanarPieces, EveryCutModeOnRandomBlobs) {
  for (int seed = 1; seed <= 4; ++seed)
    for (auto mode : {sweep::CutMode::Paper, sweep::CutMode::Local, sweep::CutMode::Minimal}) {
      SCOPED_TRACE("blob:" + std::to_string(seed) + " " + sweep::toString(mode));
      const BareRun r = bareRun(examples::makeBareExample("blob:" + std::to_string(seed)),
                                8 + 2 * seed, vdbcore::Align::Auto, mode);
      expectExactPieces(r);
      if (mode == sweep::CutMode::Paper) expectTwinAgrees(r);
    }
}

TEST(PlanarPieces, WarpedBoxUnions) {
  for (const std::string name : {"u", "l", "cubespike", "random:3", "random:11"}) {
    SCOPED_TRACE(name);
    examples::ExampleOptions options;
    options.refine = 3;
    const examples::ExamplePair pair = examples::makeExample(name, options);
    const BareRun r = bareRun(vdbcore::surfaceOf(pair.modelSurface), 16);
    expectExactPieces(r);
    expectTwinAgrees(r);
  }
}

TEST(PlanarPieces, AxisAlignedBoxUnionFacesOnGridPlanes) {
  // The polycube surface itself: its faces lie on integer planes, the grid is nudged off them.
  examples::ExampleOptions options;
  options.refine = 1;
  const examples::ExamplePair pair = examples::makeExample("u", options);
  const BareRun r = bareRun(vdbcore::surfaceOf(pair.polycubeSurface), 12, vdbcore::Align::None);
  expectExactPieces(r);
  expectTwinAgrees(r);
}

// Two meshes in one: @a b moved by @a shift and scaled, optionally turned inside out (a cavity).
TriMesh combine(const TriMesh& a, const TriMesh& b, const Eigen::Vector3d& shift, double scale,
                bool inward) {
  TriMesh m = a;
  const int base = int(m.points.size());
  for (const auto& p : b.points) m.points.push_back(p * scale + shift);
  for (auto t : b.triangles) {
    if (inward) std::swap(t[1], t[2]);
    m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return m;
}

TEST(PlanarPieces, TwoShellsGiveTwoPolycubeComponents) {
  const TriMesh blob = examples::makeBareExample("blob");
  const BareRun r =
      bareRun(combine(blob, examples::makeBareExample("blob:2"), {3.2, 0.4, 0.1}, 0.8, false), 14);
  EXPECT_EQ(r.polycube.components, 2);
  expectExactPieces(r);
  expectTwinAgrees(r);
}

TEST(PlanarPieces, ACavityStaysInTheSkin) {
  // A blob with a smaller blob-shaped void inside: the voxel polycube fills the void, the pieces
  // keep its surface as skin, and the volumes still add up to the hollow model's.
  const TriMesh blob = examples::makeBareExample("blob");
  const BareRun r = bareRun(combine(blob, blob, {0.05, -0.1, 0.15}, 0.35, true), 12);
  EXPECT_EQ(r.polycube.components, 1);
  // The cell at the void's centre is in the polycube (filled as a cavity, or never out).
  const Eigen::Vector3d l = r.polycube.frame.toLattice(Eigen::Vector3d(0.05, -0.1, 0.15) +
                                                       0.35 * Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_TRUE(r.polycube.cells[r.polycube.cellIndex(int(l[0]), int(l[1]), int(l[2]))]);
  expectExactPieces(r);
  expectTwinAgrees(r);
}

TEST(PlanarPieces, PiecesPassTheChecksAndTheWriters) {
  const BareRun r = bareRun(examples::makeBareExample("torus"));
  const mapping::Pieces pieces = mapping::toPieces(r.pieces, r.decomposition);
  ASSERT_EQ(pieces.pieces.size(), r.pieces.pieces.size());
  for (const auto& check : mapping::checkPieces(pieces)) {
    EXPECT_TRUE(check.closed && check.manifold && check.oriented && check.outward)
        << check.describe();
  }
}

TEST(PlanarPieces, SameBytesForAnyThreadCount) {
  const TriMesh blob = examples::makeBareExample("blob:7");
  BareRun one, many;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = bareRun(blob);
  }
  many = bareRun(blob);
  ASSERT_EQ(one.pieces.points.size(), many.pieces.points.size());
  EXPECT_TRUE(one.pieces.points == many.pieces.points);
  ASSERT_EQ(one.pieces.pieces.size(), many.pieces.pieces.size());
  for (std::size_t p = 0; p < one.pieces.pieces.size(); ++p)
    EXPECT_TRUE(one.pieces.pieces[p].triangles == many.pieces.pieces[p].triangles);
}

TEST(PlanarPieces, EveryPointOfSpaceHasOnePieceAndRegionsAreConnected) {
  const BareRun r = bareRun(examples::makeBareExample("torus"), 10);
  const auto& S = r.pieces.partition;
  const Eigen::Vector3i d = S.dims();
  std::vector<int> seen(std::size_t(S.pieceCount), 0);
  // Union-find over face-adjacent cells of the same piece: one component per piece.
  std::vector<int> parent(S.label.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const int c = int(S.cellIndex(i, j, k));
        ASSERT_GE(S.label[c], 0);
        ASSERT_LT(S.label[c], S.pieceCount);
        if (i + 1 < d[0] && S.label[S.cellIndex(i + 1, j, k)] == S.label[c])
          parent[find(int(S.cellIndex(i + 1, j, k)))] = find(c);
        if (j + 1 < d[1] && S.label[S.cellIndex(i, j + 1, k)] == S.label[c])
          parent[find(int(S.cellIndex(i, j + 1, k)))] = find(c);
        if (k + 1 < d[2] && S.label[S.cellIndex(i, j, k + 1)] == S.label[c])
          parent[find(int(S.cellIndex(i, j, k + 1)))] = find(c);
      }
  std::vector<std::set<int>> roots(std::size_t(S.pieceCount));
  for (std::size_t c = 0; c < S.label.size(); ++c) roots[S.label[c]].insert(find(int(c)));
  for (int p = 0; p < S.pieceCount; ++p) EXPECT_EQ(roots[p].size(), 1u) << "piece " << p;
}

TEST(PlanarPieces, BunnyModelSurface) {
  POLYFAB_SHARED_OR_SKIP(path, "cherchi2016/bunny/model_out.mesh");
  const BareRun r = bareRun(vdbcore::surfaceOf(io::readMesh(path)), 12);
  expectExactPieces(r);
  expectTwinAgrees(r);
}

TEST(PlanarPieces, KittySurface) {
  POLYFAB_SHARED_OR_SKIP(path, "huang2014/kitty/orig.obj");
  const BareRun r = bareRun(vdbcore::surfaceOf(io::readMesh(path)), 14);
  expectExactPieces(r);
  expectTwinAgrees(r);
}

}  // namespace
