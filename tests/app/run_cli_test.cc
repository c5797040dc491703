// run, demo and batch as a user runs them: folders that appear whole, exit codes, messages.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/cli_support.h"

namespace {

namespace fs = std::filesystem;
using humsynth::testing::CommandResult;
using humsynth::testing::ExpectBadInput;
using humsynth::testing::RunHumsynth;
using ::testing::HasSubstr;
using ::testing::Not;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path("/tmp") / ("humsynth_run_cli_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Nothing but `expected` in `dir`: no DIR.tmp-<pid> or DIR.old-<pid> left behind.
::testing::AssertionResult OnlyEntries(const fs::path& dir, std::vector<std::string> expected) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    found.push_back(entry.path().filename().string());
  }
  std::sort(found.begin(), found.end());
  std::sort(expected.begin(), expected.end());
  if (found == expected) return ::testing::AssertionSuccess();
  std::string listing;
  for (const std::string& f : found) listing += " " + f;
  return ::testing::AssertionFailure() << dir << " holds:" << listing;
}

TEST(CliRun, EveryCommandHasHelp) {
  for (const char* command :
       {"inspect", "generate", "synth", "replay", "run", "demo", "batch", "self-check"}) {
    SCOPED_TRACE(command);
    const CommandResult run = RunHumsynth(std::string(command) + " --help");
    EXPECT_EQ(run.status, 0);
    EXPECT_THAT(run.output, HasSubstr("Usage:"));
  }
  EXPECT_THAT(RunHumsynth("batch --help").output, HasSubstr("counted from 0"));
  EXPECT_THAT(RunHumsynth("run --help").output, HasSubstr("--feed-forward"));  // replay's
  EXPECT_THAT(RunHumsynth("run --help").output, HasSubstr("--markerset"));     // synth's
}

