#include "staging_folder.h"

#include <humsynth/synth/base/input_error.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>

namespace humsynth::app {
namespace fs = std::filesystem;

namespace {

fs::path Sibling(const fs::path& dir, const std::string& suffix) {
  fs::path clean = dir;
  if (!clean.has_filename()) clean = clean.parent_path();  // "out/" names the folder "out"
  return clean.parent_path() / (clean.filename().string() + suffix);
}

// Removes `target`'s staging siblings `NAME.tmp-<pid>` whose process is gone: what a run killed
// before its destructor could run (Ctrl-C, kill) leaves. A live process's staging folder, and
// anything not named exactly so, is left alone.
void RemoveStaleStaging(const fs::path& target) {
  const std::string prefix = target.filename().string() + ".tmp-";
  std::error_code ec;
  fs::directory_iterator it(target.parent_path().empty() ? fs::path(".") : target.parent_path(),
                            ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid <= 0 || kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
}

}  // namespace

StagingFolder::StagingFolder(fs::path dir, bool replace, const std::vector<std::string>& ours)
    : replace_(replace) {
  if (!dir.has_filename()) dir = dir.parent_path();
  target_ = dir;
  const std::string name = target_.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw InputError("-o " + target_.string() + ": name the output folder itself, e.g. out/trial");
  }
  if (fs::exists(target_)) {
    if (!fs::is_directory(target_)) {
      throw InputError(target_.string() + ": exists and is not a folder; choose another -o");
    }
    if (!replace_) {
      throw InputError(target_.string() +
                       ": already exists; pass --force to replace it, or choose another -o");
    }
    bool written_by_us = fs::is_empty(target_);
    for (const std::string& file : ours) written_by_us |= fs::exists(target_ / file);
    if (!written_by_us) {
      throw InputError(target_.string() + ": exists and holds no " + ours.front() +
                       ", so humsynth did not write it; it replaces only its own outputs: remove "
                       "the folder yourself or choose another -o");
    }
  }
  RemoveStaleStaging(target_);
  staging_ = Sibling(target_, ".tmp-" + std::to_string(getpid()));
  std::error_code ec;
  fs::remove_all(staging_, ec);  // a leftover of an earlier process that had our pid
  fs::create_directories(staging_, ec);
  if (ec) {
    throw std::runtime_error(staging_.string() + ": cannot create the folder: " + ec.message());
  }
}

StagingFolder::~StagingFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagingFolder::Commit() {
  std::error_code ec;
  fs::path aside;
  if (fs::exists(target_)) {
    if (!replace_) throw InputError(target_.string() + ": appeared while running; not replaced");
    aside = Sibling(target_, ".old-" + std::to_string(getpid()));
    fs::remove_all(aside, ec);
    fs::rename(target_, aside, ec);
    if (ec) throw std::runtime_error(target_.string() + ": cannot move aside: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    const std::string why = ec.message();
    if (!aside.empty()) fs::rename(aside, target_, ec);  // put the old output back
    throw std::runtime_error(staging_.string() + ": cannot rename to " + target_.string() + ": " +
                             why);
  }
  committed_ = true;
  if (!aside.empty()) fs::remove_all(aside, ec);
}

}  // namespace humsynth::app
