// The dense baseline of the benchmarks (benchmarks/baseline) against the engine: the same pieces
// from the same snapped polycube, and octree point location against brute force.
#include <baseline.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice.h>
#include <polyfab/vdbcore/pair.h>
#include <polyfab/vdbcore/snap.h>
#include <synthetic.h>

#include <algorithm>
#include <random>

#include "test_common.h"
#include "voxels.h"

namespace polyfab::test {
namespace {

std::vector<Box> boxesOf(const baseline::Labelling& l) {
  std::vector<Box> boxes;
  for (const auto& p : l.pieces) boxes.push_back({p.min, p.max, p.internal});
  std::sort(boxes.begin(), boxes.end());
  return boxes;
}

baseline::CellSet cellsOf(const Voxels& v) {
  baseline::CellSet c;
  c.dims = v.n;
  c.inside = v.v;
  return c;
}

struct Both {
  sweep::Decomposition engine;
  baseline::Labelling dense;
  baseline::EdgeSweep edges;
};

// The cells as given: scale 1 (the default would scale integer polycubes up to >= 64 cells).
vdbcore::SnapOptions unitScale() {
  vdbcore::SnapOptions o;
  o.scale = 1;
  return o;
}

// Both pipelines from one snapped polycube.
Both runBoth(const vdbcore::MeshPair& pair, const vdbcore::SnapOptions& snap = unitScale()) {
  const vdbcore::SnappedPolycube snapped = vdbcore::snapPolycube(pair, snap);
  Both out;
  out.engine = sweep::decompose(vdbcore::rasterize(snapped));
  baseline::DenseLattice dense = baseline::voxelize(snapped);
  out.edges = baseline::findConcaveEdges(dense);
  out.dense = baseline::labelPieces(dense, out.edges);
  return out;
}

void expectSamePieces(const Both& b, const std::string& what) {
  EXPECT_EQ(boxesOf(b.dense), test::boxesOf(b.engine)) << what;
  EXPECT_EQ(b.edges.concaveEdges, b.engine.concaveEdgeCount) << what;
  EXPECT_EQ(b.edges.nonManifoldEdges, b.engine.nonManifoldEdgeCount) << what;
  for (const auto& p : b.dense.pieces) EXPECT_TRUE(p.isBox()) << what;
}

TEST(Baseline, VoxelizeMatchesTheCells) {
  const Voxels v = randomBoxes(3, 5);
  const auto snapped = vdbcore::snapPolycube(baseline::pairFromCells(cellsOf(v)), unitScale());
  const baseline::DenseLattice dense = baseline::voxelize(snapped);
  EXPECT_EQ(dense.insideCount, v.count());
  for (int k = 0; k < dense.dims[2]; ++k)
    for (int j = 0; j < dense.dims[1]; ++j)
      for (int i = 0; i < dense.dims[0]; ++i) {
        const Eigen::Vector3i c = dense.min + Eigen::Vector3i(i, j, k);
        ASSERT_EQ(dense.inside(i, j, k), v(c[0], c[1], c[2])) << c.transpose();
      }
}

TEST(Baseline, GoodUGivesFivePieces) {
  const Both b = runBoth(baseline::pairFromCells(cellsOf(goodU())));
  EXPECT_EQ(b.dense.pieces.size(), 5u);
  expectSamePieces(b, "goodU");
  EXPECT_EQ(boxesOf(b.dense), referencePieces(goodU(), sweep::CutMode::Paper));
}

TEST(Baseline, SameShapesAsTheEngine) {
  const std::pair<const char*, Voxels> shapes[] = {
      {"L", lShape()}, {"cubespike", cubeSpike()}, {"stairs", stairs()}};
  for (const auto& [name, v] : shapes) {
    const Both b = runBoth(baseline::pairFromCells(cellsOf(v)));
    expectSamePieces(b, name);
    EXPECT_EQ(boxesOf(b.dense), referencePieces(v, sweep::CutMode::Paper)) << name;
  }
}

TEST(Baseline, AgreesWithTheEngineOnRandomPolycubes) {
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    const Voxels v = randomBoxes(seed, 2 + int(seed % 5));
    if (v.count() == 0) continue;
    const vdbcore::MeshPair pair = baseline::pairFromCells(cellsOf(v));
    const Both b = runBoth(pair);
    expectSamePieces(b, "seed " + std::to_string(seed));
    EXPECT_EQ(boxesOf(b.dense), referencePieces(v, sweep::CutMode::Paper)) << "seed " << seed;
  }
}

TEST(Baseline, AgreesWithTheEngineWhenScaledUp) {
  // The benchmarks' synthetic input at a few resolutions: non-unit cells, off-origin boxes.
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const vdbcore::MeshPair pair = baseline::pairFromCells(baseline::randomBoxUnion(seed));
    for (int resolution : {16, 40, 64}) {
      vdbcore::SnapOptions snap;
      snap.resolution = resolution;
      const Both b = runBoth(pair, snap);
      expectSamePieces(b, "seed " + std::to_string(seed) + " R " + std::to_string(resolution));
    }
  }
}

