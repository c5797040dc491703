#pragma once

/// Fixed chains with adult proportions, for self-checks, benchmarks and tests that need a
/// realistic S-T-R chain without a capture. World frame Z up, the body facing +X, its left
/// towards +Y, standing with the arms hanging (the reference configuration).

#include <humsynth/synth/model/joint_models.h>

namespace humsynth::synth {

/// Left arm: shoulder (S) → elbow (T: flexion, then pronation about the forearm) → wrist (R),
/// with the axes tilted a few degrees off the anatomical planes, as real joints are.
Chain ExampleLeftArm();

/// Left leg: hip (S) → knee (T: flexion, then axial rotation) → ankle (R).
Chain ExampleLeftLeg();

}  // namespace humsynth::synth
