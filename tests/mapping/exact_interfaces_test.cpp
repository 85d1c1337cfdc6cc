// Surface interfaces of exact pieces (exact_interfaces.h) where skin lies in the cut plane.
#include "exact_interfaces.h"

#include <gtest/gtest.h>
#include <polyfab/mapping/checks.h>

#include <map>

#include "hand_pieces.h"

namespace {

using Eigen::Vector3d;
using polyfab::mapping::FaceTag;
using polyfab::mapping::PieceMesh;
using polyfab::mapping::Pieces;

int addPoint(Pieces& p, const Vector3d& q) {
  p.points.push_back(q);
  p.exactLatticePoints.push_back(q);
  p.onSkin.push_back(1);
  return int(p.points.size()) - 1;
}

void addSkin(PieceMesh& m, const std::array<int, 3>& t) {
  m.triangles.push_back(t);
  m.triangleTags.push_back(FaceTag::Skin);
  m.triangleNeighbours.push_back(-1);
  m.triangleSources.push_back(0);
}

double volume(const Pieces& p, const PieceMesh& m) { return polyfab::test::pieceVolume(p, m); }

// Two unit boxes, A = [0, 1] and B = [1, 2] in x, cut apart at x = 1. A has a shallow pyramid dent
// (apex 0.1 deep) whose base is the square P = [0.25, 0.75]^2 of the plane x = 1, thinner than a
// cell (the cells see A up to x = 1); B's skin covers P, facing the dent. Without skin in the
// plane the interface is the whole unit square; here it is the square less P, whose outline the
// dent's base and B's patch give to both pieces: each closes with its own skin over P.
TEST(SurfaceInterfaces, SkinInTheCutPlaneIsNotCoveredByAnInterface) {
  Pieces p;
  std::map<std::array<int, 3>, int> grid;  // integer corners of the boxes
  const auto corner = [&](int x, int y, int z) {
    auto [it, added] = grid.try_emplace({x, y, z}, -1);
    if (added) it->second = addPoint(p, Vector3d(x, y, z));
    return it->second;
  };
  p.pieces.resize(2);
  for (int b = 0; b < 2; ++b) {
    PieceMesh& m = p.pieces[b];
    m.id = b;
    const int x0 = b, x1 = b + 1;
    const auto quad = [&](int a, int c, int d, int e) {
      addSkin(m, {a, c, d});
      addSkin(m, {a, d, e});
    };
    if (b == 0) quad(corner(x0, 0, 0), corner(x0, 0, 1), corner(x0, 1, 1), corner(x0, 1, 0));
    if (b == 1) quad(corner(x1, 0, 0), corner(x1, 1, 0), corner(x1, 1, 1), corner(x1, 0, 1));
    quad(corner(x0, 0, 0), corner(x1, 0, 0), corner(x1, 0, 1), corner(x0, 0, 1));  // -y
    quad(corner(x0, 1, 0), corner(x0, 1, 1), corner(x1, 1, 1), corner(x1, 1, 0));  // +y
    quad(corner(x0, 0, 0), corner(x0, 1, 0), corner(x1, 1, 0), corner(x1, 0, 0));  // -z
    quad(corner(x0, 0, 1), corner(x1, 0, 1), corner(x1, 1, 1), corner(x0, 1, 1));  // +z
  }
  const std::array<int, 4> square{addPoint(p, {1, 0.25, 0.25}), addPoint(p, {1, 0.75, 0.25}),
                                  addPoint(p, {1, 0.75, 0.75}), addPoint(p, {1, 0.25, 0.75})};
  const int apex = addPoint(p, {0.9, 0.5, 0.5});
  for (int k = 0; k < 4; ++k) addSkin(p.pieces[0], {square[k], square[(k + 1) % 4], apex});
  addSkin(p.pieces[1], {square[0], square[2], square[1]});  // facing -x, into the dent
  addSkin(p.pieces[1], {square[0], square[3], square[2]});
  const std::size_t skin[2] = {p.pieces[0].triangles.size(), p.pieces[1].triangles.size()};

  const polyfab::mapping::detail::PieceAt pieceAt = [](const Vector3d& q) {
    if (q.y() < 0 || q.y() > 1 || q.z() < 0 || q.z() > 1 || q.x() < 0 || q.x() > 2) return -1;
    return q.x() < 1 ? 0 : 1;
  };
  polyfab::mapping::detail::addSurfaceInterfaces({{{1}, {}, {}}}, pieceAt, {}, p);

  for (auto& m : p.pieces) m.volume = volume(p, m);  // what the checks read for the orientation
  const auto checks = polyfab::mapping::checkPieces(p);
  for (std::size_t b = 0; b < 2; ++b) {
    EXPECT_TRUE(checks[b].isBall()) << "piece " << b << ": " << checks[b].describe();
    EXPECT_GT(p.pieces[b].triangles.size(), skin[b]) << "no interface";
    for (std::size_t f = skin[b]; f < p.pieces[b].triangles.size(); ++f) {
      Vector3d c = Vector3d::Zero();
      for (int v : p.pieces[b].triangles[f]) c += p.exactLatticePoints[v] / 3;
      EXPECT_EQ(c.x(), 1);
      EXPECT_FALSE(c.y() > 0.25 && c.y() < 0.75 && c.z() > 0.25 && c.z() < 0.75)
          << "an interface triangle of piece " << b << " lies on the skin in the plane";
    }
  }
  EXPECT_NEAR(volume(p, p.pieces[0]), 1 - 0.25 * 0.1 / 3, 1e-12);
  EXPECT_NEAR(volume(p, p.pieces[1]), 1, 1e-12);
}

}  // namespace