struct CherchiPair {
  const char* model;
  const char* polycube;
  std::size_t pieces, internal;
};

TEST(Baseline, AgreesWithTheEngineOnCherchi2016AtScale1) {
  const CherchiPair pairs[] = {
      {"cherchi2016/bunny/model_out.mesh", "cherchi2016/bunny/polycube_out.mesh", 63, 1},
      {"cherchi2016/hand/model_out.mesh", "cherchi2016/hand/polycube_out.mesh", 26, 0},
      {"cherchi2016/asm/model_in.mesh", "cherchi2016/asm/polycube_in.mesh", 66, 2},
      {"cherchi2016/asm/model_out.mesh", "cherchi2016/asm/polycube_out.mesh", 32, 0},
  };
  for (const auto& c : pairs) {
    POLYFAB_SHARED_OR_SKIP(model, c.model);
    POLYFAB_SHARED_OR_SKIP(polycube, c.polycube);
    const vdbcore::MeshPair pair = vdbcore::loadPair(model, polycube);
    vdbcore::SnapOptions snap;
    snap.scale = 1;
    const Both b = runBoth(pair, snap);
    expectSamePieces(b, c.polycube);
    EXPECT_EQ(b.dense.pieces.size(), c.pieces) << c.polycube;
    const auto internal = std::count_if(b.dense.pieces.begin(), b.dense.pieces.end(),
                                        [](const baseline::Piece& p) { return p.internal; });
    EXPECT_EQ(std::size_t(internal), c.internal) << c.polycube;
    // Scaled to a resolution, face vertices land off the lattice: the column tests meet
    // triangle edges at arbitrary positions, and both must still agree.
    vdbcore::SnapOptions scaled;
    scaled.resolution = 150;
    expectSamePieces(runBoth(pair, scaled), std::string(c.polycube) + " at R 150");
  }
}

void expectOctreeMatchesBruteForce(const vdbcore::SnappedPolycube& s, int queries,
                                   std::uint32_t seed) {
  const baseline::Octree octree(s.points, s.triangles);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& t : s.triangles)
    for (int v : t) {
      lo = lo.cwiseMin(s.points[v]);
      hi = hi.cwiseMax(s.points[v]);
    }
  const Eigen::Vector3d pad = 0.1 * (hi - lo);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int q = 0; q < queries; ++q) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = lo[a] - pad[a] + unit(rng) * (hi[a] - lo[a] + 2 * pad[a]);
    // Half the queries on the surface itself, where the mapping asks them.
    if (q % 2) {
      const auto& t = s.triangles[std::size_t(rng() % s.triangles.size())];
      double w0 = unit(rng), w1 = unit(rng) * (1 - w0);
      p = w0 * s.points[t[0]] + w1 * s.points[t[1]] + (1 - w0 - w1) * s.points[t[2]];
    }
    const baseline::Location fast = octree.locate(p), slow = octree.locateBruteForce(p);
    ASSERT_GE(fast.triangle, 0);
    ASSERT_NEAR(fast.distance, slow.distance, 1e-9) << "query " << q;
    // Ties (points on shared edges) may pick another triangle at the same distance; the
    // barycentrics must reproduce the closest point either way.
    const auto& t = s.triangles[std::size_t(fast.triangle)];
    const Eigen::Vector3d c = fast.barycentric[0] * s.points[t[0]] +
                              fast.barycentric[1] * s.points[t[1]] +
                              fast.barycentric[2] * s.points[t[2]];
    EXPECT_NEAR((c - p).norm(), slow.distance, 1e-9) << "query " << q;
    EXPECT_NEAR(fast.barycentric.sum(), 1.0, 1e-12);
    EXPECT_GE(fast.barycentric.minCoeff(), -1e-12);
  }
}

TEST(Baseline, OctreeClosestTriangleMatchesBruteForce) {
  const vdbcore::MeshPair pair = baseline::pairFromCells(baseline::randomBoxUnion(5));
  vdbcore::SnapOptions snap;
  snap.resolution = 100;
  expectOctreeMatchesBruteForce(vdbcore::snapPolycube(pair, snap), 2000, 1);
}

TEST(Baseline, OctreeOnBunnyMatchesBruteForce) {
  POLYFAB_SHARED_OR_SKIP(model, "cherchi2016/bunny/model_out.mesh");
  POLYFAB_SHARED_OR_SKIP(polycube, "cherchi2016/bunny/polycube_out.mesh");
  expectOctreeMatchesBruteForce(vdbcore::snapPolycube(vdbcore::loadPair(model, polycube)), 500, 2);
}

}  // namespace
}  // namespace polyfab::test
