#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/io/output_folder.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>

#include "test_common.h"

namespace {

namespace fs = std::filesystem;
using polyfab::InputError;
using polyfab::IoError;
using polyfab::test::readText;
using polyfab::test::TempDir;
using polyfab::test::testData;
using polyfab::test::writeText;
using namespace polyfab::io;

using Faces = std::vector<std::vector<int>>;

fs::path writeFile(const TempDir& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  writeText(path, text);
  return path;
}

/// readMesh(@a path) must throw an InputError at @a line whose message contains @a needle.
void expectInputError(const fs::path& path, int line, const std::string& needle) {
  try {
    readMesh(path);
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "'" << e.what() << "' does not mention '" << needle << "'";
  }
}

/// A text file of @a text written in @a dir as @a name must fail at @a line naming @a needle.
void expectBadFile(const std::string& name, const std::string& text, int line,
                   const std::string& needle) {
  TempDir dir;
  expectInputError(writeFile(dir, name, text), line, needle);
}

std::vector<std::string> filesIn(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

template <class T>
void append(std::string& bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));  // the tests run on little-endian x86
  bytes.append(raw, sizeof(T));
}

template <class T>
T load(const std::string& bytes, std::size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

const std::string kTwoTetsMedit =
    "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n"
    "0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";

// --- formats and missing files ----------------------------------------------------------------

TEST(Io, FormatFromExtensionIgnoresCase) {
  EXPECT_EQ(formatFromPath("a.OBJ"), MeshFormat::Obj);
  EXPECT_EQ(formatFromPath("a.off"), MeshFormat::Off);
  EXPECT_EQ(formatFromPath("dir.x/a.Ply"), MeshFormat::Ply);
  EXPECT_EQ(formatFromPath("a.mesh"), MeshFormat::Medit);
  EXPECT_EQ(formatFromPath("orig.tet.vtk"), MeshFormat::Vtk);
  EXPECT_EQ(formatFromPath("a.stl"), MeshFormat::Stl);
}

TEST(Io, WrongExtensionNamesTheSupportedOnes) {
  try {
    readMesh("model.xyz");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(".xyz"), std::string::npos) << message;
    for (const char* ext : {".obj", ".off", ".ply", ".mesh", ".vtk"})
      EXPECT_NE(message.find(ext), std::string::npos) << message;
  }
  EXPECT_THROW(formatFromPath("noextension"), InputError);
}

