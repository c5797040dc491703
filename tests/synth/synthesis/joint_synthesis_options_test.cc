// The words of the joint solver's choices, as --loss and --solver take them.

#include <gtest/gtest.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>

#include <string>

namespace humsynth::synth {
namespace {

std::string MessageOf(void (*parse)()) {
  try {
    parse();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RobustLoss, NamesParseBack) {
  for (const RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    EXPECT_EQ(ParseRobustLoss(RobustLossName(loss), "--loss"), loss);
  }
  EXPECT_EQ(RobustLossName(RobustLoss::kNone), "none");
  EXPECT_EQ(RobustLossName(RobustLoss::kHuber), "huber");
  EXPECT_EQ(RobustLossName(RobustLoss::kCauchy), "cauchy");
  EXPECT_EQ(RobustLossName(JointSynthesisOptions{}.loss), "none");
}

TEST(RobustLoss, AWrongWordGetsTheCommandLinesMessage) {
  EXPECT_EQ(MessageOf([] { ParseRobustLoss("tukey", "--loss"); }),
            "--loss must be none, huber or cauchy, got 'tukey'");
}

TEST(JointSolver, NamesParseBack) {
  for (const JointSolver solver : {JointSolver::kProjected, JointSolver::kBlocks}) {
    EXPECT_EQ(ParseJointSolver(JointSolverName(solver), "--solver"), solver);
  }
  EXPECT_EQ(JointSolverName(JointSolver::kProjected), "projected");
  EXPECT_EQ(JointSolverName(JointSolver::kBlocks), "blocks");
  EXPECT_EQ(JointSolverName(JointSynthesisOptions{}.solver), "projected");
}

TEST(JointSolver, AWrongWordGetsTheCommandLinesMessage) {
  EXPECT_EQ(MessageOf([] { ParseJointSolver("schur", "--solver"); }),
            "--solver must be projected or blocks, got 'schur'");
}

}  // namespace
}  // namespace humsynth::synth
