#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "test_common.h"

namespace polyfab::test {
namespace {

namespace fs = std::filesystem;

TEST(ExampleCli, WritesTheSurfaceAndVolumePairs) {
  TempDir tmp;
  const fs::path out = tmp / "nested" / "u";
  const CliResult r = runCli({"example", "u", "-o", out.string(), "--refine", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* file : {"u_model.obj", "u_polycube.obj", "u_model.vtk", "u_polycube.vtk"}) {
    EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
    EXPECT_GT(fs::file_size(out / file), 0u) << file;
    EXPECT_NE(r.out.find((out / file).string()), std::string::npos) << r.out;
  }
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4);
}

TEST(ExampleCli, RandomSeedStemAndSurfaceOnlyAndQuiet) {
  TempDir tmp;
  const CliResult r =
      runCli({"example", "random:7", "-o", tmp.path().string(), "--surface-only", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(fs::is_regular_file(tmp / "random-7_model.obj"));
  EXPECT_TRUE(fs::is_regular_file(tmp / "random-7_polycube.obj"));
  EXPECT_FALSE(fs::exists(tmp / "random-7_model.vtk"));
}

TEST(ExampleCli, VolumeOnly) {
  TempDir tmp;
  const CliResult r = runCli({"example", "stairs", "-o", tmp.path().string(), "--volume"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(tmp / "stairs_model.vtk"));
  EXPECT_TRUE(fs::is_regular_file(tmp / "stairs_polycube.vtk"));
  EXPECT_FALSE(fs::exists(tmp / "stairs_model.obj"));
}

TEST(ExampleCli, UnknownNameIsAnInputError) {
  TempDir tmp;
  const CliResult r = runCli({"example", "teapot", "-o", tmp.path().string()});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("teapot"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cubespike"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(ExampleCli, UsageErrors) {
  TempDir tmp;
  EXPECT_EQ(runCli({"example", "u"}).exitCode, 2);                        // no -o
  EXPECT_EQ(runCli({"example", "-o", tmp.path().string()}).exitCode, 2);  // no name
  EXPECT_EQ(
      runCli({"example", "u", "-o", tmp.path().string(), "--volume", "--surface-only"}).exitCode,
      2);
  EXPECT_EQ(runCli({"example", "u", "-o", tmp.path().string(), "--refine", "x"}).exitCode, 2);
}

TEST(ExampleCli, BadRefineIsAnInputError) {
  TempDir tmp;
  const CliResult r = runCli({"example", "u", "-o", tmp.path().string(), "--refine", "0"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("refine"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace polyfab::test
