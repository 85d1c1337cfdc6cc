// Skin fragments with no inside cell at their place get the piece of the fragments around them
// (orphans.h): across edges on no cut plane first, then the nearest inside cell, then across
// any edge, so the skin keeps no hole where a piece can take it.
#include "orphans.h"

#include <gtest/gtest.h>

namespace {

using polyfab::mapping::detail::ClipFragment;
using polyfab::mapping::detail::ClipVertex;

ClipFragment fragment(std::vector<int> polygon) {
  ClipFragment f;
  f.polygon = std::move(polygon);
  return f;
}

TEST(Orphans, TakeTheirNeighboursPieceAcrossAnyEdgeWhenNothingElseHasOne) {
  // A row of unit squares in z = 0 with cut planes x = 1 and x = 2: A (labelled 0) left of
  // x = 1; B between the planes, meeting A only across x = 1; C right of x = 2, meeting B only
  // across x = 2; G, A's other half, across the diagonal (on no plane); D alone, far away.
  std::vector<ClipVertex> vertices;
  for (const auto& p : std::vector<Eigen::Vector3d>{{0, 0, 0},
                                                    {1, 0, 0},
                                                    {1, 1, 0},
                                                    {0, 1, 0},
                                                    {2, 0, 0},
                                                    {2, 1, 0},
                                                    {3, 0, 0},
                                                    {3, 1, 0},
                                                    {5, 5, 0},
                                                    {6, 5, 0},
                                                    {5, 6, 0}}) {
    ClipVertex v;
    v.point = p;
    vertices.push_back(v);
  }
  const std::vector<ClipFragment> frags = {fragment({0, 1, 2}),     // A
                                           fragment({1, 4, 5, 2}),  // B
                                           fragment({4, 6, 7, 5}),  // C
                                           fragment({8, 9, 10}),    // D
                                           fragment({0, 2, 3})};    // G
  const std::array<std::vector<double>, 3> planes = {{{1, 2}, {}, {}}};
  std::vector<int> piece = {0, -1, -1, -1, -1};
  int asked = 0;
  const auto counts = polyfab::mapping::detail::labelOrphans(
      frags, vertices, planes,
      [&](const ClipFragment&) {
        ++asked;
        return -1;  // no inside cell anywhere near
      },
      piece);
  EXPECT_EQ(piece, (std::vector<int>{0, 0, 0, -1, 0}));
  EXPECT_EQ(counts.orphans, 4u);
  EXPECT_EQ(counts.dropped, 1u);  // D: no neighbour at all
  EXPECT_EQ(asked, 3);            // B, C and D asked for a nearest cell; G was reached first

  // A nearest inside cell still comes before a neighbour across a cut plane.
  piece = {0, -1, -1, -1, -1};
  polyfab::mapping::detail::labelOrphans(
      frags, vertices, planes,
      [&](const ClipFragment& f) { return f.polygon.size() == 4 ? 7 : -1; }, piece);
  EXPECT_EQ(piece, (std::vector<int>{0, 7, 7, -1, 0}));
}

}  // namespace