TEST(Io, MissingFileIsIoErrorNamingThePath) {
  TempDir dir;
  const fs::path path = dir / "absent.obj";
  try {
    readMesh(path);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(Io, FolderIsIoError) {
  TempDir dir;
  fs::create_directory(dir / "folder.obj");
  EXPECT_THROW(readMesh(dir / "folder.obj"), IoError);
}

// --- readers on handwritten files -------------------------------------------------------------

TEST(Io, ReadsObjWithSlashesRelativeIndicesAndPolygons) {
  const Mesh mesh = readMesh(testData("io/cube_slashes.obj"));
  ASSERT_EQ(mesh.points.size(), 13u);
  EXPECT_EQ(mesh.points[6], Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(mesh.points[10], Eigen::Vector3d(4.5, 1, 0));
  const Faces expected = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},      {1, 2, 6, 5},
                          {2, 6, 7, 3}, {0, 4, 7, 3}, {8, 9, 10, 11, 12}};
  EXPECT_EQ(mesh.faces, expected);
  EXPECT_FALSE(mesh.isVolume());
}

TEST(Io, ReadsObjWithCrlfLineEndings) {
  std::string text = readText(testData("io/cube_slashes.obj")), crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  TempDir dir;
  const Mesh lf = readMesh(testData("io/cube_slashes.obj"));
  const Mesh mesh = readMesh(writeFile(dir, "crlf.obj", crlf));
  EXPECT_EQ(mesh.points, lf.points);
  EXPECT_EQ(mesh.faces, lf.faces);
}

TEST(Io, ReadsObjFacesNamingLaterVertices) {
  TempDir dir;
  const Mesh mesh = readMesh(writeFile(dir, "late.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
  EXPECT_EQ(mesh.faces, (Faces{{0, 1, 2}}));
}

TEST(Io, ReadsOffWithCommentsAndFaceColours) {
  const Mesh mesh = readMesh(testData("io/pyramid.off"));
  ASSERT_EQ(mesh.points.size(), 5u);
  EXPECT_EQ(mesh.points[4], Eigen::Vector3d(0.5, 0.5, 1));
  const Faces expected = {{3, 2, 1, 0}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_EQ(mesh.faces, expected);
}

TEST(Io, ReadsCoffWithVertexColours) {
  TempDir dir;
  const Mesh mesh = readMesh(
      writeFile(dir, "c.off",
                "COFF 3 1 3\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n"));
  EXPECT_EQ(mesh.points[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(mesh.faces, (Faces{{0, 1, 2}}));
}

TEST(Io, ReadsAsciiPlySkippingOtherProperties) {
  const Mesh mesh = readMesh(testData("io/tetra_ascii.ply"));
  ASSERT_EQ(mesh.points.size(), 4u);
  EXPECT_EQ(mesh.points[3], Eigen::Vector3d(0, 0, 1.25));
  const Faces expected = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_EQ(mesh.faces, expected);
}

/// A binary PLY: float x, short flags, double y, float z; faces as `list ushort uint vertex_index`
/// followed by a uchar; then an element with a list polyfab skips.
std::string binaryPly(std::uint32_t badIndex = 2, bool truncate = false) {
  std::string bytes =
      "ply\r\nformat binary_little_endian 1.0\r\ncomment made byte by byte\r\n"
      "element vertex 3\r\nproperty float x\r\nproperty short flags\r\nproperty double y\r\n"
      "property float z\r\nelement face 1\r\nproperty list ushort uint vertex_index\r\n"
      "property uchar quality\r\nelement extra 1\r\nproperty list uchar float values\r\n"
      "end_header\r\n";
  const double ys[] = {0.0, 0.1, 1.0 / 3.0};
  for (int i = 0; i < 3; ++i) {
    append(bytes, float(i));
    append(bytes, std::int16_t(-7));
    append(bytes, ys[i]);
    append(bytes, float(0.5f * i));
  }
  append(bytes, std::uint16_t(3));
  for (std::uint32_t v : {0u, 1u, badIndex}) append(bytes, v);
  append(bytes, std::uint8_t(9));
  append(bytes, std::uint8_t(2));
  append(bytes, 1.5f);
  append(bytes, 2.5f);
  if (truncate) bytes.resize(bytes.size() - 3);
  return bytes;
}

TEST(Io, ReadsBinaryLittleEndianPly) {
  TempDir dir;
  const Mesh mesh = readMesh(writeFile(dir, "b.ply", binaryPly()));
  ASSERT_EQ(mesh.points.size(), 3u);
  EXPECT_EQ(mesh.points[1], Eigen::Vector3d(1, 0.1, 0.5));
  EXPECT_EQ(mesh.points[2].y(), 1.0 / 3.0);
  EXPECT_EQ(mesh.faces, (Faces{{0, 1, 2}}));
}

TEST(Io, ReadsMeditWithDimensionOnItsOwnLineAndENotation) {
  const Mesh mesh = readMesh(testData("io/two_hexes_dimension_newline.mesh"));
  ASSERT_EQ(mesh.points.size(), 12u);
  EXPECT_EQ(mesh.points[11], Eigen::Vector3d(0, 1, 0.25));
  ASSERT_EQ(mesh.hexes.size(), 2u);
  EXPECT_EQ(mesh.hexes[1], (std::array<int, 8>{4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(mesh.faces, (Faces{{0, 3, 2, 1}, {8, 9, 10, 11}}));
  EXPECT_TRUE(mesh.tets.empty());
  EXPECT_EQ(mesh.kind(), ElementKind::Hexahedra);
}

TEST(Io, ReadsMeditWithDimensionOnOneLine) {
  const Mesh mesh = readMesh(testData("io/two_tets_dimension_one_line.mesh"));
  ASSERT_EQ(mesh.points.size(), 5u);
  EXPECT_EQ(mesh.tets, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {0, 2, 1, 4}}));
  EXPECT_EQ(mesh.faces, (Faces{{0, 2, 1}, {1, 2, 3}}));
  EXPECT_EQ(mesh.kind(), ElementKind::Tetrahedra);
}

TEST(Io, ReadsVtkTetsIgnoringPointData) {
  const Mesh mesh = readMesh(testData("io/two_tets.vtk"));
  ASSERT_EQ(mesh.points.size(), 5u);
  EXPECT_EQ(mesh.points[4], Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(mesh.tets, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {0, 2, 1, 4}}));
  EXPECT_TRUE(mesh.faces.empty());
}

TEST(Io, ReadsVtkHexAndBoundaryQuadIgnoringCellData) {
  const Mesh mesh = readMesh(testData("io/hex_with_quad.vtk"));
  ASSERT_EQ(mesh.points.size(), 8u);
  EXPECT_EQ(mesh.hexes, (std::vector<std::array<int, 8>>{{0, 1, 2, 3, 4, 5, 6, 7}}));
  EXPECT_EQ(mesh.faces, (Faces{{0, 3, 2, 1}}));
}

TEST(Io, ReadsVtkPolydataPolygons) {
  const Mesh mesh = readMesh(testData("io/pyramid_polydata.vtk"));
  ASSERT_EQ(mesh.points.size(), 5u);
  const Faces expected = {{3, 2, 1, 0}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_EQ(mesh.faces, expected);
}

TEST(Io, ReadsVtk5OffsetsAndConnectivity) {
  TempDir dir;
  const Mesh mesh = readMesh(writeFile(dir, "v5.vtk",
                                       "# vtk DataFile Version 5.1\nv5\nASCII\n"
                                       "DATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
                                       "0 0 0 1 0 0 0 1 0 0 0 1\nMETADATA\nINFORMATION 0\n\n"
                                       "CELLS 2 4\nOFFSETS vtktypeint64\n0 4\n"
                                       "CONNECTIVITY vtktypeint64\n0 1 2 3\n"
                                       "CELL_TYPES 1\n10\n"));
  EXPECT_EQ(mesh.tets, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}}));
}

// --- malformed input: each its own error at its own line -------------------------------------

TEST(Io, TruncatedMeditReportsTheLastLine) {
  expectBadFile("t.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n", 6,
                "truncated");
}

TEST(Io, MeditWithoutEndIsTruncated) {
  expectBadFile("t.mesh", kTwoTetsMedit + "Tetrahedra\n1\n1 2 3 4 0\n", 11, "truncated");
}

TEST(Io, TruncatedOffReportsTheLastLine) {
  expectBadFile("t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1", 6, "truncated");
}

TEST(Io, TruncatedVtkReportsTheLastLine) {
  expectBadFile("t.vtk",
                "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                "POINTS 3 float\n0 0 0\n1 0 0\n",
                7, "truncated");
}

TEST(Io, TruncatedBinaryPlyFailsCleanly) {
  TempDir dir;
  // The header has 14 lines; binary errors name the line after it.
  expectInputError(writeFile(dir, "t.ply", binaryPly(2, true)), 15, "truncated");
}

TEST(Io, TruncatedPlyHeader) {
  expectBadFile("t.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", 3, "end_header");
}

TEST(Io, GarbledNumberInObj) {
  expectBadFile("g.obj", "v 0 0 0\nv 1 0x 0\nv 0 1 0\nf 1 2 3\n", 2, "garbled number '0x'");
}

TEST(Io, GarbledNumberInMedit) {
  expectBadFile("g.mesh",
                kTwoTetsMedit.substr(0, kTwoTetsMedit.size() - 8) + "0 0 1.0E+0q 0\nEnd\n", 8,
                "garbled number '1.0E+0q'");
}

TEST(Io, GarbledIndexInObjFace) {
  expectBadFile("g.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 a/2 3\n", 4, "garbled number 'a'");
}

TEST(Io, ObjIndexOutOfRange) {
  expectBadFile("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n", 5, "vertex index 9");
  expectBadFile("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", 4, "3 vertices");
}

TEST(Io, ObjRelativeIndexBeforeTheFirstVertex) {
  expectBadFile("r.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n", 3, "-3");
}

TEST(Io, ObjIndexZero) { expectBadFile("z.obj", "v 0 0 0\nf 0 1 1\n", 2, "index 0"); }

TEST(Io, ObjFaceWithTwoVertices) {
  expectBadFile("f.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "face with 2 vertices");
}

TEST(Io, MeditIndexOutOfRange) {
  expectBadFile("r.mesh", kTwoTetsMedit + "Tetrahedra\n1\n1 2 3 5 0\nEnd\n", 11,
                "vertex index 5 out of range: the file has 4 vertices");
}

TEST(Io, OffIndexOutOfRange) {
  expectBadFile("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 6, "vertex index 3");
}

TEST(Io, VtkIndexOutOfRange) {
  expectBadFile("r.vtk",
                "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 4\n"
                "CELL_TYPES 1\n10\n",
                8, "vertex index 4 out of range: the file has 4 vertices");
}

TEST(Io, BinaryPlyIndexOutOfRange) {
  TempDir dir;
  expectInputError(writeFile(dir, "r.ply", binaryPly(3)), 15, "vertex index 3");
}

TEST(Io, NonFiniteCoordinateInObj) {
  expectBadFile("n.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", 2, "non-finite");
}

TEST(Io, OverflowingCoordinateInMedit) {
  expectBadFile("n.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n1\n0 1e999 0 0\nEnd\n", 5,
                "non-finite");
}

TEST(Io, InfiniteCoordinateInPly) {
  expectBadFile("n.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n0 inf 0\n",
                8, "non-finite");
}

TEST(Io, AbsurdVertexCountInMeditFailsBeforeAllocating) {
  expectBadFile("a.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n1000000000000\n0 0 0 0\n",
                4, "absurd count");
}

TEST(Io, AbsurdVertexCountInPlyHeader) {
  expectBadFile("a.ply",
                "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
                "property float x\nproperty float y\nproperty float z\nend_header\n",
                3, "absurd count");
}

TEST(Io, CountBeyondTheFileIsTruncatedWithoutAllocatingIt) {
  expectBadFile("a.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n2000000000\n0 0 0 0\n", 5,
                "truncated");
}

TEST(Io, AbsurdCountsInOffAndVtk) {
  expectBadFile("a.off", "OFF\n4000000000 1 0\n0 0 0\n", 2, "absurd count");
  expectBadFile("a.vtk",
                "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                "POINTS 1000000000000 float\n0 0 0\n",
                5, "absurd count");
}

TEST(Io, NegativeCount) {
  expectBadFile("n.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n-5\nEnd\n", 4,
                "negative count");
}

TEST(Io, MixedTetsAndHexesInMeditRefused) {
  expectBadFile("m.mesh",
                "MeshVersionFormatted 1\nDimension 3\nVertices\n8\n"
                "0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n"
                "Tetrahedra\n1\n1 2 4 5 0\nHexahedra\n1\n1 2 3 4 5 6 7 8 0\nEnd\n",
                16, "mixed volume mesh");
}

TEST(Io, MixedTetsAndHexesInVtkRefused) {
  expectBadFile("m.vtk",
                "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                "POINTS 8 float\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
                "CELLS 2 14\n4 0 1 3 4\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 2\n10\n12\n",
                12, "mixed volume mesh");
}

TEST(Io, VtkCellSizeMustMatchItsType) {
  expectBadFile("s.vtk",
                "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n10\n",
                10, "has 3 vertices");
}

TEST(Io, VtkUnsupportedCellType) {
  expectBadFile("s.vtk",
                "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n"
                "14\n",
                10, "cell type 14");
}

TEST(Io, VtkMissingCellTypes) {
  expectBadFile("s.vtk",
                "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\n",
                8, "missing CELL_TYPES");
}

TEST(Io, VtkBinaryRefused) {
  expectBadFile("b.vtk", "# vtk DataFile Version 2.0\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\n", 3,
                "binary legacy VTK");
}

TEST(Io, MeditMissingVertices) {
  expectBadFile("v.mesh", "MeshVersionFormatted 1\nDimension 3\nEnd\n", 3, "missing Vertices");
}

TEST(Io, MeditUnknownSectionRefused) {
  expectBadFile("u.mesh", kTwoTetsMedit + "Prisms\n0\nEnd\n", 9, "unknown MEDIT section 'Prisms'");
}

TEST(Io, MeditTwoDimensionalRefused) {
  expectBadFile("d.mesh", "MeshVersionFormatted 1\nDimension\n2\n", 3, "Dimension 2");
}

TEST(Io, BigEndianPlyRefused) {
  expectBadFile("b.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n", 2,
                "big-endian");
}

TEST(Io, PlyWithoutCoordinates) {
  expectBadFile("c.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", 3,
                "lacks an x, y or z");
}

TEST(Io, OffWithoutHeader) { expectBadFile("h.off", "\n3 1 0\n", 2, "missing OFF header"); }

TEST(Io, FileWithoutFaces) { expectBadFile("e.obj", "# nothing\nv 0 0 0\n", 2, "no faces"); }

TEST(Io, GarbageFailsCleanly) {
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919 + 13) % 256);
  for (const char* name : {"g.obj", "g.off", "g.ply", "g.mesh", "g.vtk"}) {
    TempDir dir;
    EXPECT_THROW(readMesh(writeFile(dir, name, garbage)), InputError) << name;
  }
}

TEST(Io, TruncatedAndMutatedFilesOnlyThrowInputError) {
  // Prefixes and seeded byte flips of each handwritten file: read or InputError, nothing else.
  TempDir dir;
  std::uint32_t seed = 12345;
  const auto random = [&] { return seed = seed * 1664525u + 1013904223u; };
  for (const auto& entry : fs::directory_iterator(testData("io"))) {
    const std::string text = readText(entry.path());
    const fs::path path = dir / ("m" + entry.path().extension().string());
    const std::size_t step = std::max<std::size_t>(text.size() / 80, 1);
    for (std::size_t variant = 0; variant < text.size() + 80 * step; variant += step) {
      std::string mutated = text.substr(0, std::min(variant, text.size()));
      if (variant >= text.size())
        for (int flips = 0; flips < 3; ++flips)
          mutated[random() % mutated.size()] = static_cast<char>(random() % 256);
      writeText(path, mutated);
      try {
        readMesh(path);
      } catch (const InputError&) {
      }
    }
  }
}

// --- writers: round trips ---------------------------------------------------------------------

std::vector<Eigen::Vector3d> awkwardPoints() {
  return {{0.1, 1.0 / 3.0, -2.5e17},
          {1e-300, 0, 1},
          {1, 1, 0},
          {std::nextafter(1.0, 2.0), 2, 0},
          {0, 1, 7.125}};
}

const Faces kSurface = {{0, 1, 2}, {0, 2, 3, 4}, {4, 3, 2, 1, 0}};

TEST(Io, ObjRoundTripIsExactWithGroupsAndColours) {
  TempDir dir;
  WriteOptions options;
  options.comment = "two lines\nof comment";
  options.groupNames = {"left", "left", "right side"};
  options.faceColors = {{1, 0, 0}, {0, 0.5f, 1}, {1, 0, 0}};
  const fs::path path = dir / "out.obj";
  writeMesh(path, awkwardPoints(), kSurface, options);
  const Mesh mesh = readMesh(path);
  EXPECT_EQ(mesh.points, awkwardPoints());
  EXPECT_EQ(mesh.faces, kSurface);

  const std::string text = readText(path);
  EXPECT_EQ(text.rfind("# two lines\n# of comment\nmtllib out.mtl\n", 0), 0u) << text;
  EXPECT_NE(text.find("g left\nusemtl color0\nf 1 2 3\nusemtl color1\nf 1 3 4 5\n"
                      "g right_side\nusemtl color0\n"),
            std::string::npos)
      << text;
  const std::string mtl = readText(dir / "out.mtl");
  EXPECT_NE(mtl.find("newmtl color0\nKd 1 0 0\n"), std::string::npos) << mtl;
  EXPECT_NE(mtl.find("newmtl color1\nKd 0 0.5 1\n"), std::string::npos) << mtl;
  EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"out.mtl", "out.obj"}));

  writeMesh(dir / "again.obj", awkwardPoints(), kSurface, options);  // deterministic
  const std::string again = readText(dir / "again.obj");
  EXPECT_EQ(again.substr(again.find("\nv ")), text.substr(text.find("\nv ")));
}

TEST(Io, PlyRoundTripIsExactWithFaceColours) {
  TempDir dir;
  WriteOptions options;
  options.faceColors = {{1, 0, 0}, {0, 0.5f, 1}, {0.2f, 0.2f, 0.2f}};
  const fs::path path = dir / "out.ply";
  writeMesh(path, awkwardPoints(), kSurface, options);
  const Mesh mesh = readMesh(path);
  EXPECT_EQ(mesh.points, awkwardPoints());
  EXPECT_EQ(mesh.faces, kSurface);

  const std::string bytes = readText(path);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty double x\n"
      "property double y\nproperty double z\nelement face 3\n"
      "property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nend_header\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  std::size_t at = header.size() + 5 * 24;
  const std::uint8_t expected[3][3] = {{255, 0, 0}, {0, 128, 255}, {51, 51, 51}};
  for (std::size_t f = 0; f < kSurface.size(); ++f) {
    ASSERT_EQ(load<std::uint8_t>(bytes, at), kSurface[f].size());
    at += 1 + 4 * kSurface[f].size();
    for (int c = 0; c < 3; ++c) EXPECT_EQ(load<std::uint8_t>(bytes, at + c), expected[f][c]);
    at += 3;
  }
  EXPECT_EQ(at, bytes.size());
}

TEST(Io, StlIsBinaryWithFannedTrianglesAndNormals) {
  TempDir dir;
  const fs::path path = dir / "out.stl";
  const std::vector<Eigen::Vector3d> points = {
      {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 3}};
  const Faces faces = {{0, 3, 2, 1}, {0, 1, 4}};
  writeMesh(path, points, faces);
  const std::string bytes = readText(path);
  ASSERT_EQ(bytes.size(), 80u + 4 + 50 * 3);
  EXPECT_NE(bytes.substr(0, 5), "solid");
  ASSERT_EQ(load<std::uint32_t>(bytes, 80), 3u);
  const auto vec = [&](std::size_t at) {
    return Eigen::Vector3f(load<float>(bytes, at), load<float>(bytes, at + 4),
                           load<float>(bytes, at + 8));
  };
  // The quad fans into (0,3,2) and (0,2,1), both facing -z.
  const std::vector<std::array<int, 3>> fan = {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}};
  const std::vector<Eigen::Vector3f> normals = {{0, 0, -1}, {0, 0, -1}, {0, -1, 0}};
  for (std::size_t t = 0; t < 3; ++t) {
    const std::size_t at = 84 + 50 * t;
    EXPECT_EQ(vec(at), normals[t]) << t;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(vec(at + 12 + 12 * k), points[fan[t][k]].cast<float>());
    EXPECT_EQ(load<std::uint16_t>(bytes, at + 48), 0u);
  }
}

