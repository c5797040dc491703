#include "synthesis/internal/joint_residual.h"

#include <array>
#include <cmath>
#include <type_traits>

namespace humsynth::synth::internal {
namespace {

using Quat = Eigen::Quaterniond;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Quat Pure(const Vector3d& v) { return Quat(0, v.x(), v.y(), v.z()); }

Matrix3d Cross(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Right multiplication by q as a matrix on (w, x, y, z): a·q = RightProduct(q)·a.
Eigen::Matrix4d RightProduct(const Quat& q) {
  Eigen::Matrix4d m;
  m << q.w(), -q.x(), -q.y(), -q.z(),  //
      q.x(), q.w(), q.z(), -q.y(),     //
      q.y(), -q.z(), q.w(), q.x(),     //
      q.z(), q.y(), -q.x(), q.w();
  return m;
}

// r ↦ W·(J·K') for J = (r, (0, p × r_v)) and K' = (real, dual): (r·real, W·(J_dual·real + r·dual)).
Eigen::Matrix<double, 8, 4> OfR(const Quat& real, const Quat& dual, const Matrix3d& point_cross,
                                double w) {
  const Eigen::Matrix4d right = RightProduct(real);
  Eigen::Matrix<double, 8, 4> m;
  m.topRows<4>() = right;
  m.bottomRows<4>() = w * RightProduct(dual);
  m.bottomRightCorner<4, 3>() += w * right.rightCols<3>() * point_cross;
  return m;
}

// ceres::AngleAxisToQuaternion and its derivative (rows w, x, y, z), including its branch at 0.
void TurnQuaternion(const Vector3d& omega, Quat* q, Eigen::Matrix<double, 4, 3>* dq) {
  const double theta2 = omega.squaredNorm();
  if (theta2 > 0) {
    const double theta = std::sqrt(theta2), half = 0.5 * theta;
    const double s = std::sin(half), c = std::cos(half);
    const double k = s / theta;
    const double dk = (0.5 * c * theta - s) / theta2;  // dk/dθ
    *q = Quat(c, k * omega.x(), k * omega.y(), k * omega.z());
    dq->row(0) = -0.5 * k * omega.transpose();
    dq->bottomRows<3>() = k * Matrix3d::Identity() + omega * (dk / theta) * omega.transpose();
  } else {
    *q = Quat(1, 0.5 * omega.x(), 0.5 * omega.y(), 0.5 * omega.z());
    dq->row(0).setZero();
    dq->bottomRows<3>() = 0.5 * Matrix3d::Identity();
  }
}

// ceres::UnitQuaternionRotatePoint, g = a + 2w(v×a) + 2v×(v×a), and ∂g/∂(w, x, y, z).
Vector3d RotatePoint(const double* q, const Vector3d& a, Eigen::Matrix<double, 3, 4>* dg) {
  const double w = q[0];
  const Vector3d v(q[1], q[2], q[3]);
  const Vector3d va = v.cross(a);
  if (dg) {
    dg->col(0) = 2 * va;
    dg->rightCols<3>() = -2 * w * Cross(a) + 2 * (v.dot(a) * Matrix3d::Identity() +
                                                  v * a.transpose() - 2 * a * v.transpose());
  }
  return a + 2 * w * va + 2 * v.cross(va);
}

}  // namespace

int StructureAmbientSize(JointType type) {
  switch (type) {
    case JointType::kSpherical:
      return 3;
    case JointType::kUniversal:
      return 7;
    case JointType::kRevolute:
      return 6;
    case JointType::kRigid:
      break;
  }
  return 0;
}

PreparedJoint PrepareJoint(const JointParameters& p) {
  PreparedJoint out;
  out.type = p.type;
  out.dual_weight = p.dual_weight;
  const double w = p.dual_weight;
  const Vector3d point(p.centre[0], p.centre[1], p.centre[2]);
  Vector3d omega = Vector3d::Zero();
  switch (p.type) {
    case JointType::kSpherical:
      for (int k = 0; k < 3; ++k) out.axes.col(k) = p.axes[k];
      break;
    case JointType::kUniversal:
      out.axes.col(0) = RotatePoint(p.rotation, p.axes[0], &out.dg1);
      out.axes.col(1) = RotatePoint(p.rotation, p.axes[1], &out.dg2);
      out.axes.col(2) = out.axes.col(0).cross(out.axes.col(1));
      omega = out.axes.col(2) * p.offset[0];
      break;
    case JointType::kRevolute: {
      out.axes.col(0) = Vector3d(p.centre[3], p.centre[4], p.centre[5]);
      const Vector3d across = p.across[0] * p.offset[0] + p.across[1] * p.offset[1];
      omega = across - out.axes.col(0) * out.axes.col(0).dot(across);
      break;
    }
    case JointType::kRigid:
      break;
  }
  Quat kq;
  Eigen::Matrix<double, 4, 3> dkq;
  TurnQuaternion(omega, &kq, &dkq);
  const Quat half_t = Pure(0.5 * Vector3d(p.offset[3], p.offset[4], p.offset[5]));
  const Matrix3d point_cross = Cross(point);
  out.of_r = OfR(kq, half_t * kq, point_cross, w);
  out.model.col(0) = out.of_r.col(0);
  out.model.rightCols<3>() = out.of_r.rightCols<3>() * out.axes;
  out.point_move = w * RightProduct(kq).rightCols<3>();
  for (int i = 0; i < 3; ++i) {
    out.translation.middleRows<4>(4 * i) = w * RightProduct(Pure(0.5 * Vector3d::Unit(i)) * kq);
  }
  // How the structure's ambient parameters turn K: dq(ω)/dω · dω/d(parameter), per column;
  // K' = (dq, ½(0, t)·dq).
  auto add_turn = [&](int column, const Vector3d& d_omega) {
    const Eigen::Vector4d d = dkq * d_omega;
    const Quat dq(d[0], d[1], d[2], d[3]);
    out.turns[out.turn_count++] = {column, OfR(dq, half_t * dq, point_cross, w)};
  };
  const int offset_column = StructureAmbientSize(p.type);
  if (p.type == JointType::kUniversal) {
    const Vector3d g1 = out.axes.col(0), g2 = out.axes.col(1);
    for (int j = 0; j < 4; ++j) {
      add_turn(3 + j, p.offset[0] * (out.dg1.col(j).cross(g2) + g1.cross(out.dg2.col(j))));
    }
    add_turn(offset_column, out.axes.col(2));
  } else if (p.type == JointType::kRevolute) {
    const Vector3d d = out.axes.col(0);
    const Vector3d turn_w = p.across[0] * p.offset[0] + p.across[1] * p.offset[1];
    const Matrix3d domega_dd = -(d.dot(turn_w) * Matrix3d::Identity() + d * turn_w.transpose());
    for (int i = 0; i < 3; ++i) add_turn(3 + i, domega_dd.col(i));
    for (int k = 0; k < 2; ++k) add_turn(offset_column + k, p.across[k] - d * d.dot(p.across[k]));
  }
  return out;
}

namespace {

// The hinge coefficients β (rows w, 1, 2, 3) of r (column 0) and of ∂r/∂θ_k (column 1 + k),
// from s_k = sin(θ_k/2), c_k = cos(θ_k/2). ∂/∂θ_k replaces s_k by ½c_k and c_k by −½s_k.
template <int Dof>
Eigen::Matrix<double, 4, Dof + 1> HingeCoefficients(const double* s, const double* c) {
  Eigen::Matrix<double, 4, Dof + 1> b;
  if constexpr (Dof == 3) {
    const double a1 = s[0] * c[1] * c[2] + c[0] * s[1] * s[2];
    const double a2 = c[0] * s[1] * c[2] - s[0] * c[1] * s[2];
    const double a3 = s[0] * s[1] * c[2] + c[0] * c[1] * s[2];
    const double a4 = c[0] * c[1] * c[2] - s[0] * s[1] * s[2];
    b.col(0) << a4, a1, a2, a3;
    b.col(1) << -0.5 * a1, 0.5 * a4, -0.5 * a3, 0.5 * a2;
    b.col(2) << 0.5 * (-c[0] * s[1] * c[2] - s[0] * c[1] * s[2]),
        0.5 * (-s[0] * s[1] * c[2] + c[0] * c[1] * s[2]),
        0.5 * (c[0] * c[1] * c[2] + s[0] * s[1] * s[2]),
        0.5 * (s[0] * c[1] * c[2] - c[0] * s[1] * s[2]);
    b.col(3) << 0.5 * (-c[0] * c[1] * s[2] - s[0] * s[1] * c[2]),
        0.5 * (-s[0] * c[1] * s[2] + c[0] * s[1] * c[2]),
        0.5 * (-c[0] * s[1] * s[2] - s[0] * c[1] * c[2]),
        0.5 * (-s[0] * s[1] * s[2] + c[0] * c[1] * c[2]);
  } else if constexpr (Dof == 2) {
    // Axes g1, g2, g1 × g2.
    b.col(0) << c[0] * c[1], s[0] * c[1], c[0] * s[1], s[0] * s[1];
    b.col(1) << -0.5 * s[0] * c[1], 0.5 * c[0] * c[1], -0.5 * s[0] * s[1], 0.5 * c[0] * s[1];
    b.col(2) << -0.5 * c[0] * s[1], -0.5 * s[0] * s[1], 0.5 * c[0] * c[1], 0.5 * s[0] * c[1];
  } else if constexpr (Dof == 1) {
    b.col(0) << c[0], s[0], 0, 0;
    b.col(1) << -0.5 * s[0], 0.5 * c[0], 0, 0;
  } else {
    b.col(0) << 1, 0, 0, 0;  // rigid: J = I
  }
  return b;
}

// sin(θ_k/2) and cos(θ_k/2), carried across a small step by the angle-sum formulas with
// series for the step's own half angle: a sine and cosine cost ~100 instructions, the series ~15.
template <int Dof>
struct HalfAngles {
  std::array<double, Dof> s, c;

