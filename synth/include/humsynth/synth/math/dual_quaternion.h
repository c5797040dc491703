#pragma once

/// Dual quaternions for rigid displacements: the Clifford algebra C+(P3) of the paper's Sect. II-B.
///
/// Conventions, fixed here once for the whole project:
/// - Quaternions are Hamilton (i·j = k) and rotate vectors as v' = r·v·r*.
/// - The displacement x ↦ R·x + t (rotate by r, then translate by t) is the unit dual quaternion
///   Q = r + ε·½·t·r, with t read as the pure quaternion (0, t).
/// - Products compose like 4x4 matrices: (Q1·Q2)(x) = Q1(Q2(x)); Q2 acts first. The chains of the
///   paper's Eq. (3) and (6) are written in this order.
/// - Coefficient order of vector8() and FromVector8(): [r.w r.x r.y r.z d.w d.x d.y d.z], the
///   paper's s0..s7 of Eq. (2), scalar first as in every file humsynth writes. Eigen stores a
///   quaternion as x,y,z,w in memory, so never copy coefficients raw: use these two functions.
/// - A line with unit direction l through a point p has Plücker coordinates (l, m = p × l), the
///   paper's screw axis S = s + ε·s0 with s0 = c × g.
/// - Q and −Q are the same displacement. Functions that return a displacement parameter
///   (toScrew(), log()) say which of the two they read.
///
/// The class is templated on the scalar only so that Ceres' Jets flow through it; concrete code
/// uses DualQuaterniond. Math functions are called unqualified after `using std::x;` so that
/// argument- dependent lookup picks the Jet overloads.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace humsynth::synth {

template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

/// A dual number a + ε·b (ε² = 0): the value of a dual quaternion's norm.
template <typename Scalar>
struct DualNumber {
  Scalar real;
  Scalar dual;
};

/// An oriented line in Plücker coordinates: unit direction and moment m = p × direction for any
/// point p on the line. Both are in the frame the line is expressed in.
template <typename Scalar>
struct Line {
  Vector3<Scalar> direction;
  Vector3<Scalar> moment;

  /// The line through `point` along `direction` (normalised here).
  static Line ThroughPoint(const Vector3<Scalar>& point, const Vector3<Scalar>& direction) {
    const Vector3<Scalar> unit = direction.normalized();
    return {unit, point.cross(unit)};
  }
  /// The foot of the perpendicular from the origin to the line: direction × moment.
  Vector3<Scalar> pointClosestToOrigin() const { return direction.cross(moment); }
  /// Distance from `point` to the line.
  Scalar distanceTo(const Vector3<Scalar>& point) const {
    return (point.cross(direction) - moment).norm();
  }
};

/// Screw parameters of a displacement: a rotation by `angle` about `axis` and a translation by
/// `translation` along it (Chasles). The paper's dual angle is φ̂ = angle + ε·translation.
template <typename Scalar>
struct Screw {
  Line<Scalar> axis;
  Scalar angle;        ///< radians, in [0, 2π)
  Scalar translation;  ///< metres along axis.direction

  /// translation / angle in m/rad; infinite for a pure translation.
  Scalar pitch() const { return translation / angle; }
};

template <typename Scalar>
class DualQuaternion {
 public:
  using Quaternion = Eigen::Quaternion<Scalar>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Vector8 = Eigen::Matrix<Scalar, 8, 1>;
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  using Isometry = Eigen::Transform<Scalar, 3, Eigen::Isometry>;

  /// The identity displacement.
  DualQuaternion() : real_(Scalar(1), Scalar(0), Scalar(0), Scalar(0)), dual_(Zero()) {}
  /// r + ε·d, taken as given (not normalised).
  DualQuaternion(const Quaternion& real, const Quaternion& dual) : real_(real), dual_(dual) {}

  static DualQuaternion Identity() { return DualQuaternion(); }

  /// From [r.w r.x r.y r.z d.w d.x d.y d.z] (the paper's Eq. (2) order).
  static DualQuaternion FromVector8(const Vector8& v) {
    return DualQuaternion(Quaternion(v[0], v[1], v[2], v[3]), Quaternion(v[4], v[5], v[6], v[7]));
  }

