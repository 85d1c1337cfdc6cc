#include <gtest/gtest.h>
#include <polyfab/io/error.h>
#include <polyfab/mapping/checks.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

namespace {

using polyfab::mapping::checkPiece;
using polyfab::mapping::FaceTag;
using polyfab::mapping::Pieces;

// A unit cube as one piece of 6 outward quads; vertex (x,y,z) = x + 2y + 4z, shifted by `base`.
void addCube(Pieces& pieces, const Eigen::Vector3d& at) {
  const int base = int(pieces.points.size());
  for (int v = 0; v < 8; ++v)
    pieces.points.push_back(at + Eigen::Vector3d(v & 1, (v >> 1) & 1, (v >> 2) & 1));
  const std::array<int, 4> faces[6] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  if (pieces.pieces.empty()) pieces.pieces.emplace_back();
  auto& piece = pieces.pieces.back();
  for (auto f : faces) {
    for (int& v : f) v += base;
    piece.quads.push_back(f);
    piece.tags.push_back(FaceTag::Skin);
    piece.neighbours.push_back(-1);
  }
  piece.volume += 1;
}

TEST(CheckPiece, ACubeIsABall) {
  Pieces pieces;
  addCube(pieces, Eigen::Vector3d::Zero());
  const auto c = checkPiece(pieces, 0);
  EXPECT_TRUE(c.isBall()) << c.describe();
  EXPECT_EQ(c.vertices, 8u);
  EXPECT_EQ(c.edges, 12u);
  EXPECT_EQ(c.faces, 6u);
  EXPECT_EQ(c.describe(), "ok");
  EXPECT_TRUE(c.defectVertices.empty());
}

TEST(CheckPiece, FindsHolesFlipsAndPinches) {
  Pieces open;
  addCube(open, Eigen::Vector3d::Zero());
  open.pieces[0].quads.pop_back();
  auto c = checkPiece(open, 0);
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.boundaryEdges, 4u);
  EXPECT_EQ(c.defectVertices, (std::vector<int>{1, 3, 5, 7}));  // the dropped face x = 1

  Pieces flipped;
  addCube(flipped, Eigen::Vector3d::Zero());
  auto& q = flipped.pieces[0].quads[0];
  q = {q[0], q[3], q[2], q[1]};
  c = checkPiece(flipped, 0);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.oriented);
  EXPECT_EQ(c.misorientedEdges, 4u);
  EXPECT_EQ(c.defectVertices, (std::vector<int>{0, 1, 2, 3}));

  // Two cubes touching at one corner, merged into one vertex: closed but pinched.
  Pieces pinched;
  addCube(pinched, Eigen::Vector3d::Zero());
  addCube(pinched, Eigen::Vector3d(1, 1, 1));
  for (auto& quad : pinched.pieces[0].quads)
    for (int& v : quad)
      if (v == 8) v = 7;
  c = checkPiece(pinched, 0);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.manifold);
  EXPECT_EQ(c.nonManifoldVertices, 1u);
  EXPECT_EQ(c.defectVertices, std::vector<int>{7});
  EXPECT_EQ(c.euler, 3);

  Pieces inward;
  addCube(inward, Eigen::Vector3d::Zero());
  inward.pieces[0].volume = -1;
  EXPECT_FALSE(checkPiece(inward, 0).outward);
  EXPECT_THROW(checkPiece(inward, 1), polyfab::InputError);
}