  explicit HalfAngles(const double* theta) {
    for (int k = 0; k < Dof; ++k) {
      s[k] = std::sin(0.5 * theta[k]);
      c[k] = std::cos(0.5 * theta[k]);
    }
  }
  /// θ_k += step, with `theta_k` the sum already taken (for the large-step fallback).
  void Advance(int k, double step, double theta_k) {
    const double h = 0.5 * step;
    // Past |h| = 0.05 the series' next terms (h¹⁰/10!, h¹¹/11!) reach 1e-20 of 1.
    if (!(std::abs(h) <= 0.05)) {
      s[k] = std::sin(0.5 * theta_k);
      c[k] = std::cos(0.5 * theta_k);
      return;
    }
    const double h2 = h * h;
    const double sin_h = h * (1 - h2 / 6 * (1 - h2 / 20 * (1 - h2 / 42 * (1 - h2 / 72))));
    const double cos_h = 1 - h2 / 2 * (1 - h2 / 12 * (1 - h2 / 30 * (1 - h2 / 56)));
    const double s_k = s[k];
    s[k] = s_k * cos_h + c[k] * sin_h;
    c[k] = c[k] * cos_h - s_k * sin_h;
  }
};

template <int Dof>
using Coefficients = Eigen::Matrix<double, 4, Dof + 1>;

// The residual and (when not null) its angle derivative; gives the hinge coefficients they came
// from, for StructureDerivative.
template <int Dof>
Coefficients<Dof> Evaluate(const PreparedJoint& p, const ResidualVector& data,
                           const HalfAngles<Dof>& half, ResidualVector* r, AngleJacobian* d_theta) {
  const Coefficients<Dof> b = HingeCoefficients<Dof>(half.s.data(), half.c.data());
  const Eigen::Matrix<double, 8, Dof + 1> m = p.model * b;
  r->head<4>() = m.col(0).template head<4>() - data.head<4>();
  r->tail<4>() = m.col(0).template tail<4>() - p.dual_weight * data.tail<4>();
  if (d_theta) d_theta->leftCols<Dof>() = m.template rightCols<Dof>();
  return b;
}

// The residual's derivative in the structure's ambient parameters, at the angles whose hinge
// coefficients are `b`.
template <int Dof>
void StructureDerivative(const PreparedJoint& p, const Coefficients<Dof>& b,
                         StructureJacobian* d_structure) {
  StructureJacobian& js = *d_structure;
  js.setZero();
  Eigen::Vector4d rotation;  // r(θ) itself, (w, x, y, z)
  rotation << b(0, 0), p.axes * b.col(0).template tail<3>();
  const Vector3d r_v = rotation.tail<3>();
  // The point: J's dual part only, (0, δp × r_v).
  js.block<4, 3>(4, 0) = p.point_move * Cross(-r_v);
  // The axes' parameters through the hinges: ∂r_v = Σ β_k·∂a_k, r_w untouched.
  if constexpr (Dof == 2) {
    const Vector3d g1 = p.axes.col(0), g2 = p.axes.col(1);
    const Eigen::Matrix<double, 3, 4> dv =
        b(1, 0) * p.dg1 + b(2, 0) * p.dg2 + b(3, 0) * (Cross(g1) * p.dg2 - Cross(g2) * p.dg1);
    js.block<8, 4>(0, 3) = p.of_r.rightCols<3>() * dv;
  } else if constexpr (Dof == 1) {
    js.block<8, 3>(0, 3) = b(1, 0) * p.of_r.rightCols<3>();
  }
  // Everything that turns K (the offset's turn, and the axes it is measured from).
  for (int k = 0; k < p.turn_count; ++k) {
    js.col(p.turns[k].column) += p.turns[k].of_r * rotation;
  }
  // The offset's translation: K's dual part only.
  const int offset_column = StructureAmbientSize(p.type) + 3;
  for (int i = 0; i < 3; ++i) {
    js.block<4, 1>(4, offset_column + i) = p.translation.middleRows<4>(4 * i) * rotation;
  }
}

template <int Dof>
void EvaluateAll(const PreparedJoint& p, const ResidualVector& data, const double* theta,
                 ResidualVector* r, AngleJacobian* d_theta, StructureJacobian* d_structure) {
  const Coefficients<Dof> b = Evaluate<Dof>(p, data, HalfAngles<Dof>(theta), r, d_theta);
  if (d_structure) StructureDerivative<Dof>(p, b, d_structure);
}

// f(std::integral_constant<int, dof>) for the type's number of angles, so the per-sample code
// has fixed sizes.
template <typename F>
decltype(auto) WithDof(JointType type, F&& f) {
  switch (type) {
    case JointType::kSpherical:
      return f(std::integral_constant<int, 3>());
    case JointType::kUniversal:
      return f(std::integral_constant<int, 2>());
    case JointType::kRevolute:
      return f(std::integral_constant<int, 1>());
    case JointType::kRigid:
      break;
  }
  return f(std::integral_constant<int, 0>());
}

}  // namespace

void EvaluateJointResidual(const PreparedJoint& p, const ResidualVector& data, const double* theta,
                           ResidualVector* r, AngleJacobian* d_theta,
                           StructureJacobian* d_structure) {
  WithDof(p.type, [&](auto dof) { EvaluateAll<dof()>(p, data, theta, r, d_theta, d_structure); });
}

namespace {

// The Gauss–Newton step −(JᵀJ)⁻¹Jᵀr of at most three unknowns, written out (JᵀJ is positive
// definite: the hinge derivatives are never parallel): LDLᵀ for three, which needs no square
// root and stays stable on the ill-conditioned JᵀJ near gimbal lock.
template <int Dof>
Eigen::Matrix<double, Dof, 1> NormalStep(const Eigen::Matrix<double, 8, Dof>& j,
                                         const ResidualVector& r) {
  const Eigen::Matrix<double, Dof, Dof> a = j.transpose() * j;
  const Eigen::Matrix<double, Dof, 1> g = -j.transpose() * r;
  Eigen::Matrix<double, Dof, 1> x;
  if constexpr (Dof == 1) {
    x[0] = g[0] / a(0, 0);
  } else if constexpr (Dof == 2) {
    const double det = a(0, 0) * a(1, 1) - a(1, 0) * a(1, 0);
    x << (a(1, 1) * g[0] - a(1, 0) * g[1]) / det, (a(0, 0) * g[1] - a(1, 0) * g[0]) / det;
  } else {
    const double d0 = a(0, 0);
    const double l10 = a(1, 0) / d0, l20 = a(2, 0) / d0;
    const double d1 = a(1, 1) - l10 * a(1, 0);
    const double l21 = (a(2, 1) - l20 * a(1, 0)) / d1;
    const double d2 = a(2, 2) - l20 * a(2, 0) - l21 * l21 * d1;
    const double y1 = g[1] - l10 * g[0];
    const double y2 = g[2] - l20 * g[0] - l21 * y1;
    x[2] = y2 / d2;
    x[1] = y1 / d1 - l21 * x[2];
    x[0] = g[0] / d0 - l10 * x[1] - l20 * x[2];
  }
  return x;
}

template <int Dof>
bool Solve(const PreparedJoint& parameters, const ResidualVector& data, double* theta,
           ResidualVector* r_out, AngleJacobian* d_theta, StructureJacobian* d_structure) {
  // Gauss–Newton converges linearly at a rate set by the residual (≲1e-2 for capture data) and
  // quadratically on exact data. The ratio of two successive steps measures that rate, so the
  // error left after a step is about step × ratio; below 1e-10 rad it moves the reduced cost by
  // ~1e-20 per sample, far below any noise. A step under 1e-5 rad alone also ends it: the rate is
  // at most ~|r| ≲ 1e-2, so the error left is under 1e-7 rad; the residual carried across the
  // step to first order is off by ~1e-10, which moves a sample's cost (~1e-6 on capture data) by
  // ~2e-7 of itself, below the 0.1σ stop's 1e-6; and the structure derivative, 1e-5 stale,
  // shifts the optimum by ~1e-5·√samples ≲ 1e-3 of its σ.
  constexpr double kErrorLeft = 1e-10;
  constexpr double kStepTolerance = 1e-5;
  constexpr int kMaxSteps = 30;
  ResidualVector r;
  AngleJacobian own_j;
  AngleJacobian& j = d_theta ? *d_theta : own_j;
  double previous = 1.0;
  HalfAngles<Dof> half(theta);
  for (int step = 0; step < kMaxSteps; ++step) {
    const Coefficients<Dof> b = Evaluate<Dof>(parameters, data, half, &r, &j);
    const Eigen::Matrix<double, 8, Dof> jacobian = j.leftCols<Dof>();
    const Eigen::Matrix<double, Dof, 1> delta = NormalStep<Dof>(jacobian, r);
    if (!delta.allFinite()) return false;
    for (int k = 0; k < Dof; ++k) {
      theta[k] += delta[k];
      half.Advance(k, delta[k], theta[k]);
    }
    const double size = delta.norm();
    if (size < kStepTolerance || (step > 0 && size * size < kErrorLeft * previous) ||
        step + 1 == kMaxSteps) {
      if (!r_out) return true;
      *r_out = r + jacobian * delta;
      if (d_structure) StructureDerivative<Dof>(parameters, b, d_structure);
      return true;
    }
    previous = size;
  }
  return true;
}

}  // namespace

bool SolveSampleAngles(const PreparedJoint& parameters, const ResidualVector& data, double* theta,
                       ResidualVector* r_out, AngleJacobian* d_theta,
                       StructureJacobian* d_structure) {
  return WithDof(parameters.type, [&](auto dof) {
    if constexpr (dof() == 0) {
      if (r_out) EvaluateAll<0>(parameters, data, theta, r_out, d_theta, d_structure);
      return true;
    } else {
      return Solve<dof()>(parameters, data, theta, r_out, d_theta, d_structure);
    }
  });
}

}  // namespace humsynth::synth::internal