Mesh twoTets() {
  Mesh mesh;
  mesh.points = awkwardPoints();
  mesh.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  mesh.faces = {{0, 2, 1}};
  return mesh;
}

Mesh twoHexes() {
  Mesh mesh;
  const int square[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int z = 0; z < 3; ++z)
    for (const auto& xy : square) mesh.points.emplace_back(xy[0] + 0.1 * z, xy[1], z / 3.0);
  mesh.hexes = {{0, 1, 2, 3, 4, 5, 6, 7}, {4, 5, 6, 7, 8, 9, 10, 11}};
  mesh.faces = {{0, 3, 2, 1}, {8, 9, 10, 11}};
  return mesh;
}

void expectSameVolume(const Mesh& read, const Mesh& written, bool withFaces) {
  EXPECT_EQ(read.points, written.points);
  EXPECT_EQ(read.tets, written.tets);
  EXPECT_EQ(read.hexes, written.hexes);
  if (withFaces) {
    EXPECT_EQ(read.faces, written.faces);
  }
}

TEST(Io, VtkVolumeRoundTrips) {
  TempDir dir;
  for (const Mesh& mesh : {twoTets(), twoHexes()}) {
    writeVolumeMesh(dir / "v.vtk", mesh);
    expectSameVolume(readMesh(dir / "v.vtk"), mesh, false);  // VTK keeps only the volume cells
  }
}

