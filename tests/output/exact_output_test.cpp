// Exact pieces (triangles) through the writers: every triangle written, same bytes for any
// thread count, mirrored maps flipped; writePieces() (faces filled per piece in parallel, files
// written in parallel, triangles and quads without a heap allocation per face) against its
// brute-force twin: every file rebuilt face by face as polygons and written by io::writeMesh()
// one after another.
#include <gtest/gtest.h>
#include <polyfab/examples/examples.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/mapping/exact.h>
#include <polyfab/output/output.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice.h>
#include <polyfab/vdbcore/snap.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <set>

#include "test_common.h"

namespace {

namespace fs = std::filesystem;
namespace vdb = polyfab::vdbcore;
using Eigen::Vector3d;
using polyfab::mapping::FaceTag;
using polyfab::mapping::PieceMesh;
using polyfab::mapping::Pieces;
using polyfab::output::writePieces;

polyfab::mapping::Pieces mappedL(polyfab::mapping::SkinMode skin) {
  const auto ex = polyfab::examples::makeExample("l", {2});
  const auto pair = vdb::makePair(ex.modelVolume, ex.polycubeVolume);
  vdb::SnapOptions so;
  so.scale = 1;
  const auto polycube = vdb::snapPolycube(pair, so);
  const auto lattice = vdb::rasterize(polycube);
  const auto d = polyfab::sweep::decompose(lattice);
  polyfab::mapping::MappingOptions mo;
  mo.skin = skin;
  return polyfab::mapping::mapSkin(pair, polycube, lattice, d, {}, mo);
}

TEST(ExactOutput, EveryTriangleIsWrittenWithTheSameBytesForAnyThreadCount) {
  const auto pieces = mappedL(polyfab::mapping::SkinMode::Exact);
  ASSERT_GT(pieces.pieces.size(), 1u);
  polyfab::test::TempDir dir;
  for (auto format : {polyfab::output::OutputFormat::Obj, polyfab::output::OutputFormat::Ply}) {
    polyfab::output::OutputOptions o;
    o.format = format;
    writePieces(dir / "many", pieces, o);
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      writePieces(dir / "one", pieces, o);
    }
    for (const auto& piece : pieces.pieces) {
      const std::string name = polyfab::output::pieceFileName(piece.id, format);
      EXPECT_EQ(polyfab::test::readText(dir / "many" / name),
                polyfab::test::readText(dir / "one" / name));
      const auto mesh = polyfab::io::readMesh(dir / "many" / name);
      EXPECT_EQ(mesh.faces.size(), piece.triangles.size());
    }
    for (const char* name : {"pieces.obj", "exploded.obj"})
      EXPECT_EQ(polyfab::test::readText(dir / "many" / name),
                polyfab::test::readText(dir / "one" / name));
    std::filesystem::remove_all(dir / "many");
    std::filesystem::remove_all(dir / "one");
  }
}

// A piece's faces as polygons through @a index, quads then triangles, flipped when mirrored.
template <class Index>
void appendFaces(const PieceMesh& piece, bool mirrored, const Index& index,
                 std::vector<std::vector<int>>& faces) {
  auto add = [&](auto f) {
    std::vector<int> polygon;
    for (int v : f) polygon.push_back(index(v));
    if (mirrored) std::reverse(polygon.begin() + 1, polygon.end());
    faces.push_back(polygon);
  };
  for (const auto& q : piece.quads) add(q);
  for (const auto& t : piece.triangles) add(t);
}

