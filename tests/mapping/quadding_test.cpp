// White-box tests of the boundary quadding on hand-made compressed grids (private header).
#include "quadding.h"

#include <gtest/gtest.h>
#include <polyfab/mapping/checks.h>

#include <Eigen/Dense>
#include <algorithm>
#include <map>
#include <random>
#include <set>

namespace {

using polyfab::mapping::checkPiece;
using polyfab::mapping::FaceTag;
using polyfab::mapping::Pieces;
using polyfab::mapping::detail::buildBoundaryQuads;
using polyfab::mapping::detail::CellGrid;
using polyfab::mapping::detail::sampleCoordinates;

CellGrid makeGrid(std::array<std::vector<int>, 3> planes) {
  CellGrid g;
  g.planes = std::move(planes);
  for (int a = 0; a < 3; ++a) g.dims[a] = int(g.planes[a].size()) - 1;
  g.piece.assign(std::size_t(g.dims.prod()), -1);
  g.inside.assign(std::size_t(g.dims.prod()), 0);
  return g;
}

// Quad the grid and give every vertex its lattice position (identity map), with volumes.
Pieces quad(const CellGrid& g, int pieceCount, int quadSize) {
  Pieces pieces;
  pieces.pieces.resize(pieceCount);
  for (int p = 0; p < pieceCount; ++p) pieces.pieces[p].id = p;
  buildBoundaryQuads(g, quadSize, pieces);
  for (const auto& l : pieces.latticePoints) pieces.points.push_back(l.cast<double>());
  for (auto& piece : pieces.pieces) {
    double v = 0;
    for (const auto& q : piece.quads) {
      const auto &a = pieces.points[q[0]], &b = pieces.points[q[1]], &c = pieces.points[q[2]],
                 &d = pieces.points[q[3]];
      v += a.dot(b.cross(c)) + a.dot(c.cross(d));
    }
    piece.volume = v / 6;
  }
  return pieces;
}

// Every piece is a ball; every interface quad appears reversed in the neighbour, with the same
// vertex ids; quads are axis-aligned squares of side <= quadSize.
void expectConsistent(const Pieces& pieces, int quadSize) {
  std::set<std::array<int, 4>> all;
  for (const auto& piece : pieces.pieces) {
    if (piece.quads.empty()) continue;
    const auto c = checkPiece(pieces, piece.id);
    EXPECT_TRUE(c.isBall()) << "piece " << piece.id << ": " << c.describe();
    for (const auto& q : piece.quads) all.insert(q);
  }
  for (const auto& piece : pieces.pieces)
    for (std::size_t f = 0; f < piece.quads.size(); ++f) {
      const auto& q = piece.quads[f];
      const Eigen::Vector3i d =
          (pieces.latticePoints[q[2]] - pieces.latticePoints[q[0]]).cwiseAbs();
      EXPECT_EQ((d.array() == 0).count(), 1);
      EXPECT_LE(d.maxCoeff(), quadSize);
      if (piece.tags[f] == FaceTag::Interface) {
        const int other = piece.neighbours[f];
        ASSERT_GE(other, 0);
        const std::array<int, 4> reversed{q[0], q[3], q[2], q[1]};
        const auto& oq = pieces.pieces[other].quads;
        EXPECT_NE(std::find(oq.begin(), oq.end(), reversed), oq.end());
      } else {
        EXPECT_EQ(piece.neighbours[f], -1);
        for (int v : q) EXPECT_TRUE(pieces.onSkin[v]);
      }
    }
}

TEST(SampleCoordinates, PlanesAndMultiplesOfTheQuadSize) {
  EXPECT_EQ(sampleCoordinates({0, 4, 8}, 1), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(sampleCoordinates({0, 4, 8}, 3), (std::vector<int>{0, 3, 4, 6, 8}));
  EXPECT_EQ(sampleCoordinates({-5, 1}, 4), (std::vector<int>{-5, -4, 0, 1}));
  EXPECT_EQ(sampleCoordinates({2, 5}, 10), (std::vector<int>{2, 5}));
}

// A 2L x L x L box split at x = L into two pieces.
class SplitBox : public ::testing::TestWithParam<int> {};

TEST_P(SplitBox, QuadCountsAreAnalytic) {
  const int quadSize = GetParam();
  const int L = 4;
  CellGrid g = makeGrid({{{0, L, 2 * L}, {0, L}, {0, L}}});
  g.inside = {1, 1};
  g.piece = {0, 1};
  const Pieces pieces = quad(g, 2, quadSize);
  const int n = int(sampleCoordinates({0, L}, quadSize).size()) - 1;  // intervals per side of L
  for (const auto& piece : pieces.pieces) {
    EXPECT_EQ(piece.quads.size(), std::size_t(6 * n * n));
    EXPECT_EQ(std::count(piece.tags.begin(), piece.tags.end(), FaceTag::Interface), n * n);
    EXPECT_NEAR(piece.volume, L * L * L, 1e-12);
  }
  // Vertices: the surface of the sample grid of the whole box plus the interior of the cut.
  const int nx = int(sampleCoordinates({0, L, 2 * L}, quadSize).size()) - 1;
  const int surface = 2 * ((nx + 1) * (n + 1) + (n + 1) * (n - 1) + (nx - 1) * (n - 1));
  EXPECT_EQ(pieces.latticePoints.size(), std::size_t(surface + (n - 1) * (n - 1)));
  std::size_t skin = std::count(pieces.onSkin.begin(), pieces.onSkin.end(), 1);
  EXPECT_EQ(skin, std::size_t(surface));
  expectConsistent(pieces, quadSize);
}

INSTANTIATE_TEST_SUITE_P(QuadSizes, SplitBox, ::testing::Values(1, 2, 3, 4, 8));

TEST(Quadding, UnitSplitBoxAtQ1AndQ2) {
  // The brief's 2x1x1 box in two: one cell per piece whatever the quad size.
  for (int q : {1, 2}) {
    CellGrid g = makeGrid({{{0, 1, 2}, {0, 1}, {0, 1}}});
    g.inside = {1, 1};
    g.piece = {0, 1};
    const Pieces pieces = quad(g, 2, q);
    EXPECT_EQ(pieces.pieces[0].quads.size(), 6u);
    EXPECT_EQ(pieces.pieces[0].interfaceFaces + pieces.pieces[0].skinFaces,
              0u);  // not counted here
    EXPECT_EQ(pieces.latticePoints.size(), 12u);
    expectConsistent(pieces, q);
  }
}

TEST(Quadding, FacesBetweenCuboidsOfOnePieceAreDropped) {
  // An L of three cells; cells 0 and 1 form piece 0, cell 2 is piece 1.
  CellGrid g = makeGrid({{{0, 2, 4}, {0, 2, 4}, {0, 2}}});
  g.inside = {1, 1, 1, 0};
  g.piece = {0, 0, 1, -1};
  const Pieces pieces = quad(g, 2, 1);
  EXPECT_NEAR(pieces.pieces[0].volume, 16, 1e-12);
  EXPECT_NEAR(pieces.pieces[1].volume, 8, 1e-12);
  // Piece 0 is a 4x2x2 box: 2*(8+4+8) = 40 unit quads, 4 of them against piece 1.
  EXPECT_EQ(pieces.pieces[0].quads.size(), 40u);
  EXPECT_EQ(
      std::count(pieces.pieces[0].tags.begin(), pieces.pieces[0].tags.end(), FaceTag::Interface),
      4);
  expectConsistent(pieces, 1);
}

TEST(Quadding, RandomGridsGiveClosedConformingPieces) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 25; ++trial) {
    std::array<std::vector<int>, 3> planes;
    for (int a = 0; a < 3; ++a) {
      int x = int(rng() % 3) - 1;
      const int count = 2 + int(rng() % 4);
      for (int i = 0; i < count; ++i) {
        planes[a].push_back(x);
        x += 1 + int(rng() % 4);
      }
    }
    CellGrid g = makeGrid(planes);
    int pieceCount = 0;
    double expected = 0;
    std::vector<double> cellVolume;
    for (int k = 0; k < g.dims[2]; ++k)
      for (int j = 0; j < g.dims[1]; ++j)
        for (int i = 0; i < g.dims[0]; ++i) {
          const std::size_t idx = g.index(i, j, k);
          g.inside[idx] = rng() % 3 != 0;
          if (g.inside[idx]) {
            g.piece[idx] = pieceCount++;
            cellVolume.push_back(double(planes[0][i + 1] - planes[0][i]) *
                                 (planes[1][j + 1] - planes[1][j]) *
                                 (planes[2][k + 1] - planes[2][k]));
            expected += cellVolume.back();
          }
        }
    const int quadSize = 1 + int(rng() % 3);
    const Pieces pieces = quad(g, pieceCount, quadSize);
    double total = 0;
    for (int p = 0; p < pieceCount; ++p) {
      EXPECT_NEAR(pieces.pieces[p].volume, cellVolume[p], 1e-9);
      total += pieces.pieces[p].volume;
    }
    EXPECT_NEAR(total, expected, 1e-9);
    expectConsistent(pieces, quadSize);
    // Global vertices are distinct lattice points, sorted by (z, y, x).
    for (std::size_t i = 1; i < pieces.latticePoints.size(); ++i) {
      const auto& a = pieces.latticePoints[i - 1];
      const auto& b = pieces.latticePoints[i];
      EXPECT_TRUE(std::make_tuple(a.z(), a.y(), a.x()) < std::make_tuple(b.z(), b.y(), b.x()));
    }
  }
}

}  // namespace