// Brute-force twin of checkPiece's counts: edges from a map of every face side, a vertex's
// corners joined by a search over the faces around it.
polyfab::mapping::PieceCheck referenceCheck(const polyfab::mapping::PieceMesh& piece) {
  std::vector<std::vector<int>> faces;
  for (const auto& q : piece.quads) faces.emplace_back(q.begin(), q.end());
  for (const auto& t : piece.triangles) faces.emplace_back(t.begin(), t.end());
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> sides;  // -> (face, from)
  std::set<int> vertices;
  for (int f = 0; f < int(faces.size()); ++f)
    for (std::size_t k = 0; k < faces[f].size(); ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % faces[f].size()];
      sides[std::minmax(a, b)].push_back({f, a});
      vertices.insert(a);
    }
  polyfab::mapping::PieceCheck c;
  c.vertices = vertices.size();
  c.edges = sides.size();
  std::set<int> defects;
  for (const auto& [edge, uses] : sides) {
    c.boundaryEdges += uses.size() == 1;
    c.nonManifoldEdges += uses.size() > 2;
    c.misorientedEdges += uses.size() == 2 && uses[0].second == uses[1].second;
    if (uses.size() != 2 || uses[0].second == uses[1].second)
      defects.insert({edge.first, edge.second});
  }
  for (int v : vertices) {
    // Corners of v: (face, position); two are joined when their faces share a manifold edge
    // at v (the side into or out of v in each).
    std::vector<std::pair<int, int>> mine;
    for (int f = 0; f < int(faces.size()); ++f)
      for (int k = 0; k < int(faces[f].size()); ++k)
        if (faces[f][k] == v) mine.push_back({f, k});
    auto neighbours = [&](std::pair<int, int> corner) {
      const auto& face = faces[corner.first];
      const int n = int(face.size());
      return std::array<int, 2>{face[(corner.second + 1) % n], face[(corner.second + n - 1) % n]};
    };
    std::vector<int> seen(mine.size(), 0), stack{0};
    seen[0] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (int w : neighbours(mine[i])) {
        const auto& uses = sides[std::minmax(v, w)];
        if (uses.size() != 2) continue;
        for (std::size_t j = 0; j < mine.size(); ++j)
          if (!seen[j] && (mine[j].first == uses[0].first || mine[j].first == uses[1].first) &&
              mine[j].first != mine[i].first) {
            const auto nj = neighbours(mine[j]);
            if (nj[0] == w || nj[1] == w) seen[j] = 1, stack.push_back(int(j));
          }
      }
    }
    c.nonManifoldVertices += std::count(seen.begin(), seen.end(), 0) > 0;
    if (std::count(seen.begin(), seen.end(), 0) > 0) defects.insert(v);
  }
  c.defectVertices.assign(defects.begin(), defects.end());
  c.euler = int(c.vertices) - int(c.edges) + int(faces.size());
  return c;
}

// Random damage to a few cubes' surfaces (faces dropped, doubled, flipped, split into
// triangles; vertices glued), ids offset into a larger numbering.
TEST(CheckPiece, AgreesWithABruteForceTwinOnDamagedMeshes) {
  std::mt19937 rng(11);
  std::array<int, 4> seen{};  // rounds with pinches, misoriented, open, non-manifold edges
  for (int round = 0; round < 300; ++round) {
    Pieces pieces;
    pieces.points.resize(std::size_t(rng() % 50));
    const int cubes = 1 + int(rng() % 3);
    for (int k = 0; k < cubes; ++k) addCube(pieces, Eigen::Vector3d(k, 0, 0));
    auto& piece = pieces.pieces[0];
    std::vector<std::array<int, 4>> quads;
    for (auto q : piece.quads) {
      switch (rng() % 12) {
        case 0:
          break;  // dropped
        case 1:
          quads.push_back(q), quads.push_back(q);
          break;
        case 2:
          quads.push_back({q[0], q[3], q[2], q[1]});
          break;
        case 3:
        case 4:
          piece.triangles.push_back({q[0], q[1], q[2]});
          piece.triangles.push_back({q[0], q[2], q[3]});
          break;
        default:
          quads.push_back(q);
      }
    }
    piece.quads = quads;
    const int glue = int(rng() % 3), n = int(pieces.points.size());
    for (int g = 0; g < glue; ++g) {
      const int from = int(rng() % n), to = int(rng() % n);
      for (auto& q : piece.quads)
        for (int& v : q) v = v == from ? to : v;
      for (auto& t : piece.triangles)
        for (int& v : t) v = v == from ? to : v;
    }
    // Faces that gluing made degenerate (a vertex twice) are dropped: the twin's corner
    // search assumes distinct corners per face.
    auto distinct = [](const auto& f) {
      return std::set<int>(f.begin(), f.end()).size() == f.size();
    };
    piece.quads.erase(std::remove_if(piece.quads.begin(), piece.quads.end(),
                                     [&](const auto& f) { return !distinct(f); }),
                      piece.quads.end());
    piece.triangles.erase(std::remove_if(piece.triangles.begin(), piece.triangles.end(),
                                         [&](const auto& f) { return !distinct(f); }),
                          piece.triangles.end());
    piece.volume = 1;
    const auto fast = checkPiece(pieces, 0), slow = referenceCheck(piece);
    SCOPED_TRACE("round " + std::to_string(round));
    EXPECT_EQ(fast.vertices, slow.vertices);
    EXPECT_EQ(fast.edges, slow.edges);
    EXPECT_EQ(fast.boundaryEdges, slow.boundaryEdges);
    EXPECT_EQ(fast.nonManifoldEdges, slow.nonManifoldEdges);
    EXPECT_EQ(fast.misorientedEdges, slow.misorientedEdges);
    EXPECT_EQ(fast.nonManifoldVertices, slow.nonManifoldVertices);
    EXPECT_EQ(fast.euler, slow.euler);
    EXPECT_EQ(fast.defectVertices, slow.defectVertices);
    seen[0] += slow.nonManifoldVertices > 0, seen[1] += slow.misorientedEdges > 0;
    seen[2] += slow.boundaryEdges > 0, seen[3] += slow.nonManifoldEdges > 0;
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(seen[k], 10) << "damage kind " << k;
}

}  // namespace
