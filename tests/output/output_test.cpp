#include <gtest/gtest.h>
#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/output/output.h>

#include <Eigen/Dense>
#include <set>

#include "test_common.h"

namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using polyfab::mapping::FaceTag;
using polyfab::mapping::Pieces;
using polyfab::output::OutputFormat;
using polyfab::output::OutputOptions;
using polyfab::output::writePieces;

// Two unit cubes side by side (x in [0,1] and [1,2]) over shared vertices; `mirrored` mirrors
// the model in x (then the quads, outward in the polycube, are inward in the model).
Pieces twoCubes(bool mirrored) {
  Pieces pieces;
  pieces.mirrored = mirrored;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x) {
        pieces.latticePoints.emplace_back(x, y, z);
        pieces.points.emplace_back(mirrored ? -x : x, y, z);
        pieces.onSkin.push_back(1);
      }
  auto id = [](int x, int y, int z) { return x + 3 * (y + 2 * z); };
  for (int p = 0; p < 2; ++p) {
    polyfab::mapping::PieceMesh piece;
    piece.id = p;
    auto v = [&](int c) { return id(p + (c & 1), (c >> 1) & 1, (c >> 2) & 1); };
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
      piece.quads.push_back({v(f[0]), v(f[1]), v(f[2]), v(f[3])});
      const bool cut = (p == 0 && f[0] == 1) || (p == 1 && f[1] == 4 && f[0] == 0 && f[2] == 6);
      piece.tags.push_back(cut ? FaceTag::Interface : FaceTag::Skin);
      piece.neighbours.push_back(cut ? 1 - p : -1);
    }
    piece.bboxMin = Vector3d(mirrored ? -(p + 1) : p, 0, 0);
    piece.bboxMax = Vector3d(mirrored ? -p : p + 1, 1, 1);
    piece.volume = 1;
    pieces.pieces.push_back(piece);
  }
  return pieces;
}

double meshVolume(const polyfab::io::Mesh& mesh) {
  std::vector<std::array<int, 3>> tris;
  for (const auto& f : mesh.faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) tris.push_back({f[0], f[k], f[k + 1]});
  return polyfab::io::signedVolume(mesh.points, tris);
}

TEST(WritePieces, WritesEveryFileInEveryFormat) {
  for (OutputFormat format : {OutputFormat::Obj, OutputFormat::Stl, OutputFormat::Ply}) {
    for (bool mirrored : {false, true}) {
      polyfab::test::TempDir dir;
      const fs::path out = dir / "out";
      OutputOptions options;
      options.format = format;
      const auto names = writePieces(out, twoCubes(mirrored), options);
      const std::string ext = polyfab::output::toString(format);
      const std::set<std::string> got(names.begin(), names.end());
      EXPECT_TRUE(got.count("piece_000." + ext) && got.count("piece_001." + ext));
      EXPECT_TRUE(got.count("pieces.obj") && got.count("exploded.obj"));
      for (const auto& n : names) EXPECT_TRUE(fs::exists(out / n)) << n;
      if (format == OutputFormat::Stl) {
        // Binary STL (not readable by polyfab): 84 header bytes + 50 per triangle.
        EXPECT_EQ(fs::file_size(out / "piece_001.stl"), 84u + 50u * 12u);
      } else {
        const auto piece = polyfab::io::readMesh(out / ("piece_001." + ext));
        EXPECT_EQ(piece.points.size(), 8u);
        EXPECT_EQ(piece.faces.size(), 6u) << "quads are kept";
        EXPECT_NEAR(meshVolume(piece), 1.0, 1e-12) << "outward in the model, mirrored or not";
      }
      const auto all = polyfab::io::readMesh(out / "pieces.obj");
      EXPECT_EQ(all.points.size(), 12u);
      EXPECT_EQ(all.faces.size(), 12u);
      EXPECT_NE(polyfab::test::readText(out / "pieces.obj").find("g piece_001"), std::string::npos);
      // Exploded: the model centre is x = +-1, the piece centres +-0.5 and +-1.5.
      const auto exploded = polyfab::io::readMesh(out / "exploded.obj");
      ASSERT_EQ(exploded.points.size(), 16u);
      double lo = 1e9, hi = -1e9;
      for (const auto& p : exploded.points) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
      EXPECT_NEAR(hi - lo, 2 + 2 * 0.3 * 0.5, 1e-9);
      EXPECT_NEAR(meshVolume(exploded), 2.0, 1e-9);
    }
  }
}

TEST(WritePieces, NamesAndColours) {
  EXPECT_EQ(polyfab::output::pieceFileName(7, OutputFormat::Stl), "piece_007.stl");
  EXPECT_EQ(polyfab::output::pieceFileName(1234, OutputFormat::Obj), "piece_1234.obj");
  EXPECT_NE(polyfab::output::pieceColor(0), polyfab::output::pieceColor(1));
  EXPECT_EQ(polyfab::output::pieceColor(5), polyfab::output::pieceColor(5));
  EXPECT_EQ(polyfab::output::outputFormatFromString("PLY"), OutputFormat::Ply);
  EXPECT_EQ(polyfab::output::outputFormatFromString("3MF"), OutputFormat::ThreeMf);
  EXPECT_EQ(polyfab::output::pieceFileName(3, OutputFormat::ThreeMf), "piece_003.3mf");
  EXPECT_THROW(polyfab::output::outputFormatFromString("amf"), polyfab::InputError);
}

TEST(WritePieces, AnUnwritableFolderThrowsAndLeavesNothing) {
  polyfab::test::TempDir dir;
  polyfab::test::writeText(dir / "file", "x");
  try {
    writePieces(dir / "file" / "out", twoCubes(false));
    FAIL() << "no IoError";
  } catch (const polyfab::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(writePieces(dir / "file", twoCubes(false)), polyfab::IoError);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) (void)e, ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(WritePieces, AFailureMidwayLeavesNothingNew) {
  polyfab::test::TempDir dir;
  const fs::path out = dir / "out";
  fs::create_directory(out);
  polyfab::test::writeText(out / "old.txt", "keep");
  OutputOptions cancel;
  cancel.progress = [](double, const char* name) { return std::string(name) != "piece_001.obj"; };
  EXPECT_THROW(writePieces(out, twoCubes(false), cancel), polyfab::Cancelled);
  OutputOptions fail;
  fail.progress = [](double, const char* name) -> bool {
    if (std::string(name) == "pieces.obj") throw polyfab::IoError("disk full (simulated)");
    return true;
  };
  EXPECT_THROW(writePieces(out, twoCubes(false), fail), polyfab::IoError);
  EXPECT_THROW(writePieces(dir / "new", twoCubes(false), fail), polyfab::IoError);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(out)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"old.txt"});
  std::vector<std::string> top;
  for (const auto& e : fs::directory_iterator(dir.path()))
    top.push_back(e.path().filename().string());
  EXPECT_EQ(top, std::vector<std::string>{"out"}) << "no staging folder or new folder remains";
}

}  // namespace