  /// x ↦ R·x + t. `rotation` must be a unit quaternion.
  static DualQuaternion FromRotationTranslation(const Quaternion& rotation,
                                                const Vector3& translation) {
    return DualQuaternion(rotation, Scale(Pure(translation) * rotation, Scalar(0.5)));
  }
  static DualQuaternion FromRotation(const Quaternion& rotation) {
    return DualQuaternion(rotation, Zero());
  }
  static DualQuaternion FromTranslation(const Vector3& translation) {
    return DualQuaternion(Quaternion(Scalar(1), Scalar(0), Scalar(0), Scalar(0)),
                          Pure(translation * Scalar(0.5)));
  }
  static DualQuaternion FromIsometry(const Isometry& pose) {
    return FromRotationTranslation(Quaternion(pose.linear()).normalized(), pose.translation());
  }
  /// From a homogeneous matrix whose upper-left 3x3 block is a rotation (not checked here).
  static DualQuaternion FromMatrix4(const Matrix4& m) {
    const Eigen::Matrix<Scalar, 3, 3> rotation = m.template topLeftCorner<3, 3>();
    return FromRotationTranslation(Quaternion(rotation).normalized(),
                                   m.template topRightCorner<3, 1>());
  }

  /// The paper's Q = cos(φ̂/2) + sin(φ̂/2)·S with φ̂ = angle + ε·translation and S the axis line.
  static DualQuaternion FromScrew(const Screw<Scalar>& screw) {
    using std::cos;
    using std::sin;
    const Scalar half = screw.angle * Scalar(0.5);
    const Scalar half_t = screw.translation * Scalar(0.5);
    const Scalar s = sin(half);
    const Scalar c = cos(half);
    const Vector3& l = screw.axis.direction;
    const Vector3& m = screw.axis.moment;
    const Vector3 real_vec = s * l;
    const Vector3 dual_vec = s * m + (half_t * c) * l;
    return DualQuaternion(Quaternion(c, real_vec.x(), real_vec.y(), real_vec.z()),
                          Quaternion(-half_t * s, dual_vec.x(), dual_vec.y(), dual_vec.z()));
  }

