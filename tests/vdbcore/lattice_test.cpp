#include <polyfab/examples/examples.h>
#include <polyfab/io/error.h>
#include <polyfab/vdbcore/lattice_grid.h>
#include <polyfab/vdbcore/pair.h>
#include <tbb/global_control.h>

#include <random>

#include "test_common.h"

namespace polyfab::test {
namespace {

using Eigen::Vector3d;

struct Snapped {
  vdbcore::MeshPair pair;
  vdbcore::SnappedPolycube polycube;
  int cells = 0;
};

Snapped snapExample(const std::string& name, double scale,
                    const Vector3d& shift = Vector3d::Zero()) {
  auto ex = examples::makeExample(name, {2});
  Snapped s{vdbcore::makePair(ex.modelSurface, ex.polycubeSurface), {}, ex.cellCount};
  for (auto& p : s.pair.polycubePoints) p += shift;
  vdbcore::SnapOptions o;
  o.scale = scale;
  s.polycube = vdbcore::snapPolycube(s.pair, o);
  return s;
}

// Brute force: parity of crossings of a ray from p along +x with the snapped triangles.
bool insideByRay(const vdbcore::SnappedPolycube& s, const Vector3d& p) {
  int crossings = 0;
  for (const auto& t : s.triangles) {
    const Vector3d a = s.points[t[0]], b = s.points[t[1]], c = s.points[t[2]];
    const Vector3d dir(1, 0, 0), e1 = b - a, e2 = c - a, h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) continue;
    const Vector3d sv = p - a;
    const double u = sv.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Vector3d q = sv.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

TEST(Lattice, RasterizationAgreesWithRayParity) {
  for (const std::string name : {"u", "cubespike", "stairs", "random:3", "random:17"}) {
    for (double scale : {1.0, 3.0, 11.0}) {
      const auto s = snapExample(name, scale, Vector3d(-2, 1, 0));
      const auto lattice = vdbcore::rasterize(s.polycube);
      EXPECT_EQ(lattice.activeVoxelCount(), std::uint64_t(s.cells * scale * scale * scale)) << name;
      std::mt19937 rng(7);
      const Eigen::Vector3i lo = lattice.min() - Eigen::Vector3i::Ones(),
                            hi = lattice.max() + Eigen::Vector3i::Ones();
      for (int n = 0; n < 300; ++n) {
        Eigen::Vector3i v;
        for (int a = 0; a < 3; ++a) v[a] = lo[a] + int(rng() % std::uint32_t(hi[a] - lo[a]));
        // Off-centre sample so the ray misses triangle edges.
        const Vector3d p = v.cast<double>() + Vector3d(0.5, 0.4371, 0.5813);
        ASSERT_EQ(lattice.voxelInside(v[0], v[1], v[2]), insideByRay(s.polycube, p))
            << name << " scale " << scale << " voxel " << v.transpose();
      }
    }
  }
}

TEST(Lattice, InteriorIsTilesAndOnlyTheSurfaceHasLeaves) {
  // A cube-aligned polycube at scale 64: every face lies on a multiple of 8, so no leaf at all.
  auto s = snapExample("cubespike", 64);
  auto lattice = vdbcore::rasterize(s.polycube);
  EXPECT_EQ(lattice.leafCount(), 0u);
  EXPECT_EQ(lattice.activeVoxelCount(), 33ull * 64 * 64 * 64);
  // At an unaligned scale the leaves line the surface only: far fewer than the interior blocks.
  s = snapExample("cubespike", 61);
  lattice = vdbcore::rasterize(s.polycube);
  EXPECT_GT(lattice.leafCount(), 0u);
  EXPECT_LT(lattice.leafCount() * 512, lattice.activeVoxelCount() / 2);
  EXPECT_GT(lattice.tileCount(), 0u);
}

TEST(Lattice, CompressedCellsMatchTheGrid) {
  const auto s = snapExample("random:23", 5);
  const auto lattice = vdbcore::rasterize(s.polycube);
  const auto& P = lattice.planes();
  const Eigen::Vector3i d = lattice.cellDims();
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        EXPECT_EQ(lattice.inside(i, j, k),
                  lattice.voxelInside(P[0][i], P[1][j], P[2][k]) &&
                      lattice.voxelInside(P[0][i + 1] - 1, P[1][j + 1] - 1, P[2][k + 1] - 1));
}

TEST(Lattice, SameGridForAnyThreadCount) {
  const auto s = snapExample("random:31", 37);
  std::vector<vdbcore::Lattice> lattices;
  for (int threads : {1, 2, 8}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    lattices.push_back(vdbcore::rasterize(s.polycube));
  }
  for (std::size_t i = 1; i < lattices.size(); ++i) {
    EXPECT_TRUE(vdbcore::maskGrid(lattices[0])
                    ->tree()
                    .hasSameTopology(vdbcore::maskGrid(lattices[i])->tree()));
    EXPECT_EQ(lattices[0].leafCount(), lattices[i].leafCount());
    EXPECT_EQ(lattices[0].tileCount(), lattices[i].tileCount());
  }
}

TEST(Lattice, TransformMapsLatticeToPolycube) {
  auto ex = examples::makeExample("l", {1});
  auto pair = vdbcore::makePair(ex.modelSurface, ex.polycubeSurface);
  for (auto& p : pair.polycubePoints) p = p * 0.5 + Vector3d(1, 2, 3);
  vdbcore::SnapOptions o;
  o.resolution = 30;
  const auto s = vdbcore::snapPolycube(pair, o);
  const auto lattice = vdbcore::rasterize(s);
  const auto& xform = vdbcore::maskGrid(lattice)->transform();
  const openvdb::Vec3d world = xform.indexToWorld(openvdb::Vec3d(10, 0, 0));
  const Vector3d expected = s.toPolycube(Vector3d(10, 0, 0));
  EXPECT_NEAR(world.x(), expected.x(), 1e-12);
  EXPECT_NEAR(world.y(), expected.y(), 1e-12);
  EXPECT_NEAR(world.z(), expected.z(), 1e-12);
}

TEST(Lattice, AbsurdResolutionIsRefusedBeforeAllocating) {
  auto ex = examples::makeExample("u", {1});
  auto pair = vdbcore::makePair(ex.modelSurface, ex.polycubeSurface);
  vdbcore::SnapOptions o;
  o.resolution = 1 << 20;
  const auto s = vdbcore::snapPolycube(pair, o);
  vdbcore::RasterOptions r;
  r.memoryLimit = std::size_t(1) << 30;
  try {
    vdbcore::rasterize(s, r);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lower lattice.resolution"), std::string::npos)
        << e.what();
  }
}

TEST(Lattice, SelfOverlappingPolycubeIsAGeometryError) {
  // Two copies of one cube's faces: winding number 2 inside.
  auto ex = examples::makeExample("l", {1});
  io::Mesh twice = ex.polycubeSurface;
  const int n = int(twice.points.size());
  for (const auto& p : ex.polycubeSurface.points) twice.points.push_back(p);
  twice.faces.append(ex.polycubeSurface.faces, n);
  auto pair = vdbcore::makePair(twice, twice);
  vdbcore::SnapOptions o;
  o.scale = 1;
  EXPECT_THROW(vdbcore::rasterize(vdbcore::snapPolycube(pair, o)), GeometryError);
}

TEST(Lattice, FromCellsValidatesItsInput) {
  EXPECT_THROW(vdbcore::Lattice::fromCells({{{0}, {0, 1}, {0, 1}}}, {1}), InputError);
  EXPECT_THROW(vdbcore::Lattice::fromCells({{{0, 1}, {0, 1}, {0, 1}}}, {1, 1}), InputError);
  auto l = vdbcore::Lattice::fromCells({{{-5, 3}, {0, 1}, {2, 9}}}, {1});
  EXPECT_EQ(l.activeVoxelCount(), 8u * 1 * 7);
  vdbcore::Lattice copy = l;
  EXPECT_EQ(copy.activeVoxelCount(), l.activeVoxelCount());
  EXPECT_TRUE(copy.voxelInside(-5, 0, 8));
  EXPECT_FALSE(copy.voxelInside(3, 0, 8));
}

}  // namespace
}  // namespace polyfab::test
