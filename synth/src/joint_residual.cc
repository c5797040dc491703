#include "internal/joint_residual.h"

#include <cmath>

namespace humsynth::synth::internal {
namespace {

using Quat = Eigen::Quaterniond;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Quat Pure(const Vector3d& v) { return Quat(0, v.x(), v.y(), v.z()); }
Quat Sum(const Quat& a, const Quat& b) { return Quat(a.coeffs() + b.coeffs()); }

Matrix3d Cross(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The hinges' rotation r(θ) and ∂r/∂θ_k, by the closed forms of joint_models.h.
struct Hinges {
  Quat r = Quat::Identity();
  std::array<Quat, 3> dr = {Quat(0, 0, 0, 0), Quat(0, 0, 0, 0), Quat(0, 0, 0, 0)};
};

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

void EvaluateJointResidual(const JointParameters& p, const ResidualVector& data,
                           const double* theta, ResidualVector* r, AngleJacobian* d_theta,
                           StructureJacobian* d_structure) {
  const Vector3d point(p.centre[0], p.centre[1], p.centre[2]);
  const int dof = DegreesOfFreedom(p.type);
  Hinges h;
  Vector3d g1 = Vector3d::Zero(), g2 = Vector3d::Zero(), omega = Vector3d::Zero();
  Eigen::Matrix<double, 3, 4> dg1, dg2;
  double s[3] = {0, 0, 0}, c[3] = {1, 1, 1};
  for (int k = 0; k < dof; ++k) {
    s[k] = std::sin(0.5 * theta[k]);
    c[k] = std::cos(0.5 * theta[k]);
  }
  switch (p.type) {
    case JointType::kSpherical: {
      const double a1 = s[0] * c[1] * c[2] + c[0] * s[1] * s[2];
      const double a2 = c[0] * s[1] * c[2] - s[0] * c[1] * s[2];
      const double a3 = s[0] * s[1] * c[2] + c[0] * c[1] * s[2];
      const double a4 = c[0] * c[1] * c[2] - s[0] * s[1] * s[2];
      auto rotation = [&](double b1, double b2, double b3, double b4) {
        const Vector3d v = p.axes[0] * b1 + p.axes[1] * b2 + p.axes[2] * b3;
        return Quat(b4, v.x(), v.y(), v.z());
      };
      h.r = rotation(a1, a2, a3, a4);
      // ∂/∂θ_k replaces s_k by ½c_k and c_k by −½s_k.
      h.dr[0] = rotation(0.5 * a4, -0.5 * a3, 0.5 * a2, -0.5 * a1);
      h.dr[1] = rotation(0.5 * (-s[0] * s[1] * c[2] + c[0] * c[1] * s[2]),
                         0.5 * (c[0] * c[1] * c[2] + s[0] * s[1] * s[2]),
                         0.5 * (s[0] * c[1] * c[2] - c[0] * s[1] * s[2]),
                         0.5 * (-c[0] * s[1] * c[2] - s[0] * c[1] * s[2]));
      h.dr[2] = rotation(0.5 * (-s[0] * c[1] * s[2] + c[0] * s[1] * c[2]),
                         0.5 * (-c[0] * s[1] * s[2] - s[0] * c[1] * c[2]),
                         0.5 * (-s[0] * s[1] * s[2] + c[0] * c[1] * c[2]),
                         0.5 * (-c[0] * c[1] * s[2] - s[0] * s[1] * c[2]));
      break;
    }
    case JointType::kUniversal: {
      g1 = RotatePoint(p.rotation, p.axes[0], d_structure ? &dg1 : nullptr);
      g2 = RotatePoint(p.rotation, p.axes[1], d_structure ? &dg2 : nullptr);
      const Vector3d n = g1.cross(g2);
      auto rotation = [&](double b1, double b2, double b3, double b4) {
        const Vector3d v = g1 * b1 + g2 * b2 + n * b3;
        return Quat(b4, v.x(), v.y(), v.z());
      };
      h.r = rotation(s[0] * c[1], c[0] * s[1], s[0] * s[1], c[0] * c[1]);
      h.dr[0] =
          rotation(0.5 * c[0] * c[1], -0.5 * s[0] * s[1], 0.5 * c[0] * s[1], -0.5 * s[0] * c[1]);
      h.dr[1] =
          rotation(-0.5 * s[0] * s[1], 0.5 * c[0] * c[1], 0.5 * s[0] * c[1], -0.5 * c[0] * s[1]);
      omega = n * p.offset[0];
      break;
    }
    case JointType::kRevolute: {
      g1 = Vector3d(p.centre[3], p.centre[4], p.centre[5]);
      h.r = Quat(c[0], s[0] * g1.x(), s[0] * g1.y(), s[0] * g1.z());
      h.dr[0] = Quat(-0.5 * s[0], 0.5 * c[0] * g1.x(), 0.5 * c[0] * g1.y(), 0.5 * c[0] * g1.z());
      const Vector3d w = p.across[0] * p.offset[0] + p.across[1] * p.offset[1];
      omega = w - g1 * g1.dot(w);
      break;
    }
    case JointType::kRigid:
      h.r = Quat::Identity();
      break;
  }

  // J = (r, (0, p × r_v)); K = (q(ω), ½(0, t)·q(ω)); M = J·K.
  const Quat j_dual = Pure(point.cross(h.r.vec()));
  Quat kq;
  Eigen::Matrix<double, 4, 3> dkq;
  TurnQuaternion(omega, &kq, &dkq);
  const Quat half_t = Pure(0.5 * Vector3d(p.offset[3], p.offset[4], p.offset[5]));
  const Quat kd = half_t * kq;
  const Quat m_real = h.r * kq;
  const Quat m_dual = Sum(j_dual * kq, h.r * kd);
  const double w = p.dual_weight;
  auto put = [w](const Quat& real, const Quat& dual, auto column) {
    column << real.w(), real.x(), real.y(), real.z(), w * dual.w(), w * dual.x(), w * dual.y(),
        w * dual.z();
  };
  put(m_real, m_dual, r->col(0));
  r->head<4>() -= data.head<4>();
  r->tail<4>() -= w * data.tail<4>();

  // A change (dr, dJ_dual) of J, and (dkq, dkd) of K, moves M by
  // (dr·kq + r·dkq, dJ_dual·kq + J_dual·dkq + dr·kd + r·dkd).
  auto hinge_change = [&](const Quat& dr, const Quat& dj_dual, auto column) {
    put(dr * kq, Sum(dj_dual * kq, dr * kd), column);
  };
  auto turn_change = [&](const Vector3d& d_omega, Quat* real, Quat* dual) {
    const Eigen::Vector4d d = dkq * d_omega;
    const Quat dq(d[0], d[1], d[2], d[3]);
    *real = h.r * dq;
    *dual = Sum(j_dual * dq, h.r * (half_t * dq));
  };

  if (d_theta) {
    for (int k = 0; k < dof; ++k) {
      hinge_change(h.dr[k], Pure(point.cross(h.dr[k].vec())), d_theta->col(k));
    }
  }
  if (!d_structure) return;
  StructureJacobian& js = *d_structure;
  js.setZero();
  // The point: J's dual part only.
  for (int i = 0; i < 3; ++i) {
    hinge_change(Quat(0, 0, 0, 0), Pure(Vector3d::Unit(i).cross(h.r.vec())), js.col(i));
  }
  const int offset_column = StructureAmbientSize(p.type);
  switch (p.type) {
    case JointType::kUniversal: {
      const Vector3d n = g1.cross(g2);
      const Matrix3d dv_dg1 = s[0] * c[1] * Matrix3d::Identity() - s[0] * s[1] * Cross(g2);
      const Matrix3d dv_dg2 = c[0] * s[1] * Matrix3d::Identity() + s[0] * s[1] * Cross(g1);
      for (int j = 0; j < 4; ++j) {
        const Vector3d dv = dv_dg1 * dg1.col(j) + dv_dg2 * dg2.col(j);
        Eigen::Matrix<double, 8, 1> column;
        hinge_change(Pure(dv), Pure(point.cross(dv)), column.col(0));
        Quat real, dual;
        turn_change(p.offset[0] * (dg1.col(j).cross(g2) + g1.cross(dg2.col(j))), &real, &dual);
        Eigen::Matrix<double, 8, 1> turn;
        put(real, dual, turn.col(0));
        js.col(3 + j) = column + turn;
      }
      Quat real, dual;
      turn_change(n, &real, &dual);
      put(real, dual, js.col(offset_column + 0));
      break;
    }
    case JointType::kRevolute: {
      const Vector3d turn_w = p.across[0] * p.offset[0] + p.across[1] * p.offset[1];
      const Matrix3d domega_dd = -(g1.dot(turn_w) * Matrix3d::Identity() + g1 * turn_w.transpose());
      for (int i = 0; i < 3; ++i) {
        const Vector3d dv = s[0] * Vector3d::Unit(i);
        Eigen::Matrix<double, 8, 1> column;
        hinge_change(Pure(dv), Pure(point.cross(dv)), column.col(0));
        Quat real, dual;
        turn_change(domega_dd.col(i), &real, &dual);
        Eigen::Matrix<double, 8, 1> turn;
        put(real, dual, turn.col(0));
        js.col(3 + i) = column + turn;
      }
      for (int k = 0; k < 2; ++k) {
        Quat real, dual;
        turn_change(p.across[k] - g1 * g1.dot(p.across[k]), &real, &dual);
        put(real, dual, js.col(offset_column + k));
      }
      break;
    }
    default:
      break;
  }
  // The offset's translation: K's dual part only.
  for (int i = 0; i < 3; ++i) {
    put(Quat(0, 0, 0, 0), h.r * (Pure(0.5 * Vector3d::Unit(i)) * kq),
        js.col(offset_column + 3 + i));
  }
}

bool SolveSampleAngles(const JointParameters& parameters, const ResidualVector& data, double* theta,
                       ResidualVector* r_out, AngleJacobian* d_theta,
                       StructureJacobian* d_structure, bool near) {
  const int dof = DegreesOfFreedom(parameters.type);
  // Gauss–Newton converges linearly at a rate set by the residual (≲1e-2 for capture data) and
  // quadratically on exact data. The ratio of two successive steps measures that rate, so the
  // error left after a step is about step × ratio; below 1e-10 rad it moves the reduced cost by
  // ~1e-20 per sample, far below any noise. A step under 1e-7 rad alone also ends it (the rate
  // is then at most ~|r| ≲ 1e-2 and the error left under 1e-9).
  constexpr double kErrorLeft = 1e-10;
  constexpr double kStepTolerance = 1e-7;
  constexpr int kMaxSteps = 30;
  ResidualVector r;
  AngleJacobian own_j;
  AngleJacobian& j = d_theta ? *d_theta : own_j;
  if (dof == 0) {
    if (r_out) EvaluateJointResidual(parameters, data, theta, r_out, &j, d_structure);
    return true;
  }
  // The structure derivative is wanted only at the last step's start. A step is likely the
  // last when the start was predicted to first order (`near`) or the previous step was under
  // 1e-4 rad (at rates ≲1e-3 the next is then under the tolerance); a guess that turns out wrong
  // costs one more evaluation at the end.
  constexpr double kLikelyLast = 1e-4;
  double previous = near ? 0.0 : 1.0;
  for (int step = 0; step < kMaxSteps; ++step) {
    const bool last_chance = step + 1 == kMaxSteps;
    const bool with_structure = r_out && d_structure && (previous < kLikelyLast || last_chance);
    EvaluateJointResidual(parameters, data, theta, &r, &j, with_structure ? d_structure : nullptr);
    // The normal equations of at most three unknowns, by Cholesky (JᵀJ is positive definite:
    // the hinge derivatives are never parallel).
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    switch (dof) {
      case 1:
        delta[0] = -j.col(0).dot(r) / j.col(0).squaredNorm();
        break;
      case 2: {
        const Eigen::Matrix<double, 8, 2> a = j.leftCols<2>();
        delta.head<2>() = (a.transpose() * a).llt().solve(-a.transpose() * r);
        break;
      }
      default:
        delta = (j.transpose() * j).llt().solve(-j.transpose() * r);
        break;
    }
    if (!delta.allFinite()) return false;
    for (int k = 0; k < dof; ++k) theta[k] += delta[k];
    const double size = delta.norm();  // (its unused entries are zero)
    const bool done = size < kStepTolerance || (step > 0 && size * size < kErrorLeft * previous);
    if (done || last_chance) {
      if (!r_out) return true;
      if (with_structure || !d_structure) {
        *r_out = r + j.leftCols(dof) * delta.head(dof);
      } else {
        EvaluateJointResidual(parameters, data, theta, r_out, &j, d_structure);
      }
      return true;
    }
    previous = size;
  }
  return true;
}

}  // namespace humsynth::synth::internal
