// Outputs appear whole or not at all.

#include "staging_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/base/input_error.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

namespace humsynth::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("staging_folder_test_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(StagingFolder, NothingAppearsUntilCommitAndEverythingAfter) {
  const fs::path dir = FreshDir("commit");
  {
    StagingFolder staging(dir, false);
    EXPECT_NE(staging.path(), dir);
    EXPECT_EQ(staging.path().parent_path(), dir.parent_path());  // a sibling: rename(2) works
    synth::WriteFileAtomically((staging.path() / "report.html").string(), "<html/>");
    EXPECT_FALSE(fs::exists(dir));
    staging.Commit();
    EXPECT_FALSE(fs::exists(staging.path()));
  }
  EXPECT_TRUE(fs::exists(dir / "report.html"));
}

TEST(StagingFolder, AFailedRunLeavesNeitherFolderNorStaging) {
  const fs::path dir = FreshDir("failed");
  fs::path staged;
  try {
    StagingFolder staging(dir, false);
    staged = staging.path();
    synth::WriteFileAtomically((staging.path() / "skeleton.json").string(), "{}");
    throw std::runtime_error("synthesis failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(staged));
}

// A pid no process has: a child that has exited and been waited for (pids are reused only after
// the kernel has cycled through the rest of the range).
pid_t DeadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

TEST(StagingFolder, AKilledRunsLeftoverIsRemovedByTheNextRunAndALiveOnesIsNot) {
  const fs::path dir = FreshDir("stale");
  const fs::path dead = dir.string() + ".tmp-" + std::to_string(DeadPid());
  const fs::path live = dir.string() + ".tmp-" + std::to_string(getppid());
  const fs::path other = dir.string() + ".tmp-notes";
  for (const fs::path& p : {dead, live, other}) {
    fs::remove_all(p);
    fs::create_directories(p);
    synth::WriteFileAtomically((p / "skeleton.json").string(), "{}");
  }
  {
    StagingFolder staging(dir, false);
    EXPECT_FALSE(fs::exists(dead));
    EXPECT_TRUE(fs::exists(live / "skeleton.json"));
    EXPECT_TRUE(fs::exists(other / "skeleton.json"));
  }
  fs::remove_all(live);
  fs::remove_all(other);
}

TEST(StagingFolder, AnExistingFolderNeedsForceAndIsThenReplacedWhole) {
  const fs::path dir = FreshDir("force");
  fs::create_directories(dir);
  synth::WriteFileAtomically((dir / "run.json").string(), "{}");  // an earlier run's
  synth::WriteFileAtomically((dir / "old.txt").string(), "old");
  try {
    StagingFolder refused(dir, false);
    ADD_FAILURE() << "an existing folder was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--force"));
    EXPECT_THAT(e.what(), HasSubstr(dir.string()));
  }
  EXPECT_TRUE(fs::exists(dir / "old.txt"));  // refused before touching anything
  StagingFolder staging(dir / "", true);     // a trailing slash names the same folder
  synth::WriteFileAtomically((staging.path() / "new.txt").string(), "new");
  staging.Commit();
  EXPECT_TRUE(fs::exists(dir / "new.txt"));
  EXPECT_FALSE(fs::exists(dir / "old.txt"));  // replaced, not merged
}

TEST(StagingFolder, ForceNeverReplacesAFolderHumsynthDidNotWrite) {
  const fs::path dir = FreshDir("users");
  fs::create_directories(dir);
  synth::WriteFileAtomically((dir / "thesis.tex").string(), "years of work");
  try {
    StagingFolder refused(dir, true);
    ADD_FAILURE() << "a user's folder was accepted for replacing";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds no run.json"));
  }
  EXPECT_TRUE(fs::exists(dir / "thesis.tex"));
  EXPECT_NO_THROW(StagingFolder(dir, true, {"run.json", "thesis.tex"}));  // the caller's marks
  fs::remove(dir / "thesis.tex");
  EXPECT_NO_THROW(StagingFolder(dir, true));  // an empty folder is fine
  EXPECT_THROW(StagingFolder(".", true), InputError);
  EXPECT_THROW(StagingFolder("out/..", true), InputError);
}

}  // namespace
}  // namespace humsynth::app
