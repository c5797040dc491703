#pragma once

/// What a joint's motion could not tell: plain-words statements drawn
/// from a solved joint's hinge ranges, uncertainty and gimbal margin, for skeleton.json's
/// `observability` and the command line.

#include <humsynth/synth/synthesis/joint_synthesis.h>

#include <string>
#include <vector>

namespace humsynth::synth {

/// Thresholds of the statements (radians and metres).
struct ObservabilityThresholds {
  static constexpr double kDegree = 3.14159265358979323846 / 180.0;
  double axis_range_rad = 5.0 * kDegree;      ///< R/T hinge moved less: its axis is undetermined
  double centre_range_rad = 10.0 * kDegree;   ///< T hinge moved less: the centre needs both
  double still_rad = 2.0 * kDegree;           ///< every hinge moved less: determines nothing
  double centre_sigma_m = 5e-3;               ///< centre (S, T) or axis line (R) σ above this
  double axis_sigma_rad = 5.0 * kDegree;      ///< axis direction σ above this
  double gimbal_margin_rad = 10.0 * kDegree;  ///< S: closer than this to gimbal lock
  /// Rigid: the child turns more than this (rms) against the parent. Segment frames from markers
  /// with millimetre noise a decimetre apart wobble well under 1°; 3° is motion a rigid joint
  /// throws away (a trunk twisting 9° rms in level gait, HDM05's 35° going to the floor).
  double rigid_motion_rad = 3.0 * kDegree;
};

/// The statements for one solved joint, in this order: an R joint's centre along its axis (always
/// said: it is never observable); a joint that barely moved (every hinge under `still_rad`, which
/// replaces the per-hinge statements); each R/T hinge that moved under `axis_range_rad`; a T joint
/// with a hinge under `centre_range_rad`; a centre (S, T) or axis line (R) with σ over
/// `centre_sigma_m`; an axis direction with σ over `axis_sigma_rad`; structure directions with no
/// information at all; an S decomposition within `gimbal_margin_rad` of gimbal lock. A rigid joint
/// whose segments turn against each other more than `rigid_motion_rad` (rms) says so and how to
/// let it move.
std::vector<std::string> ObservabilityStatements(const JointSolution& solution,
                                                 const ObservabilityThresholds& thresholds = {});

/// An S joint's statement for a decomposition that came within `margin_rad` of gimbal lock, or
/// empty when that is no nearer than the threshold.
std::string GimbalStatement(double margin_rad, const ObservabilityThresholds& thresholds = {});

}  // namespace humsynth::synth
