// The readers beyond the error messages of io_test.cpp: tolerant reading and its warnings, STL,
// reading from memory, and the chunked parallel OBJ reader against its one-pass twin.
#include "readers.h"

#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <tbb/global_control.h>

#include <cstdint>
#include <cstring>
#include <random>

#include "test_common.h"

namespace {

namespace fs = std::filesystem;
using polyfab::InputError;
using polyfab::test::TempDir;
using polyfab::test::testData;
using polyfab::test::writeText;
using namespace polyfab::io;

Mesh readText(const std::string& name, const std::string& text) {
  TempDir dir;
  writeText(dir / name, text);
  return readMesh(dir / name);
}

// Exactly one warning, naming @a line of the file and containing @a needle.
void expectOneWarning(const Mesh& mesh, int line, const std::string& needle) {
  ASSERT_EQ(mesh.warnings.size(), 1u);
  const std::string& w = mesh.warnings[0];
  EXPECT_NE(w.find(":" + std::to_string(line) + ": "), std::string::npos) << w;
  EXPECT_NE(w.find(needle), std::string::npos) << w;
}

const std::string kTetVtk =
    "# vtk DataFile Version 3.0\ntet\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";

TEST(TolerantReading, VtkIgnoresTextAfterTheCompleteDatasetNamingTheLine) {
  const Mesh mesh = readText("t.vtk", kTetVtk + "*** An error occurred in MPI_Abort\n*** more\n");
  EXPECT_EQ(mesh.tets.size(), 1u);
  expectOneWarning(mesh, 14, "ignored the text after the complete dataset ('*** An error");
  EXPECT_TRUE(readText("clean.vtk", kTetVtk).warnings.empty());
}

TEST(TolerantReading, VtkStillRefusesUnknownKeywordsBeforeTheDatasetIsComplete) {
  TempDir dir;
  writeText(dir / "t.vtk",
            "# vtk DataFile Version 3.0\ntet\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
            "0 0 0\n1 0 0\n0 1 0\n0 0 1\n*** abort\n");
  try {
    readMesh(dir / "t.vtk");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 10);
    EXPECT_NE(std::string(e.what()).find("unexpected VTK keyword '***'"), std::string::npos);
  }
}

TEST(TolerantReading, MeditIgnoresTextAfterEnd) {
  const Mesh mesh = readText("m.mesh",
                             "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n"
                             "0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\nsolver log 42\n");
  EXPECT_EQ(mesh.tets.size(), 1u);
  expectOneWarning(mesh, 13, "ignored the text after End ('solver log 42')");
}

TEST(TolerantReading, ObjCountsUnknownStatementsAndNamesTheFirst) {
  const Mesh mesh = readText("u.obj",
                             "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nfoo 1 2\ng x\n"
                             "f 1 2 3\nbar\n");
  EXPECT_EQ(mesh.faces.size(), 1u);
  expectOneWarning(mesh, 5, "ignored 2 unknown OBJ statements, the first 'foo'");
  EXPECT_TRUE(
      readText("k.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\ns 1\nf 1 2 3\n").warnings.empty());
}

TEST(TolerantReading, PlyNamesIgnoredElementsAndProperties) {
  const Mesh mesh = readText("p.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nproperty float nx\n"
                             "element face 1\nproperty list uchar int vertex_indices\n"
                             "element edge 1\nproperty int a\nproperty int b\nend_header\n"
                             "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n0 1\n");
  EXPECT_EQ(mesh.faces.size(), 1u);
  expectOneWarning(mesh, 13,
                   "ignored PLY data polyfab does not use: vertex properties nx; "
                   "element edge (1)");
}

TEST(TolerantReading, OffIgnoresTextAfterTheLastFace) {
  const Mesh mesh = readText("o.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\nEOF\n");
  expectOneWarning(mesh, 8, "ignored the text after the last face ('EOF')");
}

TEST(TolerantReading, AbsurdCountsAreRefusedBeforeAllocating) {
  // 10^12 vertices in a few bytes: refused from the header, nothing reserved for them.
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"a.off", "OFF\n1000000000000 1 0\n"},
           {"a.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
            "property float x\nproperty float y\nproperty float z\nend_header\n"},
           {"a.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n1000000000000\n"},
           {"a.vtk",
            "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n"
            "POINTS 1000000000000 float\n"}}) {
    TempDir dir;
    writeText(dir / name, text);
    try {
      readMesh(dir / name);
      ADD_FAILURE() << name << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("absurd count"), std::string::npos) << e.what();
    }
  }
  std::string stl(80, ' ');
  const std::uint32_t count = 4000000000u;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  try {
    readMeshFromMemory(stl, MeshFormat::Stl, "big.stl");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated binary STL"), std::string::npos) << e.what();
  }
}

// --- STL ------------------------------------------------------------------------------------

