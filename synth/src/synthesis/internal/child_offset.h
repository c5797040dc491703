#pragma once

// The child's constant offset K of JointSynthesisOptions::child_offset, as the fit parametrises
// it: a translation and only the part of a turn that the joint's angles cannot absorb.

#include <ceres/manifold.h>
#include <ceres/rotation.h>
#include <humsynth/synth/model/joint_models.h>

#include <Eigen/Core>
#include <array>

namespace humsynth::synth::internal {

/// K (local coordinates) from the rotation vector ω it turns by and its translation k[3..5].
/// Only the part of the turn the angles cannot absorb is kept (see OffsetRotation): the rest
/// would be a gauge freedom that lets the axes drift, e.g. a T joint's turn of K about g1 trades
/// one for one against g2 turning about g1.
template <typename T>
DualQuaternion<T> Offset(const Vector3<T>& omega, const T* k) {
  T q[4];
  ceres::AngleAxisToQuaternion(omega.data(), q);
  return DualQuaternion<T>::FromRotationTranslation(Eigen::Quaternion<T>(q[0], q[1], q[2], q[3]),
                                                    Vector3<T>(k[3], k[4], k[5]));
}

/// The observable part of the offset's turn, with no parameter that does nothing (which would
/// leave LM crawling along a flat valley): none for S (any turn about the centre is a change of
/// the angles), k[0] about g1 × g2 for T, k[0]·u + k[1]·v across the axis g for R, with u ⟂ v a
/// fixed basis across the starting axis (projected, as g moves a little during the fit).
/// The unused parameters are held constant (OffsetManifold).
template <typename T>
Vector3<T> OffsetRotation(JointType type, const T* k, const Vector3<T>& g1, const Vector3<T>& g2,
                          const std::array<Eigen::Vector3d, 2>& across) {
  switch (type) {
    case JointType::kUniversal:
      return g1.cross(g2) * k[0];
    case JointType::kRevolute: {
      const Vector3<T> omega = across[0].cast<T>() * k[0] + across[1].cast<T>() * k[1];
      return omega - g1 * g1.dot(omega);
    }
    default:
      return Vector3<T>::Zero();
  }
}

/// The offset's parameters that OffsetRotation uses: the translation always, 0, 1 or 2 turns.
/// (The caller's problem takes ownership.)
ceres::Manifold* OffsetManifold(JointType type);

}  // namespace humsynth::synth::internal