TEST(Io, MeditVolumeRoundTrips) {
  TempDir dir;
  for (const Mesh& mesh : {twoTets(), twoHexes()}) {
    writeVolumeMesh(dir / "v.mesh", mesh);
    expectSameVolume(readMesh(dir / "v.mesh"), mesh, true);
  }
}

TEST(Io, WriteVolumeMeshRefusesSurfacesMixesAndOtherFormats) {
  TempDir dir;
  Mesh surface;
  surface.points = awkwardPoints();
  surface.faces = kSurface;
  EXPECT_THROW(writeVolumeMesh(dir / "s.vtk", surface), InputError);
  EXPECT_THROW(writeVolumeMesh(dir / "t.obj", twoTets()), InputError);
  Mesh mixed = twoHexes();
  mixed.tets = {{0, 1, 2, 4}};
  EXPECT_THROW(writeVolumeMesh(dir / "m.mesh", mixed), InputError);
  EXPECT_TRUE(filesIn(dir.path()).empty());
}

TEST(Io, WriteMeshRefusesBadFacesAndOptions) {
  TempDir dir;
  EXPECT_THROW(writeMesh(dir / "a.obj", awkwardPoints(), {{0, 1, 5}}), InputError);
  EXPECT_THROW(writeMesh(dir / "a.obj", awkwardPoints(), {{0, 1}}), InputError);
  WriteOptions options;
  options.groupNames = {"only one"};
  EXPECT_THROW(writeMesh(dir / "a.obj", awkwardPoints(), kSurface, options), InputError);
  EXPECT_THROW(writeMesh(dir / "a.vtk", awkwardPoints(), kSurface), InputError);
  options.groupNames = {"a", "b"};
  options.faceGroups = {0, 1, 2};  // no group 2
  EXPECT_THROW(writeMesh(dir / "a.obj", awkwardPoints(), kSurface, options), InputError);
  options.faceGroups = {0, 1};  // one per face or none
  EXPECT_THROW(writeMesh(dir / "a.obj", awkwardPoints(), kSurface, options), InputError);
  EXPECT_TRUE(filesIn(dir.path()).empty());
}

