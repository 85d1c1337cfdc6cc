#pragma once
/// @file output_folder.h
/// @brief All-or-nothing output: files are written into a staging folder beside the target and
///        moved into it only on commit(), so a failed run leaves no partial output.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace polyfab::io {

class OutputFolder {
 public:
  /// Missing parent folders are created.
  /// @throw IoError when the target exists and is not a folder, or the staging folder cannot be
  ///        created beside it (an unwritable parent, or a parent path through a regular file).
  explicit OutputFolder(std::filesystem::path target);
  /// Removes the staging folder unless commit() succeeded.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Where to write the file @a name (inside the staging folder).
  std::filesystem::path file(const std::string& name) const { return mStage / name; }
  const std::filesystem::path& target() const { return mTarget; }
  const std::filesystem::path& staging() const { return mStage; }

  /// Move every staged file into the target folder (created if missing: then the whole staging
  /// folder is renamed in one step). Returns the file names, sorted.
  ///
  /// An existing target keeps its other entries, except those @a stale names (an earlier run's
  /// outputs that this one did not write, e.g. piece files past this run's count), which are
  /// removed. Entries of the target with a staged name are replaced, folders too (an earlier
  /// run's print/). Replaced and stale entries are first moved aside together; if one cannot be,
  /// the target is left as it was.
  /// @throw IoError when an entry cannot be moved.
  std::vector<std::string> commit(const std::function<bool(const std::string&)>& stale = {});

 private:
  std::filesystem::path mTarget;
  std::filesystem::path mStage;
  bool mCommitted = false;
};

}  // namespace polyfab::io
