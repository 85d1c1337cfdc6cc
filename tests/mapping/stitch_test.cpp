// Seams the exact interfaces miss are closed by one shared patch per loop (stitch.h).
#include "stitch.h"

#include <gtest/gtest.h>
#include <polyfab/mapping/checks.h>

#include "hand_pieces.h"

namespace {

using polyfab::mapping::FaceTag;
using polyfab::mapping::PieceMesh;
using polyfab::mapping::Pieces;

// The boxes' faces are on these planes (the shared face on x = 1).
const std::array<std::vector<double>, 3> kPlanes{{{0, 1, 2}, {0, 1}, {0, 1}}};

void addQuad(PieceMesh& m, int a, int b, int c, int d, FaceTag tag) {
  for (const auto& t : {std::array<int, 3>{a, b, c}, std::array<int, 3>{a, c, d}}) {
    m.triangles.push_back(t);
    m.triangleTags.push_back(tag);
    m.triangleNeighbours.push_back(-1);
    m.triangleSources.push_back(tag == FaceTag::Skin ? 0 : -1);
  }
}

// The integer points of [0, nx] x [0, ny] x [0, nz], z fastest, then y, then x, in both spaces.
void addGrid(Pieces& p, int nx, int ny, int nz) {
  for (int x = 0; x <= nx; ++x)
    for (int y = 0; y <= ny; ++y)
      for (int z = 0; z <= nz; ++z) {
        p.points.emplace_back(x, y, z);
        p.exactLatticePoints.emplace_back(x, y, z);
        p.onSkin.push_back(1);
      }
}

// Two unit boxes [0,1] and [1,2] in x sharing the face x = 1, outward; the shared face is one
// quad in each, except that @a gap leaves one of its two triangles out of both.
Pieces twoBoxes(bool gap) {
  Pieces p;
  addGrid(p, 2, 1, 1);
  auto id = [](int x, int y, int z) { return 4 * x + 2 * y + z; };
  p.pieces.resize(2);
  for (int b = 0; b < 2; ++b) {
    PieceMesh& m = p.pieces[b];
    m.id = b;
    const int x0 = b, x1 = b + 1;
    addQuad(m, id(x0, 0, 0), id(x0, 0, 1), id(x0, 1, 1), id(x0, 1, 0),
            b == 0 ? FaceTag::Skin : FaceTag::Interface);  // -x
    addQuad(m, id(x1, 0, 0), id(x1, 1, 0), id(x1, 1, 1), id(x1, 0, 1),
            b == 0 ? FaceTag::Interface : FaceTag::Skin);                               // +x
    addQuad(m, id(x0, 0, 0), id(x1, 0, 0), id(x1, 0, 1), id(x0, 0, 1), FaceTag::Skin);  // -y
    addQuad(m, id(x0, 1, 0), id(x0, 1, 1), id(x1, 1, 1), id(x1, 1, 0), FaceTag::Skin);  // +y
    addQuad(m, id(x0, 0, 0), id(x0, 1, 0), id(x1, 1, 0), id(x1, 0, 0), FaceTag::Skin);  // -z
    addQuad(m, id(x0, 0, 1), id(x1, 0, 1), id(x1, 1, 1), id(x0, 1, 1), FaceTag::Skin);  // +z
  }
  if (gap) {
    // The same triangle of the shared face in both: box 0's (a, b, c) is triangle 2, box 1's
    // (a, c, b) triangle 1.
    for (auto [b, t] : {std::pair{0, 2}, std::pair{1, 1}}) {
      PieceMesh& m = p.pieces[b];
      m.triangles.erase(m.triangles.begin() + t);
      m.triangleTags.erase(m.triangleTags.begin() + t);
      m.triangleNeighbours.erase(m.triangleNeighbours.begin() + t);
      m.triangleSources.erase(m.triangleSources.begin() + t);
    }
  }
  return p;
}

double volume(const Pieces& p, const PieceMesh& m) { return polyfab::test::pieceVolume(p, m); }

TEST(Stitch, ClosesTheMatchingOpenLoopOfTwoPieces) {
  Pieces p = twoBoxes(true);
  for (const auto& check : polyfab::mapping::checkPieces(p)) EXPECT_FALSE(check.isBall());
  EXPECT_EQ(polyfab::mapping::detail::stitchSeams(kPlanes, p), 1u);
  for (PieceMesh& m : p.pieces) m.volume = volume(p, m);  // as pieceStatistics() does
  for (const auto& check : polyfab::mapping::checkPieces(p))
    EXPECT_TRUE(check.isBall()) << check.describe();
  // One new vertex, at the loop's mean; the patch is shared, so the volumes still add up to
  // the two boxes' exactly.
  ASSERT_EQ(p.points.size(), 13u);
  EXPECT_EQ(p.onSkin.back(), 0);
  EXPECT_DOUBLE_EQ(volume(p, p.pieces[0]) + volume(p, p.pieces[1]), 2.0);
  EXPECT_EQ(p.pieces[0].triangles.size(), 11u + 3u);
  for (std::size_t t = 11; t < 14; ++t) {
    EXPECT_EQ(p.pieces[0].triangleTags[t], FaceTag::Interface);
    EXPECT_EQ(p.pieces[0].triangleNeighbours[t], 1);
  }
}

TEST(Stitch, LeavesClosedPiecesAndUnmatchedHolesAlone) {
  Pieces closed = twoBoxes(false);
  EXPECT_EQ(polyfab::mapping::detail::stitchSeams(kPlanes, closed), 0u);
  EXPECT_EQ(closed.points.size(), 12u);
  // A hole in one piece only has no partner loop: it stays open for the checks to see.
  Pieces one = twoBoxes(false);
  PieceMesh& m = one.pieces[0];
  m.triangles.erase(m.triangles.begin() + 6);
  m.triangleTags.erase(m.triangleTags.begin() + 6);
  m.triangleNeighbours.erase(m.triangleNeighbours.begin() + 6);
  m.triangleSources.erase(m.triangleSources.begin() + 6);
  EXPECT_EQ(polyfab::mapping::detail::stitchSeams(kPlanes, one), 0u);
  EXPECT_FALSE(polyfab::mapping::checkPieces(one)[0].isBall());
}

// The planes of threePieces() (every vertex on one).
const std::array<std::vector<double>, 3> kThreePlanes{{{0, 1, 2}, {0, 1, 2}, {0, 1}}};

// A 2 x 2 x 1 block of unit cells (x, y) split into three pieces around the vertical line
// x = y = 1: A = the cells x = 0, B = (1, 0), C = (1, 1). Each piece gets its outward skin quads;
// the faces between two pieces are left out, except those between B and C with @a keepBC: the
// holes all three pieces leave, meeting along the junction line.
Pieces threePieces(bool keepBC) {
  Pieces p;
  auto id = [](int x, int y, int z) { return 6 * x + 2 * y + z; };
  addGrid(p, 2, 2, 1);
  const auto pieceOf = [](int x, int y) {
    if (x < 0 || y < 0 || x > 1 || y > 1) return -1;
    return x == 0 ? 0 : 1 + y;
  };
  p.pieces.resize(3);
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y) {
      const int own = pieceOf(x, y);
      PieceMesh& m = p.pieces[own];
      m.id = own;
      const int x0 = x, x1 = x + 1, y0 = y, y1 = y + 1;
      const std::array<int, 4> quads[6] = {
          {id(x0, y0, 0), id(x0, y0, 1), id(x0, y1, 1), id(x0, y1, 0)},   // -x
          {id(x1, y0, 0), id(x1, y1, 0), id(x1, y1, 1), id(x1, y0, 1)},   // +x
          {id(x0, y0, 0), id(x1, y0, 0), id(x1, y0, 1), id(x0, y0, 1)},   // -y
          {id(x0, y1, 0), id(x0, y1, 1), id(x1, y1, 1), id(x1, y1, 0)},   // +y
          {id(x0, y0, 0), id(x0, y1, 0), id(x1, y1, 0), id(x1, y0, 0)},   // -z
          {id(x0, y0, 1), id(x1, y0, 1), id(x1, y1, 1), id(x0, y1, 1)}};  // +z
      const int beside[6] = {
          pieceOf(x - 1, y), pieceOf(x + 1, y), pieceOf(x, y - 1), pieceOf(x, y + 1), -1, -1};
      for (int f = 0; f < 6; ++f) {
        const int other = beside[f];
        if (other == own) continue;
        const bool bc = (own == 1 && other == 2) || (own == 2 && other == 1);
        if (other >= 0 && !(keepBC && bc)) continue;  // an interface left out: a hole
        const auto& q = quads[f];
        addQuad(m, q[0], q[1], q[2], q[3], other < 0 ? FaceTag::Skin : FaceTag::Interface);
      }
    }
  return p;
}

