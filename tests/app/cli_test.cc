// The humsynth program as a user runs it: exit codes and what it prints.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

using ::testing::HasSubstr;

struct CommandResult {
  int status;
  std::string output;  // stdout and stderr together
};

CommandResult RunHumsynth(const std::string& args) {
  const std::string command = std::string(HUMSYNTH_BINARY) + " " + args + " 2>&1 < /dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  CommandResult run{-1, ""};
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
  const int raw = pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return run;
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const CommandResult run = RunHumsynth("--version");
  EXPECT_EQ(run.status, 0);
  EXPECT_EQ(run.output, std::string("humsynth ") + HUMSYNTH_VERSION + "\n");
}

TEST(Cli, SelfCheckPassesAndShowsTheJoints) {
  const CommandResult run = RunHumsynth("self-check");
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("self-check passed"));
  for (const char* joint : {"shoulder_l", "elbow_l", "wrist_l", "hip_l", "knee_l", "ankle_l"}) {
    EXPECT_THAT(run.output, HasSubstr(joint));
  }
  EXPECT_THAT(run.output, HasSubstr("S-T-R chain"));
}

TEST(Cli, UnknownCommandIsAUsageError) {
  const CommandResult run = RunHumsynth("frobnicate");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.output, HasSubstr("frobnicate"));
}

TEST(Cli, HelpListsTheCommands) {
  const CommandResult run = RunHumsynth("--help");
  EXPECT_EQ(run.status, 0);
  EXPECT_THAT(run.output, HasSubstr("self-check"));
}

}  // namespace
