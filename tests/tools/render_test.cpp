#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "decompose_folder.h"
#include "test_common.h"

namespace polyfab::test {
namespace {

namespace fs = std::filesystem;

/// PNG width and height from the IHDR chunk of @a path (0, 0 when it is not a PNG).
std::pair<int, int> pngSize(const fs::path& path) {
  const std::string bytes = readText(path);
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    int v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

TEST(RenderCli, DrawsEveryViewOfAFolder) {
  TempDir tmp;
  writeTwoCubeFolder(tmp / "out");
  for (const char* view : {"exploded", "assembled", "polycube", "strip"}) {
    const fs::path png = tmp / (std::string(view) + ".png");
    const CliResult r = runCli({"render", (tmp / "out").string(), "-o", png.string(), "--view",
                                view, "--width", "150", "--height", "90", "--samples", "4"});
    ASSERT_EQ(r.exitCode, 0) << view << ": " << r.err;
    EXPECT_EQ(r.out, png.string() + "\n");
    EXPECT_EQ(pngSize(png), std::make_pair(150, 90)) << view;
  }
}

TEST(RenderCli, CameraOptionsChangeThePicture) {
  TempDir tmp;
  writeTwoCubeFolder(tmp / "out");
  const std::string out = (tmp / "out").string();
  const std::vector<std::string> common = {"--width", "80", "--height", "60", "-q"};
  auto run = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", out, "-o", (tmp / name).string()};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = runCli(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    return readText(tmp / name);
  };
  const std::string a = run("a.png", {});
  EXPECT_EQ(a, run("b.png", {"-j", "1"}));
  EXPECT_NE(a, run("c.png", {"--azimuth", "-60", "--elevation", "40"}));
}

TEST(RenderCli, MissingOrEmptyFolderIsAnInputError) {
  TempDir tmp;
  const std::string png = (tmp / "x.png").string();
  CliResult r = runCli({"render", (tmp / "nowhere").string(), "-o", png});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("polyfab: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  fs::create_directories(tmp / "empty");
  r = runCli({"render", (tmp / "empty").string(), "-o", png});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("is empty"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
}

TEST(RenderCli, BadOptionsAreErrors) {
  TempDir tmp;
  writeTwoCubeFolder(tmp / "out");
  const std::string out = (tmp / "out").string(), png = (tmp / "x.png").string();
  EXPECT_EQ(runCli({"render", out}).exitCode, 2);  // no -o
  CliResult r = runCli({"render", out, "-o", png, "--view", "sideways"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("unknown view 'sideways'"), std::string::npos) << r.err;
  r = runCli({"render", out, "-o", png, "--width", "-5"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  r = runCli({"render", out, "-o", (tmp / "no" / "such" / "x.png").string()});
  EXPECT_EQ(r.exitCode, 1) << r.err;
}

TEST(RenderCli, PolycubeOfADecomposedExample) {
  TempDir tmp;
  ASSERT_EQ(runCli({"example", "u", "-o", (tmp / "u").string(), "--surface-only", "-q"}).exitCode,
            0);
  const CliResult d = runCli({"decompose", (tmp / "u" / "u_model.obj").string(),
                              (tmp / "u" / "u_polycube.obj").string(), "-o",
                              (tmp / "pieces").string(), "--until", "cuboids", "-q"});
  ASSERT_EQ(d.exitCode, 0) << d.err;
  const fs::path png = tmp / "polycube.png";
  const CliResult r = runCli({"render", (tmp / "pieces").string(), "-o", png.string(), "--view",
                              "polycube", "--width", "120", "--height", "100", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(pngSize(png), std::make_pair(120, 100));
}

}  // namespace
}  // namespace polyfab::test