TEST(Io, QuadWriterAndGroupIndicesGiveTheSameBytesOverManyChunks) {
  // Files of several MB (the writers stream in 1 MB chunks): writeQuadMesh with faceGroups must
  // write exactly what writeMesh writes with a name per face, and read back exactly.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 60000; ++i) points.emplace_back(i / 7.0, std::sqrt(double(i)), -i * 1e-3);
  std::vector<std::array<int, 4>> quads;
  Faces faces;
  WriteOptions named, indexed;
  // Groups 2 and 0 share a name: where one follows the other, no new group starts.
  indexed.groupNames = {"even", "odd side", "even"};
  for (int i = 0; i + 3 < int(points.size()); i += 2) {
    quads.push_back({i, i + 1, i + 3, i + 2});
    faces.push_back({i, i + 1, i + 3, i + 2});
    const int group = (i / 10) % 3;
    named.groupNames.push_back(indexed.groupNames[group]);
    indexed.faceGroups.push_back(group);
    const Eigen::Vector3f colour(float(group % 2), 0.5f, 0.25f);
    named.faceColors.push_back(colour);
    indexed.faceColors.push_back(colour);
  }
  named.comment = indexed.comment = "many chunks";
  TempDir dir;
  for (const char* extension : {".obj", ".ply", ".stl"}) {
    // Same file names (OBJ names its .mtl), different folders.
    fs::create_directories(dir / "named");
    fs::create_directories(dir / "indexed");
    const fs::path a = dir / "named" / (std::string("out") + extension);
    const fs::path b = dir / "indexed" / (std::string("out") + extension);
    writeMesh(a, points, faces, named);
    writeQuadMesh(b, points, quads, indexed);
    const std::string bytes = readText(a);
    EXPECT_GT(bytes.size(), std::size_t(3) << 19) << extension;
    const std::string other = readText(b);
    const auto differ = std::mismatch(bytes.begin(), bytes.end(), other.begin(), other.end());
    EXPECT_TRUE(bytes == other) << extension << " differs at byte "
                                << (differ.first - bytes.begin());
    if (std::string(extension) != ".stl") {
      const Mesh mesh = readMesh(b);
      EXPECT_EQ(mesh.points, points) << extension;
      EXPECT_EQ(mesh.faces, faces) << extension;
    }
  }
  EXPECT_EQ(readText(dir / "named" / "out.mtl"), readText(dir / "indexed" / "out.mtl"));
}

