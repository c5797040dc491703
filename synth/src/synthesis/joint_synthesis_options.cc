// The words of JointSynthesisOptions' choices (joint_synthesis.h), as the command line takes them.

#include <humsynth/synth/synthesis/joint_synthesis.h>

#include "base/internal/enum_words.h"

namespace humsynth::synth {
namespace {

constexpr internal::EnumWords<RobustLoss, 3> kLossWords = {
    {{RobustLoss::kNone, "none"}, {RobustLoss::kHuber, "huber"}, {RobustLoss::kCauchy, "cauchy"}}};
constexpr internal::EnumWords<JointSolver, 2> kSolverWords = {
    {{JointSolver::kProjected, "projected"}, {JointSolver::kBlocks, "blocks"}}};

}  // namespace

std::string_view RobustLossName(RobustLoss loss) { return internal::WordOf(loss, kLossWords); }

RobustLoss ParseRobustLoss(std::string_view name, std::string_view where) {
  return internal::ValueOf(name, where, kLossWords);
}

std::string_view JointSolverName(JointSolver solver) {
  return internal::WordOf(solver, kSolverWords);
}

JointSolver ParseJointSolver(std::string_view name, std::string_view where) {
  return internal::ValueOf(name, where, kSolverWords);
}

}  // namespace humsynth::synth
