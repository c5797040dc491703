#pragma once

// Running the humsynth program as a user does, for the CLI suites: exit status and output.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace humsynth::testing {

struct CommandResult {
  int status;
  std::string output;  // stdout and stderr together
};

inline CommandResult RunHumsynth(const std::string& args) {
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

// Bad input or usage: exit status 2 and a message that says `says`.
inline void ExpectBadInput(const std::string& args, const std::string& says) {
  SCOPED_TRACE("humsynth " + args);
  const CommandResult run = RunHumsynth(args);
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.output, ::testing::HasSubstr(says));
}

}  // namespace humsynth::testing