// The OBJ writer composes each `v` and `f` line at once (faces of more than 16 vertices token
// by token): against the text built here token by token with std::to_chars, shortest
// round-trip doubles of every kind and faces of 3 to 20 vertices, over several MB.
TEST(Io, ObjLinesAreTheTokenByTokenText) {
  std::vector<Eigen::Vector3d> points;
  const double specials[] = {0.0,     -0.0,   1.0,      -1.5,  1e-300, 4.9e-324,
                             1.7e308, 123456, 1.0 / 3., -2e-7, 1e16,   0.1};
  for (int i = 0; i < 90000; ++i)
    points.emplace_back(specials[i % 12] * (i % 5 ? 1 : -1), std::sqrt(double(i)) * 1e-3 - 7,
                        i / 7.0 + (i % 3 ? 1e-12 : 0));
  Faces faces;
  for (int i = 0; i + 20 < int(points.size()); i += 3) {
    std::vector<int> f;
    for (int k = 0; k < 3 + i % 18; ++k) f.push_back(i + k);
    faces.push_back(f);
  }
  std::string expected = "# lines\n";
  auto number = [&](auto value) {
    char buffer[64];
    expected.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
  };
  for (const auto& p : points) {
    expected += "v";
    for (int a = 0; a < 3; ++a) expected += ' ', number(p[a]);
    expected += '\n';
  }
  for (const auto& f : faces) {
    expected += 'f';
    for (int v : f) expected += ' ', number(v + 1);
    expected += '\n';
  }
  TempDir dir;
  WriteOptions options;
  options.comment = "lines";
  writeMesh(dir / "lines.obj", points, faces, options);
  const std::string got = readText(dir / "lines.obj");
  ASSERT_GT(got.size(), std::size_t(3) << 20);
  const auto differ = std::mismatch(got.begin(), got.end(), expected.begin(), expected.end());
  EXPECT_TRUE(got == expected) << "differs at byte " << (differ.first - got.begin());
}