  /// exp(a + ε·b) of the pure dual vector with real part `a` and dual part `b`: the unit dual
  /// quaternion of a screw of angle 2|a| about a.normalized(). Inverse of log(). Smooth at a = 0
  /// (a pure translation by 2b), so it is safe under automatic differentiation.
  static DualQuaternion exp(const Vector6& xi) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const Vector3 a = xi.template head<3>();
    const Vector3 b = xi.template tail<3>();
    const Scalar phi2 = a.squaredNorm();
    const Scalar u = a.dot(b);
    Scalar sinc, c_phi, k;  // sin φ/φ, cos φ, (cos φ − sin φ/φ)/φ²
    if (phi2 < Scalar(1e-8)) {
      // Taylor series; the next terms are below 1e-20, far under double rounding.
      sinc = Scalar(1) - phi2 / Scalar(6) + phi2 * phi2 / Scalar(120);
      c_phi = Scalar(1) - phi2 / Scalar(2) + phi2 * phi2 / Scalar(24);
      k = Scalar(-1) / Scalar(3) + phi2 / Scalar(30);
    } else {
      const Scalar phi = sqrt(phi2);
      sinc = sin(phi) / phi;
      c_phi = cos(phi);
      k = (c_phi - sinc) / phi2;
    }
    const Vector3 real_vec = sinc * a;
    const Vector3 dual_vec = sinc * b + (k * u) * a;
    return DualQuaternion(Quaternion(c_phi, real_vec.x(), real_vec.y(), real_vec.z()),
                          Quaternion(-sinc * u, dual_vec.x(), dual_vec.y(), dual_vec.z()));
  }

  const Quaternion& real() const { return real_; }
  const Quaternion& dual() const { return dual_; }

  Vector8 vector8() const {
    Vector8 v;
    v << real_.w(), real_.x(), real_.y(), real_.z(), dual_.w(), dual_.x(), dual_.y(), dual_.z();
    return v;
  }

  /// (r1 + ε·d1)(r2 + ε·d2) = r1·r2 + ε·(r1·d2 + d1·r2).
  DualQuaternion operator*(const DualQuaternion& o) const {
    return DualQuaternion(real_ * o.real_, Add(real_ * o.dual_, dual_ * o.real_));
  }
  DualQuaternion operator+(const DualQuaternion& o) const {
    return DualQuaternion(Add(real_, o.real_), Add(dual_, o.dual_));
  }
  DualQuaternion operator-(const DualQuaternion& o) const {
    return DualQuaternion(Add(real_, Scale(o.real_, Scalar(-1))),
                          Add(dual_, Scale(o.dual_, Scalar(-1))));
  }
  DualQuaternion operator-() const {
    return DualQuaternion(Scale(real_, Scalar(-1)), Scale(dual_, Scalar(-1)));
  }
  DualQuaternion operator*(const Scalar& s) const {
    return DualQuaternion(Scale(real_, s), Scale(dual_, s));
  }

  /// Quaternion conjugate r* + ε·d*: the inverse of a unit dual quaternion, and the conjugate the
  /// paper uses in Eq. (8)–(9).
  DualQuaternion conjugate() const { return DualQuaternion(real_.conjugate(), dual_.conjugate()); }
  /// Dual-number conjugate r − ε·d.
  DualQuaternion dualConjugate() const { return DualQuaternion(real_, Scale(dual_, Scalar(-1))); }
  /// Both conjugates at once, r* − ε·d*: Q·(1 + ε·p)·Q.combinedConjugate() moves the point p.
  DualQuaternion combinedConjugate() const {
    return DualQuaternion(real_.conjugate(), Scale(dual_.conjugate(), Scalar(-1)));
  }

  /// Q·Q* = |r|² + ε·2⟨r,d⟩, a dual number.
  DualNumber<Scalar> squaredNorm() const {
    return {real_.coeffs().squaredNorm(), Scalar(2) * real_.coeffs().dot(dual_.coeffs())};
  }
  /// The dual-number norm |r| + ε·⟨r,d⟩/|r|; 1 + ε·0 for a unit dual quaternion.
  DualNumber<Scalar> norm() const {
    using std::sqrt;
    const Scalar a = sqrt(real_.coeffs().squaredNorm());
    return {a, real_.coeffs().dot(dual_.coeffs()) / a};
  }
  /// Multiplicative inverse; requires r ≠ 0. Equals conjugate() for a unit dual quaternion.
  DualQuaternion inverse() const {
    const Quaternion r_inv = real_.inverse();
    return DualQuaternion(r_inv, Scale(r_inv * dual_ * r_inv, Scalar(-1)));
  }
  /// Divides by the dual norm, giving |r| = 1 and ⟨r,d⟩ = 0; requires r ≠ 0.
  DualQuaternion normalized() const {
    const DualNumber<Scalar> n = norm();
    const Scalar inv = Scalar(1) / n.real;
    const Quaternion r = Scale(real_, inv);
    const Quaternion d = Add(Scale(dual_, inv), Scale(real_, -n.dual * inv * inv));
    return DualQuaternion(r, d);
  }

  /// The rotation r (unit when the dual quaternion is).
  const Quaternion& rotation() const { return real_; }
  /// The translation t = 2·d·r* (divided by |r|² so it is also right before normalisation).
  Vector3 translation() const {
    return (dual_ * real_.conjugate()).vec() * (Scalar(2) / real_.coeffs().squaredNorm());
  }
  Isometry toIsometry() const {
    Isometry pose = Isometry::Identity();
    pose.linear() = real_.normalized().toRotationMatrix();
    pose.translation() = translation();
    return pose;
  }
  Matrix4 toMatrix4() const { return toIsometry().matrix(); }

  /// R·p + t for a unit dual quaternion.
  Vector3 transformPoint(const Vector3& p) const { return real_ * p + unitTranslation(); }
  /// Moves a line: direction R·l, moment R·m + t × R·l; equals Q·(l + ε·m)·Q*.
  Line<Scalar> transformLine(const Line<Scalar>& line) const {
    const Vector3 l = real_ * line.direction;
    return {l, real_ * line.moment + unitTranslation().cross(l)};
  }

  /// Screw parameters of this unit dual quaternion, read as given (no sign flip), so the angle is
  /// in [0, 2π) and FromScrew(toScrew()) returns *this. A pure translation has angle 0 and its
  /// axis through the origin along the translation; the identity has the x axis. The axis moment
  /// loses accuracy like eps / sin(angle/2) as the angle approaches 0 or 2π.
  Screw<Scalar> toScrew() const {
    using std::atan2;
    using std::cos;
    using std::sqrt;
    const Vector3 v = real_.vec();
    const Scalar s = sqrt(v.squaredNorm());
    const Vector3 t = translation();
    if (s < Scalar(1e-12)) {
      const Scalar length = sqrt(t.squaredNorm());
      const Vector3 direction = length > Scalar(0) ? Vector3(t / length) : Vector3::UnitX();
      // A rotation of 2π (real part −1) is the identity rotation too; keep the sign it carries.
      const Scalar angle = real_.w() < Scalar(0) ? Scalar(2 * M_PI) : Scalar(0);
      return {{direction, Vector3::Zero()}, angle, length};
    }
    const Vector3 l = v / s;
    const Scalar angle = Scalar(2) * atan2(s, real_.w());
    // The slide along the axis is the translation's component along it: stable at any angle.
    const Scalar slide = t.dot(l);
    const Vector3 m = (dual_.vec() - (slide * Scalar(0.5) * cos(angle * Scalar(0.5))) * l) / s;
    return {{l, m}, angle, slide};
  }

  /// The pure dual vector a + ε·b (as [a; b]) with exp(log()) = ±*this, choosing the sign whose
  /// rotation angle is in [0, π]: the shortest screw. Half the dual angle times the axis.
  Vector6 log() const {
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    const bool flip = real_.w() < Scalar(0);
    const Quaternion r = flip ? Scale(real_, Scalar(-1)) : real_;
    const Quaternion d = flip ? Scale(dual_, Scalar(-1)) : dual_;
    const Scalar s2 = r.vec().squaredNorm();
    Scalar phi, sinc, k;
    if (s2 < Scalar(1e-8)) {
      // φ ≈ s here; series in s² of atan2(s, w)/s with w = sqrt(1 − s²), and of sinc and k.
      phi = sqrt(s2) * (Scalar(1) + s2 / Scalar(6));
      const Scalar phi2 = s2 * (Scalar(1) + s2 / Scalar(3));
      sinc = Scalar(1) - phi2 / Scalar(6);
      k = Scalar(-1) / Scalar(3) + phi2 / Scalar(30);
    } else {
      const Scalar s = sqrt(s2);
      phi = atan2(s, r.w());
      sinc = s / phi;
      k = (cos(phi) - sinc) / (phi * phi);
    }
    const Vector3 a = r.vec() / sinc;
    const Scalar u = -d.w() / sinc;
    Vector6 xi;
    xi.template head<3>() = a;
    xi.template tail<3>() = (d.vec() - (k * u) * a) / sinc;
    return xi;
  }

  /// Q^τ = exp(τ·log Q): the same screw, τ times as far.
  DualQuaternion pow(const Scalar& tau) const { return exp(log() * tau); }

  /// Coefficient-wise comparison, relative like Eigen's: ‖a − b‖ ≤ tol·min(‖a‖, ‖b‖).
  bool isApprox(const DualQuaternion& o, const Scalar& tol) const {
    return vector8().isApprox(o.vector8(), tol);
  }
  /// True when *this and o are the same displacement up to tol, either sign.
  bool isApproxDisplacement(const DualQuaternion& o, const Scalar& tol) const {
    return isApprox(o, tol) || isApprox(-o, tol);
  }

  template <typename NewScalar>
  DualQuaternion<NewScalar> cast() const {
    return DualQuaternion<NewScalar>(real_.template cast<NewScalar>(),
                                     dual_.template cast<NewScalar>());
  }

 private:
  // 2·vec(d·r*) written out, for unit r: only the vector part of the product is needed.
  Vector3 unitTranslation() const {
    return Scalar(2) *
           (real_.w() * dual_.vec() - dual_.w() * real_.vec() + real_.vec().cross(dual_.vec()));
  }

  static Quaternion Zero() { return Quaternion(Scalar(0), Scalar(0), Scalar(0), Scalar(0)); }
  static Quaternion Pure(const Vector3& v) { return Quaternion(Scalar(0), v.x(), v.y(), v.z()); }
  static Quaternion Add(const Quaternion& a, const Quaternion& b) {
    return Quaternion(a.coeffs() + b.coeffs());
  }
  static Quaternion Scale(const Quaternion& a, const Scalar& s) {
    return Quaternion(a.coeffs() * s);
  }

  Quaternion real_;
  Quaternion dual_;
};

using DualQuaterniond = DualQuaternion<double>;

/// Screw linear interpolation: Q0·(Q0*·Q1)^τ, the constant-speed screw motion from Q0 (τ = 0) to
/// ±Q1 (τ = 1) along the shorter way. Both must be unit.
template <typename Scalar>
DualQuaternion<Scalar> ScLerp(const DualQuaternion<Scalar>& q0, const DualQuaternion<Scalar>& q1,
                              const Scalar& tau) {
  return q0 * (q0.conjugate() * q1).pow(tau);
}

/// D0i = Di·D0⁻¹: the displacement from the reference configuration D0 to Di, in the fixed frame
/// (the paper's Sect. II-A). Both must be unit.
template <typename Scalar>
DualQuaternion<Scalar> RelativeDisplacement(const DualQuaternion<Scalar>& d_i,
                                            const DualQuaternion<Scalar>& d_0) {
  return d_i * d_0.conjugate();
}

}  // namespace humsynth::synth
