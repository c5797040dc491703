#pragma once

#include <ostream>

namespace humsynth::app {

/// `humsynth self-check`: composes the paper's joints (Sect. IV-A) along an S-T-R arm and leg,
/// checks each closed form against the product of its hinges and the whole chain (Eq. (6))
/// against MuJoCo's kinematics of the exported MJCF, and prints what it composed. Returns the exit
/// status: 0 when every difference is within tolerance, 1 otherwise.
int RunSelfCheck(std::ostream& out);

}  // namespace humsynth::app
