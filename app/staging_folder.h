#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace humsynth::app {

/// An output folder that appears whole or not at all: everything is written into a temporary
/// sibling `DIR.tmp-<pid>` and Commit() renames it to DIR (one rename(2) on the same filesystem).
/// Until then DIR is untouched; a staging folder never committed is removed by the destructor,
/// so a failed or interrupted run leaves no half-written DIR. A killed process (Ctrl-C) leaves
/// its `.tmp-<pid>` sibling, never DIR itself; the next run for DIR removes the siblings of
/// processes that are gone.
class StagingFolder {
 public:
  /// Throws InputError when `dir` exists and `replace` is false (saying to pass --force or to
  /// choose another folder), when `dir` exists and is not a folder, when it is named "." or "..",
  /// and, even with `replace`, when it is neither empty nor holds one of `ours` (the files that
  /// show humsynth wrote it): --force replaces an earlier output, never a folder of the user's.
  StagingFolder(std::filesystem::path dir, bool replace,
                const std::vector<std::string>& ours = {"run.json"});
  ~StagingFolder();
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;

  /// Where to write now.
  const std::filesystem::path& path() const { return staging_; }
  /// Where the output appears.
  const std::filesystem::path& target() const { return target_; }

  /// Renames the staging folder to the target, replacing an existing target when allowed (the old
  /// one is moved aside first and removed after, so DIR is never a mixture of the two).
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool replace_;
  bool committed_ = false;
};

}  // namespace humsynth::app
