#pragma once
// Shared helpers for the test suites: data paths, temporary folders, running the CLI.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace polyfab::test {

/// Path of a file under ../shared/data, or an empty path when it is absent.
std::filesystem::path sharedData(const std::string& relative);

/// Path of one of our own small files under tests/data.
std::filesystem::path testData(const std::string& relative);

/// A fresh, empty folder for this test (removed when the object dies).
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return mPath; }
  std::filesystem::path operator/(const std::string& name) const { return mPath / name; }

 private:
  std::filesystem::path mPath;
};

/// Write text to a file (for handwritten malformed inputs).
void writeText(const std::filesystem::path& path, const std::string& text);
std::string readText(const std::filesystem::path& path);

struct CliResult {
  int exitCode = -1;
  std::string out;
  std::string err;
};

/// Run the polyfab executable with arguments (no shell), capturing stdout and stderr.
CliResult runCli(const std::vector<std::string>& args);

}  // namespace polyfab::test

/// Skip the current test with a message when a shared data file is absent.
#define POLYFAB_SHARED_OR_SKIP(var, relative)                              \
  const std::filesystem::path var = ::polyfab::test::sharedData(relative); \
  if (var.empty()) GTEST_SKIP() << "../shared/data/" << relative << " is absent; skipped"