// The files writePieces() writes, one by one (OBJ piece files).
void writeTwin(const fs::path& dir, const Pieces& pieces, double explode) {
  fs::create_directories(dir);
  std::vector<std::vector<int>> ids(pieces.pieces.size());
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    std::set<int> own;
    for (const auto& q : pieces.pieces[p].quads) own.insert(q.begin(), q.end());
    for (const auto& t : pieces.pieces[p].triangles) own.insert(t.begin(), t.end());
    ids[p].assign(own.begin(), own.end());
  }
  auto local = [&](std::size_t p, int v) {
    return int(std::lower_bound(ids[p].begin(), ids[p].end(), v) - ids[p].begin());
  };
  Vector3d lo = Vector3d::Constant(1e300), hi = -lo;
  std::vector<std::vector<int>> all, exploded;
  std::vector<Vector3d> explodedPoints;
  polyfab::io::WriteOptions groups;
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    const PieceMesh& piece = pieces.pieces[p];
    std::vector<Vector3d> points;
    for (int v : ids[p]) points.push_back(pieces.points[v]);
    std::vector<std::vector<int>> faces;
    appendFaces(
        piece, pieces.mirrored, [&](int v) { return local(p, v); }, faces);
    polyfab::io::WriteOptions wo;
    wo.comment = "polyfab piece " + std::to_string(piece.id);
    polyfab::io::writeMesh(
        dir / polyfab::output::pieceFileName(piece.id, polyfab::output::OutputFormat::Obj), points,
        faces, wo);
    appendFaces(
        piece, pieces.mirrored, [](int v) { return v; }, all);
    groups.groupNames.push_back(polyfab::output::pieceName(piece.id));
    groups.groupNames.push_back(polyfab::output::pieceName(piece.id) + "_interface");
    for (const auto* tags : {&piece.tags, &piece.triangleTags})
      for (FaceTag tag : *tags) {
        groups.faceGroups.push_back(int(2 * p) + (tag == FaceTag::Interface));
        groups.faceColors.push_back(polyfab::output::pieceColor(piece.id));
      }
    if (piece.faceCount() > 0) lo = lo.cwiseMin(piece.bboxMin), hi = hi.cwiseMax(piece.bboxMax);
  }
  const Vector3d centre = 0.5 * (lo + hi);
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    const PieceMesh& piece = pieces.pieces[p];
    const Vector3d shift = explode * (0.5 * (piece.bboxMin + piece.bboxMax) - centre);
    const int base = int(explodedPoints.size());
    for (int v : ids[p]) explodedPoints.push_back(pieces.points[v] + shift);
    appendFaces(
        piece, pieces.mirrored, [&](int v) { return base + local(p, v); }, exploded);
  }
  groups.comment = "polyfab pieces";
  polyfab::io::writeMesh(dir / "pieces.obj", pieces.points, all, groups);
  groups.comment = "polyfab exploded view, factor " + std::to_string(explode);
  polyfab::io::writeMesh(dir / "exploded.obj", explodedPoints, exploded, groups);
}

// Every file of writePieces(), with all threads and with one, byte for byte against the twin.
void expectTwinBytes(const Pieces& pieces) {
  polyfab::test::TempDir dir;
  writeTwin(dir / "twin", pieces, 0.3);
  writePieces(dir / "many", pieces);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    writePieces(dir / "one", pieces);
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "twin"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), pieces.pieces.size() + 4)
      << "piece files, pieces.obj / .mtl, exploded.obj / .mtl";
  for (const char* run : {"many", "one"})
    for (const auto& name : names)
      EXPECT_EQ(polyfab::test::readText(dir / run / name),
                polyfab::test::readText(dir / "twin" / name))
          << run << " " << name;
}

TEST(WritePiecesTwin, ExactTrianglesAreTheTwinsBytes) {
  const Pieces pieces = mappedL(polyfab::mapping::SkinMode::Exact);
  ASSERT_GT(pieces.pieces.size(), 1u);
  ASSERT_TRUE(pieces.pieces[0].quads.empty() && !pieces.pieces[0].triangles.empty());
  expectTwinBytes(pieces);
}

TEST(WritePiecesTwin, LatticeQuadsAreTheTwinsBytes) {
  const Pieces pieces = mappedL(polyfab::mapping::SkinMode::Lattice);
  ASSERT_TRUE(pieces.pieces[0].triangles.empty() && !pieces.pieces[0].quads.empty());
  expectTwinBytes(pieces);
}

// Pieces with both quads and triangles (written as polygons), mirrored: every piece's first
// two triangles become one quad of their four corners.
TEST(WritePiecesTwin, MixedMirroredPiecesAreTheTwinsBytes) {
  Pieces pieces = mappedL(polyfab::mapping::SkinMode::Exact);
  pieces.mirrored = true;
  for (PieceMesh& piece : pieces.pieces) {
    ASSERT_GE(piece.triangles.size(), 2u);
    const auto a = piece.triangles[0], b = piece.triangles[1];
    piece.quads.push_back({a[0], a[1], a[2], b[0]});
    piece.tags.push_back(piece.triangleTags[0]);
    piece.neighbours.push_back(piece.triangleNeighbours[0]);
    piece.triangles.erase(piece.triangles.begin(), piece.triangles.begin() + 2);
    piece.triangleTags.erase(piece.triangleTags.begin(), piece.triangleTags.begin() + 2);
  }
  expectTwinBytes(pieces);
}

}  // namespace
