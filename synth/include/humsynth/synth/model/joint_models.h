#pragma once

/// The paper's joints as dual quaternions (Sect. IV-A) and serial chains of them (Eq. (3), (6)).
///
/// Every joint is described by its structural parameters in the fixed (world) frame at the
/// reference configuration: a centre c and unit hinge axes g_k. A hinge is the line through c
/// along g_k, with Plücker moment g_k⁰ = c × g_k. Angles are measured from the reference
/// configuration (the paper's Δθ), in radians, right-handed about the axis.
///
/// The templated functions take any scalar (double or a Ceres Jet) so that the synthesis can
/// differentiate through them.

#include <humsynth/synth/math/dual_quaternion.h>

#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth {

/// R = revolute (1 hinge), T = universal (2 perpendicular hinges through one point), S = spherical
/// (3 mutually perpendicular hinges through one point), rigid = no motion.
enum class JointType { kRevolute, kUniversal, kSpherical, kRigid };

/// Number of hinges: 1, 2, 3 or 0.
int DegreesOfFreedom(JointType type);
/// "R", "T", "S" or "rigid", as in skeleton.json.
std::string_view JointTypeName(JointType type);
/// Inverse of JointTypeName; throws InputError naming `where` for anything else.
JointType ParseJointType(std::string_view name, std::string_view where);

/// R̂(θ) of Sect. IV-A: rotation by θ about the line through c along unit g.
/// Scalar part cos(θ/2); vector sin(θ/2)·g; dual vector sin(θ/2)·(c × g); dual scalar 0.
template <typename T>
DualQuaternion<T> RevoluteDisplacement(const Vector3<T>& c, const Vector3<T>& g, const T& theta) {
  using std::cos;
  using std::sin;
  const T s = sin(theta * T(0.5));
  const Vector3<T> v = s * g;
  const Vector3<T> m = s * c.cross(g);
  return DualQuaternion<T>(Eigen::Quaternion<T>(cos(theta * T(0.5)), v.x(), v.y(), v.z()),
                           Eigen::Quaternion<T>(T(0), m.x(), m.y(), m.z()));
}

/// Any rotation r about the fixed point c, in closed form: r + ε·(0, c × r.vec). Both of the
/// paper's closed forms for T and S have this shape.
template <typename T>
DualQuaternion<T> RotationAboutPoint(const Vector3<T>& c, const Eigen::Quaternion<T>& r) {
  const Vector3<T> m = c.cross(r.vec());
  return DualQuaternion<T>(r, Eigen::Quaternion<T>(T(0), m.x(), m.y(), m.z()));
}

/// T̂(θ1, θ2) = Ĝ1(θ1)·Ĝ2(θ2) in the closed form of Sect. IV-A:
/// vector g1·s1·c2 + g2·c1·s2 + (g1 × g2)·s1·s2, scalar c1·c2, dual vector c × (vector), with
/// s_k = sin(θ_k/2), c_k = cos(θ_k/2). Requires unit g1 ⟂ g2 (the θ1 hinge is nearer the parent).
template <typename T>
DualQuaternion<T> UniversalDisplacement(const Vector3<T>& c, const Vector3<T>& g1,
                                        const Vector3<T>& g2, const T& theta1, const T& theta2) {
  using std::cos;
  using std::sin;
  const T s1 = sin(theta1 * T(0.5)), c1 = cos(theta1 * T(0.5));
  const T s2 = sin(theta2 * T(0.5)), c2 = cos(theta2 * T(0.5));
  const Vector3<T> v = g1 * (s1 * c2) + g2 * (c1 * s2) + g1.cross(g2) * (s1 * s2);
  return RotationAboutPoint(c, Eigen::Quaternion<T>(c1 * c2, v.x(), v.y(), v.z()));
}

