#include <polyfab/examples/examples.h>
#include <polyfab/io/error.h>
#include <polyfab/vdbcore/pair.h>

#include <cmath>

#include "test_common.h"

namespace polyfab::test {
namespace {

using vdbcore::loadPair;

std::string pairFile(const std::string& name) { return testData("pairs/" + name).string(); }

// loadPair must throw InputError whose message contains every one of @a words.
void expectRefused(const std::string& model, const std::string& polycube,
                   std::initializer_list<const char*> words) {
  try {
    loadPair(pairFile(model), pairFile(polycube));
    ADD_FAILURE() << model << " + " << polycube << " was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    for (const char* w : words) EXPECT_NE(message.find(w), std::string::npos) << message;
  }
}

TEST(Pair, CubePairIsValid) {
  auto pair = loadPair(pairFile("cube_model.obj"), pairFile("cube_polycube.obj"));
  EXPECT_EQ(pair.report.vertexCount, 8u);
  EXPECT_EQ(pair.report.elementCount, 12u);
  EXPECT_EQ(pair.report.genus, 0);
  EXPECT_EQ(pair.report.components, 1);
  EXPECT_FALSE(pair.report.flipped);
  EXPECT_NEAR(pair.report.polycubeVolume, 1.0, 1e-12);
  EXPECT_GT(pair.report.modelVolume, 0);
  EXPECT_FALSE(pair.isVolume());
}

TEST(Pair, VertexCountsDiffer) {
  expectRefused("extra_vertex_model.obj", "cube_polycube.obj", {"vertex counts differ", "9", "8"});
}

TEST(Pair, FacesDifferNamesTheFirstMismatch) {
  expectRefused("other_faces_model.obj", "cube_polycube.obj", {"faces differ", "element 4"});
}

TEST(Pair, OpenPolycubeIsRefused) {
  expectRefused("open_model.obj", "open_polycube.obj", {"is open", "edge"});
}

TEST(Pair, NonManifoldPolycubeIsRefused) {
  expectRefused("edge_sharing_model.obj", "edge_sharing_polycube.obj", {"non-manifold", "4 faces"});
}

TEST(Pair, InconsistentOrientationIsRefused) {
  expectRefused("flipped_face_model.obj", "flipped_face_polycube.obj", {"inconsistently oriented"});
}

TEST(Pair, KindsDiffer) {
  expectRefused("cube_model.obj", "tet_polycube.vtk", {"vertex counts differ"});
  io::Mesh surface, volume;
  surface.points = volume.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  surface.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  volume.tets = {{0, 1, 2, 3}};
  EXPECT_THROW(vdbcore::makePair(surface, volume), InputError);
}

TEST(Pair, GarbledFileNamesFileAndLine) {
  try {
    loadPair(pairFile("cube_model.obj"), pairFile("garbled_polycube.obj"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("garbled_polycube.obj:4"), std::string::npos) << e.what();
  }
}

// The two files are read side by side; with both bad, the error is the model's, every time.
TEST(Pair, BothFilesBadNamesTheModelFirst) {
  for (int run = 0; run < 20; ++run) {
    try {
      loadPair(pairFile("garbled_polycube.obj"), pairFile("no_such_file.obj"));
      FAIL() << "no error";
    } catch (const polyfab::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("garbled_polycube.obj"), std::string::npos) << e.what();
    } catch (const IoError& e) {
      FAIL() << "the polycube's error came first: " << e.what();
    }
  }
}

TEST(Pair, MissingFileIsAnIoError) {
  EXPECT_THROW(loadPair(pairFile("cube_model.obj"), pairFile("no_such_file.obj")), IoError);
}

TEST(Pair, InwardPairIsFlippedAndReported) {
  auto pair = loadPair(pairFile("inward_model.obj"), pairFile("inward_polycube.obj"));
  EXPECT_TRUE(pair.report.flipped);
  EXPECT_NEAR(pair.report.polycubeVolume, 1.0, 1e-12);
  EXPECT_GT(pair.report.modelVolume, 0);
  ASSERT_FALSE(pair.report.warnings.empty());
  EXPECT_NE(pair.report.warnings[0].find("inward"), std::string::npos);
}

TEST(Pair, MirroredModelIsReported) {
  io::Mesh model, polycube;
  auto ex = examples::makeExample("u", {1});
  polycube = ex.polycubeSurface;
  model = ex.modelSurface;
  for (auto& p : model.points) p.x() = -p.x();
  auto pair = vdbcore::makePair(model, polycube);
  EXPECT_TRUE(pair.report.modelMirrored);
  EXPECT_FALSE(pair.report.flipped);
}

TEST(Pair, NonFiniteAndOutOfRangeAreRefused) {
  auto ex = examples::makeExample("l", {1});
  auto model = ex.modelSurface;
  model.points[3].y() = std::nan("");
  EXPECT_THROW(vdbcore::makePair(model, ex.polycubeSurface), InputError);
  auto polycube = ex.polycubeSurface;
  polycube.faces[2][1] = int(polycube.points.size());
  auto modelBad = ex.modelSurface;
  modelBad.faces[2][1] = int(modelBad.points.size());
  try {
    vdbcore::makePair(modelBad, polycube);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("uses vertex"), std::string::npos) << e.what();
  }
}

TEST(Pair, VolumePairsCompareElementsAsVertexSets) {
  auto ex = examples::makeExample("u", {1});
  auto model = ex.modelVolume;
  // Permute the vertices inside every model element and reverse the element order.
  for (auto& t : model.tets) std::swap(t[0], t[3]);
  std::reverse(model.tets.begin(), model.tets.end());
  auto pair = vdbcore::makePair(model, ex.polycubeVolume);
  EXPECT_TRUE(pair.isVolume());
  EXPECT_EQ(pair.tets.size(), ex.polycubeVolume.tets.size());
  EXPECT_NEAR(pair.report.polycubeVolume, double(ex.cellCount), 1e-9);
  // The boundary of the tets is the closed surface: 7 cells of the U have 30 unit faces.
  EXPECT_EQ(pair.boundary.size(), 60u);
  // A tet that is not in the model is named.
  model.tets[0] = {0, 1, 2, 3};
  model.tets[1] = {0, 1, 2, 3};
  EXPECT_THROW(vdbcore::makePair(model, ex.polycubeVolume), InputError);
}

TEST(Pair, HexesSplitIntoPositiveTets) {
  io::Mesh hex;
  hex.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  hex.hexes = {{0, 1, 2, 3, 4, 5, 6, 7}};
  const auto tets = vdbcore::splitIntoTets(hex);
  ASSERT_EQ(tets.size(), 6u);
  double total = 0;
  for (const auto& t : tets) {
    const auto& p = hex.points;
    double v = (p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])) / 6;
    EXPECT_GT(v, 0);
    total += v;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(vdbcore::volumeBoundary(hex).size(), 12u);
  auto pair = vdbcore::makePair(hex, hex);
  EXPECT_NEAR(pair.report.polycubeVolume, 1.0, 1e-12);
  // The pair's split is conforming: a centre vertex, 12 positive tets whose boundary faces are
  // exactly the pair's boundary triangles.
  ASSERT_EQ(pair.polycubePoints.size(), 9u);
  ASSERT_EQ(pair.tets.size(), 12u);
  std::set<std::array<int, 3>> faces;
  for (const auto& t : pair.tets) {
    const auto& p = pair.polycubePoints;
    EXPECT_GT((p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])), 0);
    std::array<int, 3> f{t[0], t[1], t[2]};
    std::sort(f.begin(), f.end());
    faces.insert(f);
  }
  for (auto f : pair.boundary) {
    std::sort(f.begin(), f.end());
    EXPECT_TRUE(faces.count(f)) << f[0] << " " << f[1] << " " << f[2];
  }
}