std::string binaryStl(const std::vector<std::array<Eigen::Vector3f, 3>>& triangles,
                      const std::string& header = "binary") {
  std::string bytes = header;
  bytes.resize(80, '\0');
  const auto count = static_cast<std::uint32_t>(triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    bytes.append(12, '\0');  // normal
    for (const auto& p : t) bytes.append(reinterpret_cast<const char*>(p.data()), 12);
    bytes.append(2, '\0');
  }
  return bytes;
}

const std::vector<std::array<Eigen::Vector3f, 3>> kTetTriangles = {
    {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}},
    {{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}},
    {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}},
    {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}};

TEST(Stl, BinaryIsWeldedInOrderOfFirstUse) {
  const Mesh mesh = readMeshFromMemory(binaryStl(kTetTriangles), MeshFormat::Stl);
  ASSERT_EQ(mesh.points.size(), 4u);
  EXPECT_EQ(mesh.points[1], Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(mesh.points[3], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(mesh.faces,
            (std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {2, 1, 3}}));
  EXPECT_TRUE(mesh.warnings.empty());
}

TEST(Stl, BinaryWhoseHeaderSaysSolidIsStillBinary) {
  const Mesh mesh = readMeshFromMemory(binaryStl(kTetTriangles, "solid exported"), MeshFormat::Stl);
  EXPECT_EQ(mesh.faces.size(), 4u);
}

TEST(Stl, AsciiGivesTheSameMeshAsBinaryAndNegativeZeroWelds) {
  std::string text = "solid tet\n";
  for (const auto& t : kTetTriangles) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& p : t)
      text += "      vertex " + std::to_string(p.x()) + " " + (p.y() == 0 ? "-0" : "1") + " " +
              std::to_string(p.z()) + "\n";
    text += "    endloop\n  endfacet\n";
  }
  text += "endsolid tet\n";
  const Mesh ascii = readMeshFromMemory(text, MeshFormat::Stl);
  const Mesh binary = readMeshFromMemory(binaryStl(kTetTriangles), MeshFormat::Stl);
  EXPECT_EQ(ascii.faces, binary.faces);
  EXPECT_EQ(ascii.points, binary.points);
  const Mesh trailing = readMeshFromMemory(text + "garbage\n", MeshFormat::Stl, "t.stl");
  ASSERT_EQ(trailing.warnings.size(), 1u);
  EXPECT_NE(trailing.warnings[0].find("t.stl:31: ignored the text after endsolid"),
            std::string::npos)
      << trailing.warnings[0];
}

TEST(Stl, BadFilesGiveOneLineErrors) {
  const auto expectError = [](const std::string& bytes, const std::string& needle) {
    try {
      readMeshFromMemory(bytes, MeshFormat::Stl, "x.stl");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  };
  expectError("solid a\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n", "truncated");
  expectError("solid a\nfacet normal 0 0 0\nouter ring\n", "expected 'loop', found 'ring'");
  expectError("solid a\nfacet normal 0 0 0\nouter loop\nvertex 0 nan 0\n", "non-finite");
  expectError("solid a\nendsolid a\n", "no faces");
  std::string binary = binaryStl(kTetTriangles);
  expectError(binary.substr(0, binary.size() - 10), "truncated binary STL");
  const float inf = INFINITY;
  std::memcpy(&binary[84 + 12 + 4], &inf, 4);
  expectError(binary, "non-finite coordinate in triangle 1");
}

// --- memory and files agree --------------------------------------------------------------------

TEST(ReadFromMemory, GivesTheMeshAndErrorsOfTheFile) {
  for (const char* name : {"io/cube_slashes.obj", "io/pyramid.off", "io/tetra_ascii.ply",
                           "io/two_tets.vtk", "io/two_tets_dimension_one_line.mesh"}) {
    const fs::path path = testData(name);
    const Mesh fromFile = readMesh(path);
    const std::string bytes = polyfab::test::readText(path);
    const Mesh fromMemory = readMeshFromMemory(bytes, formatFromPath(path), path.string());
    EXPECT_EQ(fromFile.points, fromMemory.points) << name;
    EXPECT_EQ(fromFile.faces, fromMemory.faces) << name;
    EXPECT_EQ(fromFile.tets, fromMemory.tets) << name;
    EXPECT_EQ(fromFile.hexes, fromMemory.hexes) << name;
  }
}

// --- parallel OBJ vs its one-pass twin ------------------------------------------------------

/// A random OBJ over @a vertices vertices: absolute, relative and forward indices, comments,
/// CRLF lines, slashes, unknown statements; a few MB, so that it spans many chunks.
std::string randomObj(unsigned seed, int vertices) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(-1e3, 1e3);
  std::string text;
  int written = 0;
  while (written < vertices) {
    const int block = std::min(vertices - written, int(rng() % 200) + 1);
    for (int i = 0; i < block; ++i) {
      char line[96];
      std::snprintf(line, sizeof line, "v %.17g %.9g %g%s\n", coordinate(rng), coordinate(rng),
                    coordinate(rng), rng() % 7 == 0 ? "\r" : "");
      text += line;
    }
    written += block;
    if (rng() % 5 == 0) text += "# a comment\nvn 0 0 1\n";
    if (rng() % 50 == 0) text += "weird statement\n";
    for (int f = int(rng() % 300); f > 0; --f) {
      text += "f";
      const int corners = 3 + int(rng() % 3);
      for (int k = 0; k < corners; ++k) {
        const int kind = int(rng() % 10);
        if (kind == 0) {
          text += " -" + std::to_string(1 + rng() % unsigned(written));  // relative
        } else if (kind == 1) {
          text += " " + std::to_string(1 + rng() % unsigned(vertices)) + "/1/1";  // maybe forward
        } else {
          text += " " + std::to_string(1 + rng() % unsigned(written));
        }
      }
      text += "\n";
    }
  }
  return text;
}