// --- atomic writes ----------------------------------------------------------------------------

void expectIoErrorNaming(const fs::path& path, const std::function<void()>& write) {
  try {
    write();
    ADD_FAILURE() << "no IoError for " << path;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(Io, AtomicWriteIntoMissingFolderThrows) {
  TempDir dir;
  const fs::path path = dir / "missing" / "a.obj";
  expectIoErrorNaming(path, [&] { writeMesh(path, awkwardPoints(), kSurface); });
  EXPECT_TRUE(filesIn(dir.path()).empty());
}

TEST(Io, AtomicWriteBelowARegularFileThrowsAndLeavesNoTemp) {
  // Tests run as root, so a read-only folder would not stop the write; a file as parent does.
  TempDir dir;
  writeText(dir / "file", "x");
  const fs::path path = dir / "file" / "a.stl";
  expectIoErrorNaming(path, [&] { writeMesh(path, awkwardPoints(), kSurface); });
  try {
    writeMesh(path, awkwardPoints(), kSurface);
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("Not a directory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(filesIn(dir.path()), std::vector<std::string>{"file"});
}

TEST(Io, AtomicWriteKeepsTheTargetWhenTheWriterFails) {
  TempDir dir;
  const fs::path path = dir / "a.txt";
  writeText(path, "old");
  expectIoErrorNaming(path, [&] {
    writeFileAtomically(path, [](std::ostream& out) {
      out << "partial";
      throw std::runtime_error("disk on fire");
    });
  });
  EXPECT_EQ(readText(path), "old");
  EXPECT_EQ(filesIn(dir.path()), std::vector<std::string>{"a.txt"});
}

TEST(Io, AtomicWriteRemovesTheTempWhenRenameFails) {
  TempDir dir;
  fs::create_directory(dir / "target.obj");
  writeText(dir / "target.obj" / "keep", "x");
  const fs::path path = dir / "target.obj";
  expectIoErrorNaming(path, [&] { writeMesh(path, awkwardPoints(), kSurface); });
  EXPECT_EQ(filesIn(dir.path()), std::vector<std::string>{"target.obj"});
}

TEST(Io, AtomicWriteReplacesTheTarget) {
  TempDir dir;
  const fs::path path = dir / "a.txt";
  writeText(path, "old");
  writeFileAtomically(path, [](std::ostream& out) { out << "new"; });
  EXPECT_EQ(readText(path), "new");
  EXPECT_EQ(filesIn(dir.path()), std::vector<std::string>{"a.txt"});
}

// --- the shared data set ----------------------------------------------------------------------

void expectHexPair(const std::string& model, const std::string& polycube, std::size_t vertices,
                   std::size_t hexes) {
  for (const std::string& name : {model, polycube}) {
    POLYFAB_SHARED_OR_SKIP(path, "cherchi2016/" + name);
    const Mesh mesh = readMesh(path);
    EXPECT_EQ(mesh.points.size(), vertices) << name;
    EXPECT_EQ(mesh.hexes.size(), hexes) << name;
    EXPECT_TRUE(mesh.tets.empty()) << name;
    EXPECT_FALSE(mesh.faces.empty()) << name;
    for (const auto& face : mesh.faces) ASSERT_EQ(face.size(), 4u) << name;
  }
}

TEST(Io, ReadsCherchiBunny) {
  expectHexPair("bunny/model_out.mesh", "bunny/polycube_out.mesh", 8756, 7455);
}
TEST(Io, ReadsCherchiHand) {
  expectHexPair("hand/model_out.mesh", "hand/polycube_out.mesh", 6352, 5106);
}
TEST(Io, ReadsCherchiAsmIn) {
  expectHexPair("asm/model_in.mesh", "asm/polycube_in.mesh", 34060, 30446);
}
TEST(Io, ReadsCherchiAsmOut) {
  expectHexPair("asm/model_out.mesh", "asm/polycube_out.mesh", 33564, 29956);
}

TEST(Io, ReadsHuangKittyTets) {
  POLYFAB_SHARED_OR_SKIP(model, "huang2014/kitty-tet/orig.tet.vtk");
  POLYFAB_SHARED_OR_SKIP(polycube, "huang2014/kitty-tet/polycube.tet.vtk");
  const Mesh a = readMesh(model), b = readMesh(polycube);
  for (const Mesh* mesh : {&a, &b}) {
    EXPECT_EQ(mesh->points.size(), 1449u);
    EXPECT_EQ(mesh->tets.size(), 4858u);
    EXPECT_TRUE(mesh->hexes.empty());
  }
  EXPECT_EQ(a.tets, b.tets);
}

TEST(Io, ReadsHuangSurfacePairs) {
  // The README gives no counts for these; they are `grep -c '^v '` and `grep -c '^f '`.
  const struct {
    const char* name;
    std::size_t vertices, triangles;
  } pairs[] = {{"fandisk", 941, 1878}, {"kitty", 1157, 2314}, {"rockerArm", 12509, 25018}};
  for (const auto& pair : pairs) {
    POLYFAB_SHARED_OR_SKIP(model, std::string("huang2014/") + pair.name + "/orig.obj");
    POLYFAB_SHARED_OR_SKIP(polycube, std::string("huang2014/") + pair.name + "/polycube.obj");
    const Mesh a = readMesh(model), b = readMesh(polycube);
    for (const Mesh* mesh : {&a, &b}) {
      EXPECT_EQ(mesh->points.size(), pair.vertices) << pair.name;
      EXPECT_EQ(mesh->faces.size(), pair.triangles) << pair.name;
    }
    EXPECT_EQ(a.faces, b.faces) << pair.name;
  }
}

// Committing into an existing folder: same-named entries replaced (a folder too), stale ones
// removed, the others kept, no staging folders left.
TEST(OutputFolder, CommitReplacesFoldersAndDropsStaleEntries) {
  TempDir dir;
  const fs::path target = dir / "out";
  fs::create_directories(target / "print" / "deep");
  writeText(target / "print" / "old.txt", "old");
  writeText(target / "print" / "deep" / "older.txt", "older");
  writeText(target / "report.json", "old report");
  writeText(target / "piece_009.obj", "stale");
  writeText(target / "mine.txt", "kept");
  {
    OutputFolder folder(target);
    fs::create_directories(folder.file("print"));
    writeText(folder.file("print/new.txt"), "new");
    writeText(folder.file("report.json"), "new report");
    const auto names =
        folder.commit([](const std::string& name) { return name.rfind("piece_", 0) == 0; });
    EXPECT_EQ(names, (std::vector<std::string>{"print", "report.json"}));
  }
  EXPECT_EQ(readText(target / "report.json"), "new report");
  EXPECT_EQ(readText(target / "print" / "new.txt"), "new");
  EXPECT_FALSE(fs::exists(target / "print" / "old.txt"));
  EXPECT_FALSE(fs::exists(target / "print" / "deep"));
  EXPECT_FALSE(fs::exists(target / "piece_009.obj"));
  EXPECT_EQ(readText(target / "mine.txt"), "kept");
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.path())) left.push_back(e.path().filename());
  EXPECT_EQ(left, std::vector<std::string>{"out"});
  // Without a stale test nothing else goes.
  writeText(target / "piece_001.obj", "kept too");
  {
    OutputFolder folder(target);
    writeText(folder.file("report.json"), "newer");
    folder.commit();
  }
  EXPECT_EQ(readText(target / "piece_001.obj"), "kept too");
  EXPECT_EQ(readText(target / "report.json"), "newer");
}

// The flat face list behaves as the vector of faces it replaces: the same faces from every
// way of building it, each face a view of its corners in order.
TEST(FaceList, HoldsFacesOfAnySizeInOrder) {
  const Faces vectors{{0, 1, 2}, {2, 3, 4, 5}, {5, 6, 7, 8, 9}};
  FaceList list;
  for (const auto& f : vectors) list.push_back(f);
  EXPECT_EQ(list.size(), 3u);
  EXPECT_EQ(list, FaceList(vectors));
  EXPECT_EQ(list, (FaceList{{0, 1, 2}, {2, 3, 4, 5}, {5, 6, 7, 8, 9}}));
  EXPECT_EQ(list, FaceList({0, 1, 2, 2, 3, 4, 5, 5, 6, 7, 8, 9}, {3, 7, 12}));
  EXPECT_EQ(list.vectors(), vectors);
  std::size_t i = 0;
  for (const auto face : list) {
    EXPECT_TRUE(face == vectors[i]);
    EXPECT_EQ(face.size(), vectors[i].size());
    EXPECT_EQ(face.front(), vectors[i].front());
    EXPECT_EQ(face.back(), vectors[i].back());
    ++i;
  }
  EXPECT_EQ(i, 3u);
  EXPECT_EQ(list.end() - list.begin(), 3);
  EXPECT_EQ(list.corners().size(), 12u);
  EXPECT_EQ(list.ends(), (std::vector<std::size_t>{3, 7, 12}));

  list[1][0] = 42;  // a face is a view: writes go to the list
  EXPECT_EQ(list[1].vector(), (std::vector<int>{42, 3, 4, 5}));
  EXPECT_TRUE(list[0] == vectors[0] && list[2] == vectors[2]);

  FaceList shifted{{7, 8, 9}};
  shifted.append(FaceList(vectors), 10);
  EXPECT_EQ(shifted, (FaceList{{7, 8, 9}, {10, 11, 12}, {12, 13, 14, 15}, {15, 16, 17, 18, 19}}));

  FaceList uniform;
  uniform.assignUniform(2, 4);
  EXPECT_EQ(uniform, (FaceList{{0, 0, 0, 0}, {0, 0, 0, 0}}));
  uniform.clear();
  EXPECT_TRUE(uniform.empty());
  EXPECT_EQ(uniform, FaceList());
  EXPECT_NE(list, FaceList(vectors));  // the edit above is seen by equality

  EXPECT_THROW(FaceList({0, 1, 2}, {2}), std::invalid_argument);           // corners left over
  EXPECT_THROW(FaceList({0, 1, 2, 3}, {3, 2, 4}), std::invalid_argument);  // decreasing ends
  EXPECT_NO_THROW(FaceList({}, {}));
}

}  // namespace
