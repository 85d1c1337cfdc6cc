// The polyfab command line as a user meets it: exit codes, one-line errors, reports, files.
#include <gtest/gtest.h>
#include <polyfab/fabrication/threemf.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "test_common.h"

namespace polyfab::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string pairFile(const std::string& name) { return testData("pairs/" + name).string(); }

// An error: exit 1, exactly one line on stderr, naming @a words; nothing on stdout.
void expectError(const CliResult& r, std::initializer_list<const char*> words) {
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("polyfab: error: ", 0), 0u) << r.err;
  for (const char* w : words) EXPECT_NE(r.err.find(w), std::string::npos) << r.err;
}

struct Example {
  TempDir dir;
  std::string model, polycube;
  explicit Example(const std::string& name = "u") {
    auto r = runCli({"example", name, "-o", dir.path().string(), "--refine", "2", "-q"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const std::string stem =
        name.find(':') == std::string::npos ? name : "random-" + name.substr(7);
    model = (dir / (stem + "_model.obj")).string();
    polycube = (dir / (stem + "_polycube.obj")).string();
  }
};

json readJson(const fs::path& p) { return json::parse(readText(p)); }

// Every pair in ../shared/data (model, polycube).
const char* const kSharedPairs[][2] = {
    {"cherchi2016/bunny/model_out.mesh", "cherchi2016/bunny/polycube_out.mesh"},
    {"cherchi2016/hand/model_out.mesh", "cherchi2016/hand/polycube_out.mesh"},
    {"cherchi2016/asm/model_in.mesh", "cherchi2016/asm/polycube_in.mesh"},
    {"cherchi2016/asm/model_out.mesh", "cherchi2016/asm/polycube_out.mesh"},
    {"huang2014/fandisk/orig.obj", "huang2014/fandisk/polycube.obj"},
    {"huang2014/kitty/orig.obj", "huang2014/kitty/polycube.obj"},
    {"huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj"},
    {"huang2014/kitty-tet/orig.tet.vtk", "huang2014/kitty-tet/polycube.tet.vtk"},
};

TEST(Cli, VersionHelpAndUsage) {
  auto r = runCli({"--version"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("polyfab 0."), std::string::npos) << r.out;
  for (const char* sub : {"info", "example", "decompose", "render"}) {
    r = runCli({sub, "--help"});
    EXPECT_EQ(r.exitCode, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
  EXPECT_EQ(runCli({}).exitCode, 2);
  EXPECT_EQ(runCli({"frobnicate"}).exitCode, 2);
  EXPECT_EQ(runCli({"info"}).exitCode, 2);
  EXPECT_EQ(runCli({"info", "a.obj", "b.obj", "--bogus"}).exitCode, 2);
  EXPECT_EQ(runCli({"info", "a.obj", "b.obj", "-r", "10", "-s", "2"}).exitCode, 2);
}

TEST(Cli, InfoReportsThePair) {
  Example u;
  auto r = runCli({"info", u.model, u.polycube});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("surface, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("snapped x 4 y 3 z 2"), std::string::npos) << r.out;
  // Two unit concave edges at the default scale 22.
  EXPECT_NE(r.out.find("concave     44 lattice edges"), std::string::npos) << r.out;
  TempDir tmp;
  r = runCli({"info", u.model, u.polycube, "--json", (tmp / "info.json").string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const json j = readJson(tmp / "info.json");
  EXPECT_EQ(j["pair"]["kind"], "surface");
  EXPECT_EQ(j["pair"]["genus"], 0);
  EXPECT_EQ(j["lattice"]["planes"], json({4, 3, 2}));
  EXPECT_EQ(j["lattice"]["folded_triangles"], 0);  // the example's faces are not folded
  EXPECT_EQ(j["concave_edges"].get<int>() % 2, 0);
}

TEST(Cli, InfoOnEverySharedPair) {
  int ran = 0;
  for (const auto& p : kSharedPairs) {
    auto m = sharedData(p[0]), c = sharedData(p[1]);
    if (m.empty() || c.empty()) continue;
    ++ran;
    auto r = runCli({"info", m.string(), c.string()});
    EXPECT_EQ(r.exitCode, 0) << p[0] << ": " << r.err;
    if (std::string(p[0]).find("fandisk") != std::string::npos) {
      EXPECT_NE(r.out.find("was inward (flipped)"), std::string::npos) << r.out;
    }
  }
  if (ran == 0) GTEST_SKIP() << "../shared/data is absent; skipped";
}

TEST(Cli, BadInputGivesOneLineAndExitOne) {
  Example u;
  expectError(runCli({"info", "missing.obj", u.polycube}), {"missing.obj"});
  expectError(runCli({"info", pairFile("extra_vertex_model.obj"), pairFile("cube_polycube.obj")}),
              {"vertex counts differ"});
  expectError(runCli({"info", pairFile("cube_model.obj"), pairFile("rotated_polycube.obj")}),
              {"not axis-aligned"});
  expectError(runCli({"info", pairFile("open_model.obj"), pairFile("open_polycube.obj")}),
              {"is open"});
  expectError(runCli({"info", pairFile("cube_model.obj"), pairFile("garbled_polycube.obj")}),
              {"garbled_polycube.obj:4"});
  expectError(runCli({"info", u.model, u.polycube, "-r", "0"}), {"--resolution 0", "not positive"});
  expectError(runCli({"info", u.model, u.polycube, "-r", "-5"}), {"not positive"});
  expectError(runCli({"info", u.model, u.polycube, "-r", "100000000"}), {"exceeds the maximum"});
  expectError(runCli({"decompose", u.model, u.polycube, "-r", "1000000", "--until", "cuboids"}),
              {"MiB", "lower --resolution"});
  expectError(runCli({"decompose", u.model, u.polycube, "--cuts", "fast", "--until", "cuboids"}),
              {"unknown cut mode"});
  expectError(runCli({"decompose", u.model, u.polycube}), {"needs an output folder"});
}

TEST(Cli, SelfTouchingPolycubeIsReportedWithItsLocation) {
  auto r = runCli(
      {"info", pairFile("touching_model.obj"), pairFile("touching_polycube.obj"), "-s", "1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("touches itself along 1 lattice edges, first at lattice (1, 1, 0) along z"),
            std::string::npos)
      << r.out;
}

TEST(Cli, DecomposeTheGoodUEndToEnd) {
  Example u;
  TempDir out;
  const fs::path dir = out / "pieces";
  auto r = runCli({"decompose", u.model, u.polycube, "-o", dir.string(), "--stats", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.rfind("pieces 5 surface 5 internal 0 | planes x 4 y 3 z 2", 0), 0u) << r.out;
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(fs::is_regular_file(dir / ("piece_00" + std::to_string(i) + ".obj"))) << i;
  for (const char* f : {"pieces.obj", "exploded.obj", "cuboids.obj", "report.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  const json j = readJson(dir / "report.json");
  EXPECT_EQ(j["counts"]["pieces"], 5);
  EXPECT_EQ(j["counts"]["surface"], 5);
  EXPECT_EQ(j["counts"]["internal"], 0);
  EXPECT_EQ(j["lattice"]["planes"], json({4, 3, 2}));
  EXPECT_EQ(j["pieces"].size(), 5u);
  EXPECT_EQ(j["totals"]["balls"], 5);
  EXPECT_LT(std::abs(j["totals"]["volume_error"].get<double>()), 0.01);
  for (const auto& p : j["pieces"]) {
    EXPECT_TRUE(p["check"]["ball"].get<bool>()) << p.dump();
    EXPECT_EQ(p["box"]["min"].size(), 3u);
    EXPECT_GT(p["volume"].get<double>(), 0);
    EXPECT_TRUE(fs::is_regular_file(dir / p["file"].get<std::string>()));
  }
  for (const char* stage : {"read", "snap", "rasterize", "sweep", "mapping", "write", "total"})
    EXPECT_TRUE(j["timings_ms"].contains(stage)) << stage;
  EXPECT_EQ(j["parameters"]["cuts"], "paper");
  EXPECT_EQ(j["version"].get<std::string>().rfind("0.", 0), 0u);
  for (const char* lib : {"polyfab", "openvdb", "tbb", "eigen", "embree"})
    EXPECT_FALSE(j["versions"][lib].get<std::string>().empty()) << lib;
  // The groups of the assembly: one skin group per piece.
  const std::string all = readText(dir / "pieces.obj");
  for (int i = 0; i < 5; ++i)
    EXPECT_NE(all.find("g piece_00" + std::to_string(i) + "\n"), std::string::npos) << i;
}

TEST(Cli, CutModesOnTheGoodU) {
  Example u;
  int counts[3];
  const char* modes[3] = {"paper", "local", "minimal"};
  for (int m = 0; m < 3; ++m) {
    auto r = runCli({"decompose", u.model, u.polycube, "--until", "cuboids", "--cuts", modes[m],
                     "--stats", "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    counts[m] = std::stoi(r.out.substr(7));
  }
  EXPECT_EQ(counts[0], 5);
  EXPECT_EQ(counts[1], 5);
  EXPECT_EQ(counts[2], 3);
}

TEST(Cli, UntilCuboidsWritesNoPieces) {
  Example u;
  TempDir out;
  auto r = runCli({"decompose", u.model, u.polycube, "-o", (out / "c").string(), "--until",
                   "cuboids", "--labels", (out / "labels.vdb").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out / "c" / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "c" / "cuboids.obj"));
  EXPECT_FALSE(fs::exists(out / "c" / "piece_000.obj"));
  EXPECT_TRUE(fs::is_regular_file(out / "labels.vdb"));
  const json j = readJson(out / "c" / "report.json");
  EXPECT_FALSE(j.contains("totals"));
  EXPECT_EQ(j["pieces"].size(), 5u);
}

TEST(Cli, SameBytesForAnyThreadCount) {
  Example ex("random:4");
  TempDir out;
  for (const char* threads : {"1", "2", "8"}) {
    auto r = runCli({"decompose", ex.model, ex.polycube, "-o", (out / threads).string(), "-j",
                     threads, "--no-timings", "-r", "40", "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(out / "1")) files.push_back(e.path().filename());
  ASSERT_GT(files.size(), 5u);
  for (const auto& f : files) {
    const std::string one = readText(out / "1" / f);
    EXPECT_EQ(one, readText(out / "2" / f)) << f;
    EXPECT_EQ(one, readText(out / "8" / f)) << f;
  }
}

TEST(Cli, FailedRunsLeaveNoOutput) {
  Example u;
  TempDir out;
  // A bad polycube: the output folder is never created.
  auto r =
      runCli({"decompose", u.model, pairFile("rotated_polycube.obj"), "-o", (out / "x").string()});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_FALSE(fs::exists(out / "x"));
  // An output folder under a regular file.
  writeText(out / "file", "not a folder");
  expectError(runCli({"decompose", u.model, u.polycube, "-o", (out / "file" / "x").string()}),
              {"file"});
  // Nothing but our folder remains: no staging folders.
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(out.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1u);
  // An existing folder keeps its files when a later run fails.
  r = runCli({"decompose", u.model, u.polycube, "-o", (out / "keep").string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string before = readText(out / "keep" / "report.json");
  r = runCli({"decompose", u.model, u.polycube, "-o", (out / "keep").string(), "-r", "-1"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(readText(out / "keep" / "report.json"), before);
}

TEST(Cli, FormatsAndVolumePairs) {
  Example u;
  TempDir out;
  for (const char* format : {"stl", "ply", "3mf"}) {
    auto r = runCli(
        {"decompose", u.model, u.polycube, "-o", (out / format).string(), "-f", format, "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(out / format / (std::string("piece_000.") + format)));
  }
  // A 3MF piece file: one object, the piece's closed triangle surface.
  const auto objects = polyfab::fabrication::read3mf((out / "3mf" / "piece_000.3mf").string());
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].name, "piece_000");
  EXPECT_GE(objects[0].triangles.size(), 12u);
  EXPECT_EQ(readJson(out / "3mf" / "report.json")["pieces"][0]["file"], "piece_000.3mf");
  const std::string tetModel = (u.dir / "u_model.vtk").string(),
                    tetPolycube = (u.dir / "u_polycube.vtk").string();
  auto r = runCli({"decompose", tetModel, tetPolycube, "-o", (out / "tets").string(), "-q",
                   "--interfaces", "planar"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = readJson(out / "tets" / "report.json");
  EXPECT_EQ(j["pair"]["kind"], "tetrahedra");
  EXPECT_EQ(j["totals"]["balls"], 5);
}

TEST(Cli, CherchiCountsAtScaleOne) {
  struct Case {
    const char* dir;
    const char* suffix;
    int pieces, surface, internal;
  };
  const Case cases[] = {{"bunny", "out", 63, 62, 1},
                        {"hand", "out", 26, 26, 0},
                        {"asm", "in", 66, 64, 2},
                        {"asm", "out", 32, 32, 0}};
  int ran = 0;
  for (const auto& c : cases) {
    const std::string base = std::string("cherchi2016/") + c.dir + "/";
    auto m = sharedData(base + "model_" + c.suffix + ".mesh"),
         p = sharedData(base + "polycube_" + c.suffix + ".mesh");
    if (m.empty() || p.empty()) continue;
    ++ran;
    auto r = runCli({"decompose", m.string(), p.string(), "--scale", "1", "--until", "cuboids",
                     "--stats", "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string expected = "pieces " + std::to_string(c.pieces) + " surface " +
                                 std::to_string(c.surface) + " internal " +
                                 std::to_string(c.internal) + " |";
    EXPECT_EQ(r.out.rfind(expected, 0), 0u) << c.dir << " " << c.suffix << ": " << r.out;
  }
  if (ran == 0) GTEST_SKIP() << "../shared/data/cherchi2016 is absent; skipped";
}

// Every shared pair in every cut mode: closed balls whose volumes add up to the model's within 1%,
// and an assembly and exploded view with one skin group per piece.
TEST(Cli, EverySharedPairInEveryModeGivesClosedPiecesThatAddUp) {
  int ran = 0;
  TempDir out;
  for (const auto& p : kSharedPairs) {
    auto m = sharedData(p[0]), c = sharedData(p[1]);
    if (m.empty() || c.empty()) continue;
    ++ran;
    std::size_t paper = 0, local = 0, minimal = 0;
    for (const char* mode : {"paper", "local", "minimal"}) {
      const fs::path dir = out / (std::to_string(ran) + mode);
      auto r =
          runCli({"decompose", m.string(), c.string(), "-o", dir.string(), "--cuts", mode, "-q"});
      ASSERT_EQ(r.exitCode, 0) << p[0] << " " << mode << ": " << r.err;
      const json j = readJson(dir / "report.json");
      const std::size_t cut = j["counts"]["pieces"];
      (std::string(mode) == "paper" ? paper : std::string(mode) == "local" ? local : minimal) = cut;
      // Cut pieces that did not close where the input polycube folds are merged (one entry
      // per piece written, each listing its cuboids).
      const std::size_t n = j["pieces"].size();
      std::size_t merged = 0, cuboids = 0;
      if (j["totals"].contains("exact")) merged = j["totals"]["exact"]["merged_pieces"];
      for (const auto& piece : j["pieces"]) cuboids += piece["cuboids"].size();
      EXPECT_EQ(n + merged, cut) << p[0] << " " << mode;
      EXPECT_EQ(cuboids, cut) << p[0] << " " << mode;
      EXPECT_EQ(j["totals"]["balls"].get<std::size_t>(), n) << p[0] << " " << mode;
      // Exact pieces on every shared pair (auto resampled none of them).
      EXPECT_EQ(j["totals"]["skin"], "exact") << p[0] << " " << mode;
      EXPECT_FALSE(j["totals"].contains("skin_fallback")) << p[0] << " " << mode;
      EXPECT_LT(std::abs(j["totals"]["volume_error"].get<double>()), 0.01) << p[0] << " " << mode;
      for (const char* view : {"pieces.obj", "exploded.obj"}) {
        const std::string text = readText(dir / view);
        // Every piece has a group: piece_NNN (skin) or piece_NNN_interface (an internal piece
        // has only the latter); groups may repeat, interleaved.
        std::set<std::string> named;
        for (std::size_t at = text.find("\ng piece_"); at != std::string::npos;
             at = text.find("\ng piece_", at + 1))
          named.insert(text.substr(at + 3, 9));
        EXPECT_EQ(named.size(), n) << p[0] << " " << view;
        char last[32];
        std::snprintf(last, sizeof last, "\ng piece_%03zu\n", n - 1);
        EXPECT_NE(text.find(last), std::string::npos)
            << p[0] << " " << view << ": no group for the last piece";
      }
    }
    EXPECT_LE(minimal, local) << p[0];
    EXPECT_LE(local, paper) << p[0];
  }
  if (ran == 0) GTEST_SKIP() << "../shared/data is absent; skipped";
}

// --keep-open: the cut pieces as they are (huang2014 kitty: 15, some open where the input
// polycube folds), not merged into closed ones.
TEST(Cli, KeepOpenKeepsTheCutPieces) {
  auto m = sharedData("huang2014/kitty/orig.obj"), c = sharedData("huang2014/kitty/polycube.obj");
  if (m.empty() || c.empty()) GTEST_SKIP() << "../shared/data/huang2014/kitty is absent; skipped";
  TempDir out;
  auto r = runCli({"decompose", m.string(), c.string(), "-o", (out / "cut").string(), "--skin",
                   "exact", "--keep-open", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json cut = readJson(out / "cut" / "report.json");
  EXPECT_EQ(cut["pieces"].size(), cut["counts"]["pieces"].get<std::size_t>());
  EXPECT_EQ(cut["parameters"]["keep_open"], true);
  EXPECT_EQ(cut["totals"]["exact"]["merged_pieces"], 0);
  EXPECT_FALSE(cut["totals"].contains("skin_merge"));
  r = runCli(
      {"decompose", m.string(), c.string(), "-o", (out / "merged").string(), "--skin", "exact"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json merged = readJson(out / "merged" / "report.json");
  EXPECT_EQ(merged["totals"]["balls"].get<std::size_t>(), merged["pieces"].size());
  if (cut["totals"]["balls"] == cut["pieces"].size()) return;  // kitty closes as cut now
  EXPECT_LT(merged["pieces"].size(), cut["pieces"].size());
  EXPECT_NE(r.err.find("give --keep-open"), std::string::npos) << r.err;
}

TEST(Cli, PrinterPlansThePrint) {
  const Example u;
  TempDir out;
  const fs::path dir = out / "plan";
  auto r = runCli({"decompose", u.model, u.polycube, "-o", dir.string(), "--printer", "180x180x180",
                   "--model-size", "300", "--no-timings", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json report = readJson(dir / "report.json");
  ASSERT_TRUE(report.contains("print"));
  const json& print = report["print"];
  EXPECT_EQ(print["printer"]["size_mm"], json::parse("[180, 180, 180]"));
  EXPECT_GE(print["pieces_before"].get<int>(), print["pieces_after"].get<int>());
  EXPECT_LE(print["lower_bound"].get<int>(), print["pieces_after"].get<int>());
  EXPECT_EQ(print["pieces"].size(), print["pieces_after"].get<std::size_t>());
  EXPECT_FALSE(print.contains("milliseconds"));
  EXPECT_TRUE(fs::exists(dir / "pieces.3mf"));
  EXPECT_EQ(print["piece_files"], "assembled");
  for (const auto& piece : print["pieces"])
    EXPECT_TRUE(fs::exists(dir / "print" / (piece["name"].get<std::string>() + ".obj")));
  // Same inputs, same bytes (report and 3MF).
  const fs::path again = out / "again";
  r = runCli({"decompose", u.model, u.polycube, "-o", again.string(), "--printer", "180x180x180",
              "--model-size", "300", "--no-timings", "-q", "-j", "1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readText(dir / "pieces.3mf"), readText(again / "pieces.3mf"));
  // One 3MF per plate, listed in the report, the same bytes on any thread count.
  ASSERT_EQ(print["plate_files"].size(), print["plates"].get<std::size_t>());
  for (const auto& name : print["plate_files"]) {
    EXPECT_TRUE(fs::is_regular_file(dir / name.get<std::string>())) << name;
    EXPECT_EQ(readText(dir / name.get<std::string>()), readText(again / name.get<std::string>()));
  }
  EXPECT_EQ(print["plate_files"][0], "print/plate_01.3mf");
  // --orient: the piece files in print pose, on the bed (z >= 0, touching z = 0).
  const fs::path oriented = out / "oriented";
  r = runCli({"decompose", u.model, u.polycube, "-o", oriented.string(), "--printer", "180x180x180",
              "--model-size", "300", "--orient", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string obj = readText(oriented / "print" / "piece_000.obj");
  double zMin = 1e300;
  for (std::size_t at = obj.find("\nv "); at != std::string::npos; at = obj.find("\nv ", at + 1)) {
    double x, y, z;
    ASSERT_EQ(std::sscanf(obj.c_str() + at + 3, "%lf %lf %lf", &x, &y, &z), 3);
    zMin = std::min(zMin, z);
  }
  EXPECT_NEAR(zMin, 0, 1e-4);
  // Without --printer nothing changes: no print section, no 3MF.
  const fs::path plain = out / "plain";
  r = runCli({"decompose", u.model, u.polycube, "-o", plain.string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(readJson(plain / "report.json").contains("print"));
  EXPECT_FALSE(fs::exists(plain / "pieces.3mf"));
  // The same command again into its own folder (print/ in it) gives the same files; a run
  // without --printer then leaves no print plan of the earlier run, and the user's files alone.
  writeText(dir / "notes.txt", "mine");
  r = runCli({"decompose", u.model, u.polycube, "-o", dir.string(), "--printer", "180x180x180",
              "--model-size", "300", "--no-timings", "-q", "-j", "1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readText(dir / "pieces.3mf"), readText(again / "pieces.3mf"));
  EXPECT_EQ(readText(dir / "report.json"), readText(again / "report.json"));
  EXPECT_EQ(readText(dir / "print" / "plate_01.3mf"), readText(again / "print" / "plate_01.3mf"));
  r = runCli({"decompose", u.model, u.polycube, "-o", dir.string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(readJson(dir / "report.json").contains("print"));
  EXPECT_FALSE(fs::exists(dir / "print"));
  EXPECT_FALSE(fs::exists(dir / "pieces.3mf"));
  EXPECT_EQ(readText(dir / "notes.txt"), "mine");
}

TEST(Cli, BadPrintOptionsGiveOneLine) {
  const Example u;
  TempDir out;
  const std::string o = (out / "x").string();
  expectError(runCli({"decompose", u.model, u.polycube, "-o", o, "--printer", "250x210"}),
              {"printer", "250x210x220"});
  expectError(
      runCli({"decompose", u.model, u.polycube, "-o", o, "--printer", "ender3", "--units", "ft"}),
      {"units", "mm, cm, m, in"});
  expectError(runCli({"decompose", u.model, u.polycube, "-o", o, "--printer", "ender3", "--merge",
                      "loose"}),
              {"merge", "none, box, free"});
  expectError(runCli({"decompose", u.model, u.polycube, "-o", o, "--printer", "ender3",
                      "--clearance", "200"}),
              {"clearance"});
  expectError(runCli({"decompose", u.model, u.polycube, "-o", o, "--printer", "ender3",
                      "--overhang", "120"}),
              {"overhang"});
  EXPECT_FALSE(fs::exists(o));
}

}  // namespace
}  // namespace polyfab::test
