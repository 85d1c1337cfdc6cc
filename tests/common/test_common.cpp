#include "test_common.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <random>
#include <sstream>

namespace polyfab::test {

namespace fs = std::filesystem;

fs::path sharedData(const std::string& relative) {
  fs::path p = fs::path(POLYFAB_SHARED_DATA) / relative;
  std::error_code ec;
  return fs::exists(p, ec) ? p : fs::path();
}

fs::path testData(const std::string& relative) { return fs::path(POLYFAB_TEST_DATA) / relative; }

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "polyfab";
  for (char& c : name)
    if (c == '/') c = '_';
  mPath = fs::temp_directory_path() / ("polyfab-test-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(counter++) + "-" + name);
  fs::remove_all(mPath);
  fs::create_directories(mPath);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::permissions(mPath, fs::perms::owner_all, fs::perm_options::add, ec);
  fs::remove_all(mPath, ec);
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliResult runCli(const std::vector<std::string>& args) {
  TempDir capture;
  const fs::path outPath = capture / "stdout", errPath = capture / "stderr";
  pid_t pid = ::fork();
  if (pid == 0) {
    FILE* o = std::freopen(outPath.c_str(), "w", stdout);
    FILE* e = std::freopen(errPath.c_str(), "w", stderr);
    FILE* i = std::freopen("/dev/null", "r", stdin);
    (void)o, (void)e, (void)i;
    std::vector<char*> argv;
    std::string exe = POLYFAB_CLI;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::_Exit(127);
  }
  CliResult result;
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = readText(outPath);
  result.err = readText(errPath);
  return result;
}

}  // namespace polyfab::test
