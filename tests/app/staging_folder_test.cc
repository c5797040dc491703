// Outputs appear whole or not at all.

#include "staging_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/atomic_file.h>
#include <humsynth/synth/input_error.h>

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
