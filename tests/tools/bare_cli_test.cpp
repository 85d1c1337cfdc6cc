// `polyfab decompose MODEL` with one bare closed mesh: the voxel polycube and planar pieces as a
// user meets them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test_common.h"

namespace polyfab::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string bareExample(const TempDir& dir, const std::string& name) {
  const CliResult r = runCli({"example", name, "-o", dir.path().string(), "-q"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::string stem = name;
  std::replace(stem.begin(), stem.end(), ':', '-');
  return (dir / (stem + ".obj")).string();
}

json readJson(const fs::path& path) { return json::parse(readText(path)); }

TEST(BareCli, DecomposesATiltedTorusIntoClosedPieces) {
  TempDir dir;
  const std::string torus = bareExample(dir, "torus");
  const CliResult r = runCli({"decompose", torus, "-o", (dir / "out").string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json report = readJson(dir / "out" / "report.json");
  EXPECT_EQ(report["input_kind"], "bare mesh");
  EXPECT_TRUE(report["voxel_polycube"]["aligned"].get<bool>());
  const std::size_t pieces = report["counts"]["pieces"];
  EXPECT_GT(pieces, 1u);
  EXPECT_EQ(report["totals"]["balls"].get<std::size_t>(), pieces);
  EXPECT_LT(std::abs(report["totals"]["volume_error"].get<double>()), 1e-9);
  for (std::size_t p = 0; p < pieces; ++p) {
    char name[32];
    std::snprintf(name, sizeof name, "piece_%03zu.obj", p);
    EXPECT_TRUE(fs::exists(dir / "out" / name)) << name;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "pieces.obj"));
}

TEST(BareCli, StatsShowTheVoxelCellsNotSnappedPlanes) {
  TempDir dir;
  const std::string blob = bareExample(dir, "blob");
  const CliResult r =
      runCli({"decompose", blob, "-o", (dir / "out").string(), "--stats", "--cells", "8"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json report = readJson(dir / "out" / "report.json");
  const auto& v = report["voxel_polycube"];
  const std::string cells = " | cells " + std::to_string(v["cells"][0].get<int>()) + "x" +
                            std::to_string(v["cells"][1].get<int>()) + "x" +
                            std::to_string(v["cells"][2].get<int>()) + ", " +
                            std::to_string(v["polycube_cells"].get<std::size_t>()) +
                            " in the polycube | cut planes";
  EXPECT_NE(r.out.find(cells), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("planes x 0 y 0 z 0"), std::string::npos) << r.out;
}

TEST(BareCli, SameBytesForAnyThreadCountAndEveryCutMode) {
  TempDir dir;
  const std::string blob = bareExample(dir, "blob:4");
  for (const std::string cuts : {"paper", "local", "minimal"}) {
    std::string text[2];
    for (int j : {1, 2}) {
      const fs::path out = dir / ("out-" + cuts + std::to_string(j));
      const CliResult r = runCli({"decompose", blob, "-o", out.string(), "--cuts", cuts, "-j",
                                  std::to_string(j), "--no-timings", "-q", "--cells", "10"});
      ASSERT_EQ(r.exitCode, 0) << r.err;
      text[j - 1] = readText(out / "pieces.obj") + readText(out / "report.json");
    }
    EXPECT_TRUE(text[0] == text[1]) << cuts;
  }
}

TEST(BareCli, AnOpenMeshIsRefusedWithWhereAndRepair) {
  TempDir dir;
  const std::string blob = bareExample(dir, "blob");
  // Drop one face line from the OBJ: a hole.
  std::istringstream in(readText(blob));
  std::string line, text;
  bool dropped = false;
  while (std::getline(in, line)) {
    if (!dropped && line.rfind("f ", 0) == 0) {
      dropped = true;
      continue;
    }
    text += line + "\n";
  }
  const fs::path holed = dir / "holed.obj";
  writeText(holed, text);
  const CliResult r = runCli({"decompose", holed.string(), "-o", (dir / "out").string(), "-q"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("open"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("holed.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--repair"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(BareCli, RepairReportsTheHausdorffEstimate) {
  TempDir dir;
  const std::string blob = bareExample(dir, "blob");
  // Flip the first face: inconsistent orientation, which --repair rebuilds.
  std::istringstream in(readText(blob));
  std::string line, text;
  bool flipped = false;
  while (std::getline(in, line)) {
    if (!flipped && line.rfind("f ", 0) == 0) {
      std::istringstream f(line.substr(2));
      std::string a, b, c;
      f >> a >> b >> c;
      line = "f " + a + " " + c + " " + b;
      flipped = true;
    }
    text += line + "\n";
  }
  const fs::path bad = dir / "flipped.obj";
  writeText(bad, text);
  CliResult r = runCli({"decompose", bad.string(), "-o", (dir / "no").string(), "-q"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("orientation"), std::string::npos) << r.err;
  r = runCli({"decompose", bad.string(), "-o", (dir / "out").string(), "--repair"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("Hausdorff"), std::string::npos) << r.err;
  const json report = readJson(dir / "out" / "report.json");
  EXPECT_GT(report["repair"]["hausdorff_estimate"].get<double>(), 0);
}

TEST(BareCli, BareOptionsNeedABareMesh) {
  TempDir dir;
  const CliResult ex = runCli({"example", "u", "-o", dir.path().string(), "-q", "--refine", "2"});
  ASSERT_EQ(ex.exitCode, 0) << ex.err;
  const CliResult r =
      runCli({"decompose", (dir / "u_model.obj").string(), (dir / "u_polycube.obj").string(),
              "--cells", "8", "-o", (dir / "out").string()});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("bare mesh"), std::string::npos) << r.err;
  const CliResult bad = runCli({"decompose", (dir / "u_model.obj").string(), "--align", "tilted",
                                "-o", (dir / "out").string()});
  EXPECT_EQ(bad.exitCode, 1) << bad.err;
  EXPECT_NE(bad.err.find("--align"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace polyfab::test
