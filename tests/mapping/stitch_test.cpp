// Seams the exact interfaces miss are closed by one shared patch per loop (stitch.h).
#include "stitch.h"

#include <gtest/gtest.h>
#include <polyfab/mapping/checks.h>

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

// Two unit boxes [0,1] and [1,2] in x sharing the face x = 1, outward; the shared face is one
// quad in each, except that @a gap leaves one of its two triangles out of both.
Pieces twoBoxes(bool gap) {
  Pieces p;
  for (int x = 0; x <= 2; ++x)
    for (int y = 0; y <= 1; ++y)
      for (int z = 0; z <= 1; ++z) {
        p.points.emplace_back(x, y, z);
        p.exactLatticePoints.emplace_back(x, y, z);
        p.onSkin.push_back(1);
      }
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

double volume(const Pieces& p, const PieceMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += p.points[t[0]].dot(p.points[t[1]].cross(p.points[t[2]])) / 6;
  return v;
}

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

}  // namespace
