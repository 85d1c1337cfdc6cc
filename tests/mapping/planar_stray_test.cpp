// Stray parts of bare-model pieces: a part apart from its piece's largest joins the neighbour it
// shares the most interface with, the common interface goes from both, every piece stays closed.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "planar_stray.h"

namespace {

using namespace polyfab::mapping;

// Corners of the axis box [x0, x1] x [0, 1] x [0, 1], appended to @a points; returns the first.
int addBox(std::vector<Eigen::Vector3d>& points, double x0, double x1) {
  const int first = int(points.size());
  for (int k = 0; k < 8; ++k)
    points.emplace_back(k & 1 ? x1 : x0, k & 2 ? 1.0 : 0.0, k & 4 ? 1.0 : 0.0);
  return first;
}

// The box's six faces, outward, as two triangles each; @a neighbourOf gives per face
// (-x, +x, -y, +y, -z, +z) the piece across it or -1 (skin, source = face index).
void addFaces(PlanarPiece& piece, int v, const std::array<int, 6>& neighbourOf) {
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int f = 0; f < 6; ++f) {
    const int* q = quads[f];
    for (const std::array<int, 3>& t : {std::array<int, 3>{q[0], q[1], q[2]},
                                        std::array<int, 3>{q[0], q[2], q[3]}}) {
      piece.triangles.push_back({v + t[0], v + t[1], v + t[2]});
      piece.neighbour.push_back(neighbourOf[f]);
      piece.source.push_back(neighbourOf[f] < 0 ? f : -1);
      piece.region.push_back(piece.id);
    }
  }
}

// Every undirected edge used exactly once in each direction.
bool closedOriented(const PlanarPiece& piece) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : piece.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : directed)
    if (n != 1 || directed.count({e.second, e.first}) != 1) return false;
  return true;
}

double volume(const PlanarPieces& p, const PlanarPiece& piece) {
  double v = 0;
  for (const auto& t : piece.triangles)
    v += p.points[t[0]].dot(p.points[t[1]].cross(p.points[t[2]]));
  return v / 6;
}

// Piece 0: box A = [0,1] (all skin) and, apart from it, box B = [2,3] whose +x face is the
// interface to piece 1 = box C = [3,4]. B must join C; A stays.
PlanarPieces strayBox() {
  PlanarPieces p;
  p.pieces.resize(2);
  p.pieces[0].id = 0, p.pieces[1].id = 1;
  const int a = addBox(p.points, 0, 1), b = addBox(p.points, 2, 3);
  // C shares B's +x corners (1, 3, 5, 7 of B): its -x corners are those.
  const int c = addBox(p.points, 3, 4);
  addFaces(p.pieces[0], a, {-1, -1, -1, -1, -1, -1});
  addFaces(p.pieces[0], b, {-1, 1, -1, -1, -1, -1});
  PlanarPiece& right = p.pieces[1];
  addFaces(right, c, {0, -1, -1, -1, -1, -1});
  // Weld C's -x corners onto B's +x corners, so the interface triangles coincide.
  for (auto& t : right.triangles)
    for (int& v : t)
      if (v >= c && ((v - c) & 1) == 0) v = b + (v - c) + 1;
  return p;
}

TEST(PlanarStray, APartApartFromItsPieceJoinsTheNeighbourItTouches) {
  PlanarPieces p = strayBox();
  const double before = volume(p, p.pieces[0]) + volume(p, p.pieces[1]);
  ASSERT_DOUBLE_EQ(before, 3.0);
  const detail::StrayReport report = detail::joinStrayParts(p);
  EXPECT_EQ(report.joined, 1u);
  EXPECT_EQ(report.isolated, 0u);
  // A alone; B and C one box [2,4] with its common face gone from both sides.
  EXPECT_EQ(p.pieces[0].triangles.size(), 12u);
  EXPECT_EQ(p.pieces[1].triangles.size(), 20u);
  for (const auto& piece : p.pieces) {
    EXPECT_TRUE(closedOriented(piece)) << "piece " << piece.id;
    for (int n : piece.neighbour) EXPECT_EQ(n, -1) << "an interface is left over";
    // Skin triangles first.
    EXPECT_TRUE(std::is_partitioned(piece.source.begin(), piece.source.end(),
                                    [](int s) { return s >= 0; }));
  }
  EXPECT_DOUBLE_EQ(volume(p, p.pieces[0]), 1.0);
  EXPECT_DOUBLE_EQ(volume(p, p.pieces[1]), 2.0);
  // B's ten skin triangles keep their region (piece 0) in piece 1.
  int fromZero = 0;
  for (int r : p.pieces[1].region) fromZero += r == 0;
  EXPECT_EQ(fromZero, 10);
}

TEST(PlanarStray, APartTouchingNoOtherPieceStays) {
  PlanarPieces p = strayBox();
  // Make B all skin and C an island of its own: nothing to join.
  for (auto& n : p.pieces[0].neighbour) n = -1;
  for (auto& s : p.pieces[0].source) s = 0;
  p.pieces[1] = {};
  p.pieces[1].id = 1;
  const auto before = p.pieces[0].triangles;
  const detail::StrayReport report = detail::joinStrayParts(p);
  EXPECT_EQ(report.joined, 0u);
  EXPECT_EQ(report.isolated, 1u);
  EXPECT_EQ(p.pieces[0].triangles, before);
}

TEST(PlanarStray, ThreeWayRetargetsTheOtherNeighbour) {
  // Piece 0: A and B; piece 1: C right of B; piece 2: box D = [2,3] x [1,2] x [0,1] above B.
  PlanarPieces p = strayBox();
  p.pieces.resize(3);
  p.pieces[2].id = 2;
  const int d = int(p.points.size());
  for (int k = 0; k < 8; ++k)
    p.points.emplace_back(k & 1 ? 3.0 : 2.0, k & 2 ? 2.0 : 1.0, k & 4 ? 1.0 : 0.0);
  // B's +y face becomes the interface to piece 2; D's -y face welded onto it.
  const int b = 8;
  PlanarPiece& zero = p.pieces[0];
  for (std::size_t t = 12; t < 24; ++t)
    if ((t - 12) / 2 == 3) zero.neighbour[t] = 2, zero.source[t] = -1;
  addFaces(p.pieces[2], d, {-1, -1, 0, -1, -1, -1});
  for (auto& t : p.pieces[2].triangles)
    for (int& v : t)
      if (((v - d) & 2) == 0) v = b + (v - d) + 2;
  // B touches C and D with equal area: the tie goes to the lower piece, C; D's side retargets.
  const detail::StrayReport report = detail::joinStrayParts(p);
  EXPECT_EQ(report.joined, 1u);
  for (const auto& piece : p.pieces) EXPECT_TRUE(closedOriented(piece)) << "piece " << piece.id;
  int dToC = 0, cToD = 0;
  for (int n : p.pieces[2].neighbour) {
    EXPECT_NE(n, 0) << "piece 2 still faces the moved part's old piece";
    dToC += n == 1;
  }
  for (int n : p.pieces[1].neighbour) cToD += n == 2;
  EXPECT_EQ(dToC, 2);
  EXPECT_EQ(cToD, 2);
}

}  // namespace