/// Ŝ(θ1, θ2, θ3) = Ĝ1(θ1)·Ĝ2(θ2)·Ĝ3(θ3) in the closed form of Sect. IV-A:
/// α1·G1 + α2·G2 + α3·G3 + α4 with
///   α1 = s1c2c3 + c1s2s3,  α2 = c1s2c3 − s1c2s3,  α3 = s1s2c3 + c1c2s3,  α4 = c1c2c3 − s1s2s3.
/// Requires an orthonormal right-handed triad, g3 = g1 × g2 (the α's hold only then).
template <typename T>
DualQuaternion<T> SphericalDisplacement(const Vector3<T>& c, const Vector3<T>& g1,
                                        const Vector3<T>& g2, const Vector3<T>& g3, const T& theta1,
                                        const T& theta2, const T& theta3) {
  using std::cos;
  using std::sin;
  const T s1 = sin(theta1 * T(0.5)), c1 = cos(theta1 * T(0.5));
  const T s2 = sin(theta2 * T(0.5)), c2 = cos(theta2 * T(0.5));
  const T s3 = sin(theta3 * T(0.5)), c3 = cos(theta3 * T(0.5));
  const T a1 = s1 * c2 * c3 + c1 * s2 * s3;
  const T a2 = c1 * s2 * c3 - s1 * c2 * s3;
  const T a3 = s1 * s2 * c3 + c1 * c2 * s3;
  const T a4 = c1 * c2 * c3 - s1 * s2 * s3;
  const Vector3<T> v = g1 * a1 + g2 * a2 + g3 * a3;
  return RotationAboutPoint(c, Eigen::Quaternion<T>(a4, v.x(), v.y(), v.z()));
}

/// The product of hinges through one centre, Ĝ1(θ1)·…·Ĝn(θn), for any axes (the definition the
/// closed forms above are derived from). `axes` and `angles` have the same length.
template <typename T>
DualQuaternion<T> HingeProduct(const Vector3<T>& c, const std::vector<Vector3<T>>& axes,
                               const T* angles) {
  DualQuaternion<T> q = DualQuaternion<T>::Identity();
  for (std::size_t k = 0; k < axes.size(); ++k) q = q * RevoluteDisplacement(c, axes[k], angles[k]);
  return q;
}

/// One joint of a chain: its type, centre and hinge axes in the world frame at the reference
/// configuration. Axes are in hinge order (nearest the parent first); a rigid joint has none.
struct Joint {
  std::string name;
  JointType type = JointType::kRigid;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> axes;

  int Dof() const { return DegreesOfFreedom(type); }

  /// MJCF joint names of the hinges, in order (docs/file-formats.md): the joint's own name for an R
  /// joint,
  /// `<name>_1`, `<name>_2`, … otherwise; none for a rigid joint.
  std::vector<std::string> HingeNames() const;

  /// Throws std::invalid_argument unless the axes count fits the type, the axes are unit, and
  /// they are mutually perpendicular (and right-handed for S), each to within `tol`.
  void Validate(double tol = 1e-9) const;

  /// The joint's displacement from the reference configuration at `angles` (dof() values), by the
  /// closed forms R̂, T̂, Ŝ of Sect. IV-A.
  DualQuaterniond Displacement(const double* angles) const;
};

/// A serial chain from a base segment, the paper's Eq. (6): Q_chain = Ĝ·Ĵ1·Ĵ2·…
struct Chain {
  std::string name;
  std::vector<Joint> joints;

  int Dof() const;
};

/// The displacement of every link of `chain` from the reference configuration, Eq. (3) and (6):
/// link k moves by base·Ĵ1(θ)·…·Ĵk(θ), with `base` the chain base's relative displacement Ĝ^i.
/// `angles` holds chain.Dof() values, joint by joint, hinge by hinge. Throws std::invalid_argument
/// when the count is wrong.
std::vector<DualQuaterniond> LinkDisplacements(const Chain& chain, const DualQuaterniond& base,
                                               const std::vector<double>& angles);

}  // namespace humsynth::synth