TEST(CliRun, DemoWritesTheWholeFolderAndSaysWhereTheReportIs) {
  const fs::path root = FreshDir("demo");
  const fs::path dir = root / "demo";
  const CommandResult run = RunHumsynth("demo --frames 120 -o " + dir.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr(dir.string() + "/report.html"));
  EXPECT_THAT(run.output, HasSubstr("mujoco-simulate " + dir.string() + "/scene.xml"));
  EXPECT_THAT(run.output, HasSubstr("arm_l"));
  EXPECT_THAT(run.output, Not(HasSubstr(".tmp-")));  // the user sees the final folder only
  EXPECT_THAT(run.output, Not(HasSubstr("[1/4]")));  // no terminal: no progress lines
  for (const char* file : {"report.html", "run.json", "run.log", "skeleton.json", "avatar.xml",
                           "scene.xml", "tracking.csv", "tracking.json", "performer/capture.c3d"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  EXPECT_THAT(Read(dir / "skeleton.json"), HasSubstr(dir.string() + "/performer/capture.c3d"));
  EXPECT_TRUE(OnlyEntries(root, {"demo"}));
  // A demo is made to be rerun: the folder is replaced, whole.
  ASSERT_EQ(RunHumsynth("demo --frames 60 -o " + dir.string()).status, 0);
  EXPECT_THAT(Read(dir / "run.json"), HasSubstr("\"status\": \"ok\""));
  EXPECT_TRUE(OnlyEntries(root, {"demo"}));
}

TEST(CliRun, RefusesAnExistingFolderUnlessForcedAndLeavesNothingOnBadInput) {
  const fs::path root = FreshDir("run");
  ASSERT_EQ(RunHumsynth("generate --frames 60 -o " + (root / "in").string()).status, 0);
  const std::string capture = (root / "in" / "capture.trc").string();
  const fs::path out = root / "out";
  fs::create_directories(out);
  std::ofstream(out / "mine.txt") << "keep";
  ExpectBadInput("run " + capture + " -o " + out.string(), "pass --force");
  EXPECT_TRUE(fs::exists(out / "mine.txt"));

  const CommandResult forced =
      RunHumsynth("run " + capture + " --force --mode kinematic -o " + out.string());
  ASSERT_EQ(forced.status, 0) << forced.output;
  EXPECT_FALSE(fs::exists(out / "mine.txt"));
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_THAT(Read(out / "tracking.json"), Not(HasSubstr("\"dynamic\"")));  // replay's --mode

  std::ofstream(root / "bad.trc") << "PathFileType\t4\t(X/Y/Z)\tbad.trc\nnot a header\n";
  ExpectBadInput("run " + (root / "bad.trc").string() + " -o " + (root / "bad").string(),
                 "bad.trc");
  ExpectBadInput("run " + (root / "absent.c3d").string() + " -o " + (root / "bad").string(),
                 "absent.c3d");
  ExpectBadInput("run " + capture + " --mode sideways -o " + (root / "bad").string(), "--mode");
  EXPECT_TRUE(OnlyEntries(root, {"in", "out", "bad.trc"}));  // no bad/, no bad.tmp-<pid>/
}

TEST(CliBatch, RunsEachCaptureInItsOwnFolderReportsTheBadOneAndSkipsWhatIsDone) {
  const fs::path root = FreshDir("batch");
  for (const char* seed : {"1", "2"}) {
    ASSERT_EQ(RunHumsynth(std::string("generate --frames 60 --seed ") + seed + " -o " +
                          (root / ("p" + std::string(seed))).string())
                  .status,
              0);
  }
  std::ofstream(root / "broken.c3d") << "this is no C3D file";
  const std::string captures = (root / "p1" / "capture.c3d").string() + " " +
                               (root / "p2" / "capture.trc").string() + " " +
                               (root / "broken.c3d").string() + " " +
                               (root / "p2" / "capture.c3d").string() + ":markerset=cmu";
  const fs::path out = root / "out";
  const CommandResult run =
      RunHumsynth("batch " + captures + " --jobs 2 --mode kinematic -o " + out.string());
  EXPECT_EQ(run.status, 1) << run.output;  // some failed
  EXPECT_THAT(run.output, HasSubstr("2 of 4 captures have a report"));
  const std::string csv = Read(out / "summary.csv");
  // Three captures named capture: their folders take the parent's name, and a counter.
  EXPECT_THAT(csv, HasSubstr("/p1/capture.c3d,p1_capture,ok,,"));
  EXPECT_THAT(csv, HasSubstr("/p2/capture.trc,p2_capture,ok,,"));
  EXPECT_THAT(csv, HasSubstr("broken.c3d,broken,failed,"));
  EXPECT_THAT(csv, HasSubstr("broken.c3d: "));  // the reader's reason, naming the file
  EXPECT_THAT(csv, HasSubstr("p2_capture_2,failed,"));
  EXPECT_THAT(csv, HasSubstr("marker set 'cmu'"));  // the capture's own option was used
  EXPECT_TRUE(fs::exists(out / "p1_capture" / "report.html"));
  EXPECT_FALSE(fs::exists(out / "broken"));
  EXPECT_THAT(Read(out / "index.html"), HasSubstr("<a href=\"p1_capture/report.html\">"));
  // Rerun: the complete ones are skipped, the failed ones tried again.
  const auto stamp = fs::last_write_time(out / "p1_capture" / "run.json");
  const CommandResult again =
      RunHumsynth("batch " + captures + " --jobs 2 --mode kinematic -o " + out.string());
  EXPECT_THAT(again.output, HasSubstr("2 run, 2 already complete, 2 failed"));
  EXPECT_EQ(fs::last_write_time(out / "p1_capture" / "run.json"), stamp);
}

TEST(CliBatch, ShardsSplitTheListByPositionCountedFromZero) {
  const fs::path root = FreshDir("shard");
  ASSERT_EQ(RunHumsynth("generate --frames 60 -o " + (root / "p").string()).status, 0);
  const std::string c3d = (root / "p" / "capture.c3d").string();
  const std::string trc = (root / "p" / "capture.trc").string();
  const fs::path out = root / "out";
  const CommandResult second =
      RunHumsynth("batch " + c3d + " " + trc + " --shard 1/2 --mode kinematic -o " + out.string());
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_THAT(second.output, HasSubstr("1 run, 0 already complete, 0 failed; 1 of 2"));
  const std::string csv = Read(out / "summary.csv");
  EXPECT_THAT(csv, HasSubstr("capture.c3d,p_capture,pending,"));  // shard 0's
  EXPECT_THAT(csv, HasSubstr("capture.trc,p_capture_2,ok,"));
  ExpectBadInput("batch " + c3d + " --shard 2/2 -o " + out.string(), "0 <= I < N");
  ExpectBadInput("batch " + c3d + " --shard half -o " + out.string(), "I/N");
  ExpectBadInput("batch -o " + out.string(), "no captures given");
  ExpectBadInput("batch " + c3d + ":up=w -o " + out.string(), ":up=w");
}

}  // namespace
