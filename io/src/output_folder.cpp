#include <polyfab/io/error.h>
#include <polyfab/io/output_folder.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>

namespace polyfab::io {

namespace fs = std::filesystem;

OutputFolder::OutputFolder(fs::path target) : mTarget(std::move(target)) {
  if (mTarget.empty()) throw IoError("no output folder given");
  std::error_code ec;
  if (fs::exists(mTarget, ec) && !fs::is_directory(mTarget, ec))
    throw IoError("output folder " + mTarget.string() + " exists and is not a folder");
  fs::path absolute = fs::absolute(mTarget, ec);
  if (ec) throw IoError("bad output folder " + mTarget.string() + ": " + ec.message());
  absolute = absolute.lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();
  const fs::path parent = absolute.parent_path();
  if (!fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent))
      throw IoError("cannot create the parent folder " + parent.string() + " of " +
                    mTarget.string() + ": " + (ec ? ec.message() : "not a folder") +
                    " (choose a writable output folder)");
  }
  static std::atomic<int> counter{0};
  mTarget = absolute;
  mStage = parent / ("." + absolute.filename().string() + ".polyfab-" + std::to_string(::getpid()) +
                     "-" + std::to_string(counter++));
  fs::create_directory(mStage, ec);
  if (ec)
    throw IoError("cannot write into " + parent.string() + ": " + ec.message() +
                  " (choose a writable output folder)");
}

OutputFolder::~OutputFolder() {
  if (!mCommitted) {
    std::error_code ec;
    fs::remove_all(mStage, ec);
  }
}

std::vector<std::string> OutputFolder::commit(
    const std::function<bool(const std::string&)>& stale) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(mStage, ec))
    names.push_back(entry.path().filename().string());
  if (ec) throw IoError("cannot list " + mStage.string() + ": " + ec.message());
  std::sort(names.begin(), names.end());
  if (!fs::exists(mTarget, ec)) {
    fs::rename(mStage, mTarget, ec);
    if (ec) throw IoError("cannot create " + mTarget.string() + ": " + ec.message());
    mCommitted = true;
    return names;
  }
  // The target's entries that go: those with a staged name and the stale ones, moved aside first
  // (a folder cannot be renamed onto a non-empty one), and back if one of them cannot be.
  std::vector<std::string> retired;
  for (const auto& entry : fs::directory_iterator(mTarget, ec)) {
    const std::string name = entry.path().filename().string();
    if (std::binary_search(names.begin(), names.end(), name) || (stale && stale(name)))
      retired.push_back(name);
  }
  if (ec) throw IoError("cannot list " + mTarget.string() + ": " + ec.message());
  std::sort(retired.begin(), retired.end());
  const fs::path aside = mStage.string() + "-old";
  if (!retired.empty()) {
    fs::create_directory(aside, ec);
    if (ec)
      throw IoError("cannot write into " + aside.parent_path().string() + ": " + ec.message());
  }
  for (std::size_t i = 0; i < retired.size(); ++i) {
    fs::rename(mTarget / retired[i], aside / retired[i], ec);
    if (!ec) continue;
    const std::string why = ec.message();
    for (std::size_t j = 0; j < i; ++j) fs::rename(aside / retired[j], mTarget / retired[j], ec);
    fs::remove(aside, ec);  // only if every entry went back: never lose the earlier run's files
    throw IoError("cannot replace " + (mTarget / retired[i]).string() + ": " + why +
                  " (close what holds it, or choose another output folder)");
  }
  for (const auto& name : names) {
    fs::rename(mStage / name, mTarget / name, ec);
    if (ec) throw IoError("cannot write " + (mTarget / name).string() + ": " + ec.message());
  }
  if (!retired.empty()) fs::remove_all(aside, ec);
  fs::remove_all(mStage, ec);
  mCommitted = true;
  return names;
}

}  // namespace polyfab::io
