#pragma once

/// How far a synthesized displacement is from the captured one (the paper's Sect. IV-D), plus the
/// two physical errors a user reads more easily: metres and radians.

#include <humsynth/synth/math/dual_quaternion.h>

#include <cstddef>
#include <vector>

namespace humsynth::synth {

/// The paper's ε = ‖Q̃ − P‖₂ over the 8 coefficients. Q and −Q are one displacement, so the
/// data's sign is matched to the solution's first (min over ±P); the paper leaves this implicit.
/// Like any metric on displacements it is not bi-invariant: it depends on where the world origin
/// is (the translation enters through d = ½·t·r).
double PaperError(const DualQuaterniond& solution, const DualQuaterniond& data);

/// Rotation error in radians, in [0, π]: the angle of r_solution* · r_data.
double RotationError(const DualQuaterniond& solution, const DualQuaterniond& data);

/// Position error in metres of the body point `point`: ‖Q̃(point) − P(point)‖, with `point` in the
/// coordinates the displacements act on. For relative displacements D0i (world at the reference)
/// pass the segment's origin at the reference; for absolute poses world ← segment the default 0
/// is the segment origin. Either way the answer does not depend on where the world origin is.
double PositionError(const DualQuaterniond& solution, const DualQuaterniond& data,
                     const Eigen::Vector3d& point = Eigen::Vector3d::Zero());

/// All three errors for one frame.
struct DisplacementError {
  double dq = 0.0;            ///< PaperError
  double position_m = 0.0;    ///< PositionError
  double rotation_rad = 0.0;  ///< RotationError
};
DisplacementError CompareDisplacements(const DualQuaterniond& solution, const DualQuaterniond& data,
                                       const Eigen::Vector3d& point = Eigen::Vector3d::Zero());

/// Root-mean-square and maximum of a series of non-negative errors.
class ErrorStatistics {
 public:
  void Add(double value);
  std::size_t count() const { return count_; }
  /// 0 when empty.
  double Rms() const;
  double max() const { return max_; }

 private:
  std::size_t count_ = 0;
  double sum_squares_ = 0.0;
  double max_ = 0.0;
};

}  // namespace humsynth::synth