// Three pieces' holes meeting along a junction: one shared fan per pair, each closed by the
// chord along the junction line, closes all three exactly (the fans are the missing faces).
TEST(Stitch, ClosesAHoleOfThreePiecesAlongTheirJunction) {
  for (bool keepBC : {false, true}) {
    Pieces p = threePieces(keepBC);
    for (const auto& check : polyfab::mapping::checkPieces(p)) EXPECT_FALSE(check.isBall());
    EXPECT_EQ(polyfab::mapping::detail::stitchSeams(kThreePlanes, p), 1u) << keepBC;
    for (PieceMesh& m : p.pieces) m.volume = volume(p, m);
    for (const auto& check : polyfab::mapping::checkPieces(p))
      EXPECT_TRUE(check.isBall()) << keepBC << ": " << check.describe();
    EXPECT_DOUBLE_EQ(volume(p, p.pieces[0]), 2.0);
    EXPECT_DOUBLE_EQ(volume(p, p.pieces[1]), 1.0);
    EXPECT_DOUBLE_EQ(volume(p, p.pieces[2]), 1.0);
    // A-B and A-C fans, and a B-C fan unless B and C kept their faces.
    EXPECT_EQ(p.points.size(), 18u + (keepBC ? 2u : 3u)) << keepBC;
  }
}

// A hole with an edge that no other piece has open the other way (missing skin) is left open,
// and so are the holes joined to it.
TEST(Stitch, LeavesAJunctionWithAnUnmatchedEdgeAlone) {
  Pieces p = threePieces(false);
  PieceMesh& a = p.pieces[0];  // drop a skin triangle beside the junction: its top at x = 1
  for (std::size_t t = 0; t < a.triangles.size(); ++t) {
    const auto& f = a.triangles[t];
    if (p.points[f[0]].z() == 1 && p.points[f[1]].z() == 1 && p.points[f[2]].z() == 1) {
      a.triangles.erase(a.triangles.begin() + long(t));
      a.triangleTags.erase(a.triangleTags.begin() + long(t));
      a.triangleNeighbours.erase(a.triangleNeighbours.begin() + long(t));
      a.triangleSources.erase(a.triangleSources.begin() + long(t));
      break;
    }
  }
  EXPECT_EQ(polyfab::mapping::detail::stitchSeams(kThreePlanes, p), 0u);
  EXPECT_EQ(p.points.size(), 18u);
}

}  // namespace
