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
using polyfab::mapping::PieceMesh;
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

// Per axis minCount + [0, counts) planes from around 0 (within spread), gaps 1..maxGap.
std::array<std::vector<int>, 3> randomPlanes(std::mt19937& rng, int spread, int minCount,
                                             int counts, int maxGap) {
  std::array<std::vector<int>, 3> planes;
  for (int a = 0; a < 3; ++a) {
    int x = int(rng() % unsigned(spread)) - spread / 2;
    const int count = minCount + int(rng() % unsigned(counts));
    for (int i = 0; i < count; ++i) {
      planes[a].push_back(x);
      x += 1 + int(rng() % unsigned(maxGap));
    }
  }
  return planes;
}

// The brute-force twin of buildBoundaryQuads: every quad corner as a key, sort + unique for the
// vertex ids, binary search per corner (the original implementation).
void referenceQuads(const CellGrid& grid, int quadSize, Pieces& pieces) {
  using Key = std::uint64_t;
  std::array<std::vector<int>, 3> samples, planeSample;
  for (int a = 0; a < 3; ++a) {
    samples[a] = sampleCoordinates(grid.planes[a], quadSize);
    for (int c : grid.planes[a])
      planeSample[a].push_back(
          int(std::lower_bound(samples[a].begin(), samples[a].end(), c) - samples[a].begin()));
  }
  const Key nx = samples[0].size(), ny = samples[1].size();
  auto key = [&](const std::array<int, 3>& s) { return Key(s[0]) + nx * (Key(s[1]) + ny * s[2]); };
  std::vector<std::vector<std::array<Key, 4>>> raw(pieces.pieces.size());
  auto cellAt = [&](int a, int along, int cu, int cv, int& piece, bool& inside) {
    piece = -1;
    inside = false;
    if (along < 0 || along >= grid.dims[a]) return;
    std::array<int, 3> c{};
    c[a] = along;
    c[(a + 1) % 3] = cu;
    c[(a + 2) % 3] = cv;
    piece = grid.piece[grid.index(c[0], c[1], c[2])];
    inside = grid.inside[grid.index(c[0], c[1], c[2])] != 0;
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int p = 0; p <= grid.dims[a]; ++p)
      for (int cv = 0; cv < grid.dims[v]; ++cv)
        for (int cu = 0; cu < grid.dims[u]; ++cu) {
          int lo, hi;
          bool insideLo, insideHi;
          cellAt(a, p - 1, cu, cv, lo, insideLo);
          cellAt(a, p, cu, cv, hi, insideHi);
          if (lo == hi) continue;
          for (int sv = planeSample[v][cv]; sv < planeSample[v][cv + 1]; ++sv)
            for (int su = planeSample[u][cu]; su < planeSample[u][cu + 1]; ++su) {
              std::array<Key, 4> q;
              const int cornerU[4] = {su, su + 1, su + 1, su},
                        cornerV[4] = {sv, sv, sv + 1, sv + 1};
              for (int k = 0; k < 4; ++k) {
                std::array<int, 3> s{};
                s[a] = planeSample[a][p];
                s[u] = cornerU[k];
                s[v] = cornerV[k];
                q[k] = key(s);
              }
              if (lo >= 0) {
                raw[lo].push_back(q);
                pieces.pieces[lo].tags.push_back(insideHi ? FaceTag::Interface : FaceTag::Skin);
                pieces.pieces[lo].neighbours.push_back(hi);
              }
              if (hi >= 0) {
                raw[hi].push_back({q[0], q[3], q[2], q[1]});
                pieces.pieces[hi].tags.push_back(insideLo ? FaceTag::Interface : FaceTag::Skin);
                pieces.pieces[hi].neighbours.push_back(lo);
              }
            }
        }
  }
  std::vector<Key> keys;
  for (const auto& r : raw)
    for (const auto& q : r) keys.insert(keys.end(), q.begin(), q.end());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  for (Key k : keys)
    pieces.latticePoints.emplace_back(samples[0][k % nx], samples[1][(k / nx) % ny],
                                      samples[2][k / nx / ny]);
  pieces.onSkin.assign(keys.size(), 0);
  for (std::size_t p = 0; p < raw.size(); ++p) {
    PieceMesh& piece = pieces.pieces[p];
    for (std::size_t f = 0; f < raw[p].size(); ++f) {
      std::array<int, 4> q;
      for (int k = 0; k < 4; ++k)
        q[k] = int(std::lower_bound(keys.begin(), keys.end(), raw[p][f][k]) - keys.begin());
      piece.quads.push_back(q);
      if (piece.tags[f] == FaceTag::Skin)
        for (int v : q) pieces.onSkin[v] = 1;
    }
  }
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
    const auto planes = randomPlanes(rng, 3, 2, 4, 4);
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
    // The same quads, tags, neighbours and vertex numbering as the brute-force twin.
    Pieces twin;
    twin.pieces.resize(pieceCount);
    referenceQuads(g, quadSize, twin);
    EXPECT_EQ(pieces.latticePoints, twin.latticePoints);
    EXPECT_EQ(pieces.onSkin, twin.onSkin);
    for (int p = 0; p < pieceCount; ++p) {
      EXPECT_EQ(pieces.pieces[p].quads, twin.pieces[p].quads);
      EXPECT_EQ(pieces.pieces[p].tags, twin.pieces[p].tags);
      EXPECT_EQ(pieces.pieces[p].neighbours, twin.pieces[p].neighbours);
    }
    // Global vertices are distinct lattice points, sorted by (z, y, x).
    for (std::size_t i = 1; i < pieces.latticePoints.size(); ++i) {
      const auto& a = pieces.latticePoints[i - 1];
      const auto& b = pieces.latticePoints[i];
      EXPECT_TRUE(std::make_tuple(a.z(), a.y(), a.x()) < std::make_tuple(b.z(), b.y(), b.x()));
    }
  }
}

TEST(Quadding, MatchesTheBruteForceTwinOnRandomGrids) {
  // Pieces of several (not necessarily adjacent) cells, inside cells in no piece, negative and
  // uneven planes, quad sizes that do and do not divide the cells.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const auto planes = randomPlanes(rng, 7, 1, 6, 6);
    CellGrid g = makeGrid(planes);
    const int pieceCount = 1 + int(rng() % 5);
    for (std::size_t c = 0; c < g.piece.size(); ++c) {
      g.inside[c] = rng() % 4 != 0;
      if (g.inside[c] && rng() % 5 != 0) g.piece[c] = int(rng() % pieceCount);
    }
    const int quadSize = 1 + int(rng() % 5);
    Pieces fast, twin;
    fast.pieces.resize(pieceCount);
    twin.pieces.resize(pieceCount);
    buildBoundaryQuads(g, quadSize, fast);
    referenceQuads(g, quadSize, twin);
    ASSERT_EQ(fast.latticePoints, twin.latticePoints) << "trial " << trial;
    ASSERT_EQ(fast.onSkin, twin.onSkin) << "trial " << trial;
    for (int p = 0; p < pieceCount; ++p) {
      ASSERT_EQ(fast.pieces[p].quads, twin.pieces[p].quads) << "trial " << trial;
      ASSERT_EQ(fast.pieces[p].tags, twin.pieces[p].tags) << "trial " << trial;
      ASSERT_EQ(fast.pieces[p].neighbours, twin.pieces[p].neighbours) << "trial " << trial;
    }
  }
}

}  // namespace