void expectSame(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.warnings, b.warnings);
}

TEST(ParallelObj, AgreesWithTheOnePassReaderOnRandomFiles) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const std::string text = randomObj(seed, 60000);
    ASSERT_GT(text.size(), 3u << 20);  // at least a few chunks of 1 MiB
    const Mesh parallel = detail::readObj(text, "r.obj");
    const Mesh sequential = detail::readObjSequential(text, "r.obj");
    expectSame(parallel, sequential);
    EXPECT_GT(parallel.faces.size(), 1000u);
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    expectSame(detail::readObj(text, "r.obj"), sequential);
  }
}

// The same error, at the same line, wherever the bad line is.
TEST(ParallelObj, ErrorsInLateChunksNameTheirLine) {
  const std::string text = randomObj(7, 60000);
  const auto lines = std::count(text.begin(), text.end(), '\n');
  for (const std::string& bad : {std::string("f 1 2 -99999999\n"), std::string("f 1 2 0\n"),
                                 std::string("v 1 2 x\n"), std::string("f 1 2 99999999\n")}) {
    const std::string broken = text + bad + "v 0 0 0\n";
    std::string parallelError, sequentialError;
    try {
      detail::readObj(broken, "b.obj");
    } catch (const InputError& e) {
      parallelError = e.what();
      EXPECT_EQ(e.line(), int(lines) + 1) << e.what();
    }
    try {
      detail::readObjSequential(broken, "b.obj");
    } catch (const InputError& e) {
      sequentialError = e.what();
    }
    EXPECT_FALSE(parallelError.empty()) << bad;
    EXPECT_EQ(parallelError, sequentialError);
  }
}

// Binary STL in blocks against one pass: random soups over few distinct corners (so corners
// repeat within and across the blocks of 32768 triangles, -0 among them), same mesh; the first
// non-finite corner named alike wherever it is.
TEST(ParallelStl, BlocksAgreeWithTheOnePassReader) {
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3f> corners;
  for (int i = 0; i < 40000; ++i) {
    const unsigned z = rng() % 3;
    corners.emplace_back(float(rng() % 50), float(rng() % 50) - 25.0f,
                         z == 0 ? -0.0f : z == 1 ? 0.0f : 0.5f);
  }
  std::vector<std::array<Eigen::Vector3f, 3>> triangles(100000);
  for (auto& t : triangles)
    for (auto& p : t) p = corners[rng() % corners.size()];
  const std::string bytes = binaryStl(triangles);
  const Mesh blocks = detail::readBinaryStl(bytes, "r.stl", triangles.size(), true);
  const Mesh onePass = detail::readBinaryStl(bytes, "r.stl", triangles.size(), false);
  expectSame(blocks, onePass);
  EXPECT_EQ(blocks.faces.size(), triangles.size());
  EXPECT_LT(blocks.points.size(), corners.size());  // welded
  for (const auto& p : blocks.points) EXPECT_FALSE(std::signbit(p.z()));  // -0 welds to +0
  expectSame(readMeshFromMemory(bytes, MeshFormat::Stl, "r.stl"), onePass);
  // The first non-finite corner, in a late block and then also in an earlier one.
  std::string broken = bytes;
  const float nan = NAN;
  const auto poison = [&](std::uint64_t t, int k) {
    std::memcpy(&broken[std::size_t(84 + 50 * t + 12 + 12 * std::uint64_t(k) + 4)], &nan, 4);
  };
  const auto errorOf = [&](bool inBlocks) {
    try {
      detail::readBinaryStl(broken, "b.stl", triangles.size(), inBlocks);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  poison(90001, 2);
  EXPECT_NE(errorOf(true).find("triangle 90002"), std::string::npos) << errorOf(true);
  EXPECT_EQ(errorOf(true), errorOf(false));
  poison(40000, 1);
  EXPECT_NE(errorOf(true).find("triangle 40001"), std::string::npos) << errorOf(true);
  EXPECT_EQ(errorOf(true), errorOf(false));
}

}  // namespace
