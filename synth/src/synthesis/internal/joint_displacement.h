#pragma once

// A joint's displacement at angles of any scalar type (double or a Ceres Jet), for the small
// Gauss–Newton solves that differentiate in the angles only (structure held constant).

#include <humsynth/synth/model/joint_models.h>

namespace humsynth::synth::internal {

template <typename T>
DualQuaternion<T> DisplacementAt(const Joint& joint, const T* theta) {
  const Vector3<T> c = joint.center.cast<T>();
  switch (joint.type) {
    case JointType::kRevolute:
      return RevoluteDisplacement(c, Vector3<T>(joint.axes[0].cast<T>()), theta[0]);
    case JointType::kUniversal:
      return UniversalDisplacement(c, Vector3<T>(joint.axes[0].cast<T>()),
                                   Vector3<T>(joint.axes[1].cast<T>()), theta[0], theta[1]);
    case JointType::kSpherical:
      return SphericalDisplacement(
          c, Vector3<T>(joint.axes[0].cast<T>()), Vector3<T>(joint.axes[1].cast<T>()),
          Vector3<T>(joint.axes[2].cast<T>()), theta[0], theta[1], theta[2]);
    case JointType::kRigid:
      break;
  }
  return DualQuaternion<T>::Identity();
}

}  // namespace humsynth::synth::internal