TEST(Pair, GenusOfARing) {
  POLYFAB_SHARED_OR_SKIP(kitty, "huang2014/kitty/polycube.obj");
  auto pair = loadPair(sharedData("huang2014/kitty/orig.obj"), kitty);
  EXPECT_EQ(pair.report.genus, 1);
}

TEST(Pair, SharedPairsAreValid) {
  struct Case {
    const char *model, *polycube;
    std::size_t vertices;
    int genus;
    bool flipped;
  };
  const Case cases[] = {
      {"cherchi2016/bunny/model_out.mesh", "cherchi2016/bunny/polycube_out.mesh", 8756, 0, false},
      {"cherchi2016/hand/model_out.mesh", "cherchi2016/hand/polycube_out.mesh", 6352, 0, false},
      {"cherchi2016/asm/model_in.mesh", "cherchi2016/asm/polycube_in.mesh", 34060, -1, false},
      {"huang2014/fandisk/orig.obj", "huang2014/fandisk/polycube.obj", 0, 0, true},
      {"huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj", 0, 1, false},
      {"huang2014/kitty-tet/orig.tet.vtk", "huang2014/kitty-tet/polycube.tet.vtk", 1449, 1, false},
  };
  int ran = 0;
  for (const auto& c : cases) {
    auto m = sharedData(c.model), p = sharedData(c.polycube);
    if (m.empty() || p.empty()) continue;
    ++ran;
    auto pair = loadPair(m, p);
    if (c.vertices) {
      EXPECT_EQ(pair.report.vertexCount, c.vertices) << c.model;
    }
    if (c.genus >= 0) {
      EXPECT_EQ(pair.report.genus, c.genus) << c.model;
    }
    EXPECT_EQ(pair.report.flipped, c.flipped) << c.model;
    EXPECT_GT(pair.report.polycubeVolume, 0) << c.model;
    EXPECT_GT(pair.report.modelVolume, 0) << c.model;
  }
  if (ran == 0) GTEST_SKIP() << "../shared/data is absent; skipped";
}

}  // namespace
}  // namespace polyfab::test
