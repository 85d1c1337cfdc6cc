// End-to-end mapping on the shared third-party pairs (skipped where ../shared/data is absent).
#include <gtest/gtest.h>
#include <polyfab/mapping/checks.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice.h>
#include <polyfab/vdbcore/pair.h>
#include <polyfab/vdbcore/snap.h>

#include "test_common.h"

namespace {

namespace vdb = polyfab::vdbcore;

polyfab::mapping::Pieces mapPair(const std::filesystem::path& model,
                                 const std::filesystem::path& polycube, const vdb::SnapOptions& so,
                                 std::size_t& cuboids) {
  const vdb::MeshPair pair = vdb::loadPair(model, polycube);
  const vdb::SnappedPolycube snapped = vdb::snapPolycube(pair, so);
  const vdb::Lattice lattice = vdb::rasterize(snapped);
  const polyfab::sweep::Decomposition d = polyfab::sweep::decompose(lattice);
  cuboids = d.cuboids.size();
  return polyfab::mapping::mapPieces(pair, snapped, lattice, d);
}

void expectBalls(const polyfab::mapping::Pieces& pieces) {
  std::size_t bad = 0;
  for (const auto& piece : pieces.pieces) {
    const auto c = polyfab::mapping::checkPiece(pieces, piece.id);
    if (!c.isBall() && bad++ < 5) ADD_FAILURE() << "piece " << piece.id << ": " << c.describe();
  }
  EXPECT_EQ(bad, 0u);
}

TEST(RealData, BunnyHexPairMapsToClosedPieces) {
  POLYFAB_SHARED_OR_SKIP(model, "cherchi2016/bunny/model_out.mesh");
  POLYFAB_SHARED_OR_SKIP(polycube, "cherchi2016/bunny/polycube_out.mesh");
  std::size_t cuboids = 0;
  const auto pieces = mapPair(model, polycube, {}, cuboids);
  EXPECT_EQ(pieces.pieces.size(), 63u);
  expectBalls(pieces);
  EXPECT_GT(pieces.interfaceVertices, 0u);
}

TEST(RealData, KittyTetsFallBackOnInvertedTets) {
  POLYFAB_SHARED_OR_SKIP(model, "huang2014/kitty-tet/orig.tet.vtk");
  POLYFAB_SHARED_OR_SKIP(polycube, "huang2014/kitty-tet/polycube.tet.vtk");
  vdb::SnapOptions so;
  so.resolution = 64;
  std::size_t cuboids = 0;
  const auto pieces = mapPair(model, polycube, so, cuboids);
  EXPECT_EQ(pieces.pieces.size(), cuboids);
  expectBalls(pieces);
  // Fallbacks are rare: inverted tets cover a small part of the interior.
  EXPECT_LT(pieces.fallbacks, pieces.interfaceVertices / 10 + 1);
}

TEST(RealData, KittySurfaceUsesTheHarmonicExtension) {
  POLYFAB_SHARED_OR_SKIP(model, "huang2014/kitty/orig.obj");
  POLYFAB_SHARED_OR_SKIP(polycube, "huang2014/kitty/polycube.obj");
  vdb::SnapOptions so;
  so.resolution = 64;
  std::size_t cuboids = 0;
  const auto pieces = mapPair(model, polycube, so, cuboids);
  expectBalls(pieces);
  for (const auto& p : pieces.points) ASSERT_TRUE(p.allFinite());
}

}  // namespace
