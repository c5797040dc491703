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

PreparedJoint PrepareJoint(const JointParameters& p) {
  PreparedJoint out;
  out.type = p.type;
  out.dual_weight = p.dual_weight;
  out.point = Vector3d(p.centre[0], p.centre[1], p.centre[2]);
  Vector3d omega = Vector3d::Zero();
  switch (p.type) {
    case JointType::kSpherical:
      out.axes = p.axes;
      break;
    case JointType::kUniversal:
      out.axes[0] = RotatePoint(p.rotation, p.axes[0], &out.dg1);
      out.axes[1] = RotatePoint(p.rotation, p.axes[1], &out.dg2);
      out.axes[2] = out.axes[0].cross(out.axes[1]);
      omega = out.axes[2] * p.offset[0];
      break;
    case JointType::kRevolute: {
      out.axes[0] = Vector3d(p.centre[3], p.centre[4], p.centre[5]);
      const Vector3d w = p.across[0] * p.offset[0] + p.across[1] * p.offset[1];
      omega = w - out.axes[0] * out.axes[0].dot(w);
      break;
    }
    case JointType::kRigid:
      break;
  }
  Eigen::Matrix<double, 4, 3> dkq;
  TurnQuaternion(omega, &out.kq, &dkq);
  out.half_t = Pure(0.5 * Vector3d(p.offset[3], p.offset[4], p.offset[5]));
  out.kd = out.half_t * out.kq;
  for (int i = 0; i < 3; ++i) out.translation_kd[i] = Pure(0.5 * Vector3d::Unit(i)) * out.kq;
  // How the structure's ambient parameters turn K: dq(ω)/dω · dω/d(parameter), per column.
  auto add_turn = [&](int column, const Vector3d& d_omega) {
    const Eigen::Vector4d d = dkq * d_omega;
    const Quat dq(d[0], d[1], d[2], d[3]);
    out.turns[out.turn_count++] = {column, dq, out.half_t * dq};
  };
  const int offset_column = StructureAmbientSize(p.type);
  if (p.type == JointType::kUniversal) {
    const Vector3d &g1 = out.axes[0], &g2 = out.axes[1];
    for (int j = 0; j < 4; ++j) {
      add_turn(3 + j, p.offset[0] * (out.dg1.col(j).cross(g2) + g1.cross(out.dg2.col(j))));
    }
    add_turn(offset_column, out.axes[2]);
  } else if (p.type == JointType::kRevolute) {
    const Vector3d& d = out.axes[0];
    const Vector3d turn_w = p.across[0] * p.offset[0] + p.across[1] * p.offset[1];
    const Matrix3d domega_dd = -(d.dot(turn_w) * Matrix3d::Identity() + d * turn_w.transpose());
    for (int i = 0; i < 3; ++i) add_turn(3 + i, domega_dd.col(i));
    for (int k = 0; k < 2; ++k) add_turn(offset_column + k, p.across[k] - d * d.dot(p.across[k]));
  }
  return out;
}

void EvaluateJointResidual(const PreparedJoint& p, const ResidualVector& data, const double* theta,
                           ResidualVector* r, AngleJacobian* d_theta,
                           StructureJacobian* d_structure) {
  const Vector3d& point = p.point;
  const int dof = DegreesOfFreedom(p.type);
  Hinges h;
  double s[3] = {0, 0, 0}, c[3] = {1, 1, 1};
  for (int k = 0; k < dof; ++k) {
    s[k] = std::sin(0.5 * theta[k]);
    c[k] = std::cos(0.5 * theta[k]);
  }
  auto rotation = [&](double b1, double b2, double b3, double b4) {
    const Vector3d v = p.axes[0] * b1 + p.axes[1] * b2 + p.axes[2] * b3;
    return Quat(b4, v.x(), v.y(), v.z());
  };
  switch (p.type) {
    case JointType::kSpherical: {
      const double a1 = s[0] * c[1] * c[2] + c[0] * s[1] * s[2];
      const double a2 = c[0] * s[1] * c[2] - s[0] * c[1] * s[2];
      const double a3 = s[0] * s[1] * c[2] + c[0] * c[1] * s[2];
      const double a4 = c[0] * c[1] * c[2] - s[0] * s[1] * s[2];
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
    case JointType::kUniversal:
      // axes: g1, g2, g1 × g2.
      h.r = rotation(s[0] * c[1], c[0] * s[1], s[0] * s[1], c[0] * c[1]);
      h.dr[0] =
          rotation(0.5 * c[0] * c[1], -0.5 * s[0] * s[1], 0.5 * c[0] * s[1], -0.5 * s[0] * c[1]);
      h.dr[1] =
          rotation(-0.5 * s[0] * s[1], 0.5 * c[0] * c[1], 0.5 * s[0] * c[1], -0.5 * c[0] * s[1]);
      break;
    case JointType::kRevolute: {
      const Vector3d& g = p.axes[0];
      h.r = Quat(c[0], s[0] * g.x(), s[0] * g.y(), s[0] * g.z());
      h.dr[0] = Quat(-0.5 * s[0], 0.5 * c[0] * g.x(), 0.5 * c[0] * g.y(), 0.5 * c[0] * g.z());
      break;
    }
    case JointType::kRigid:
      break;
  }

  // J = (r, (0, p × r_v)); K = (q(ω), ½(0, t)·q(ω)); M = J·K.
  const Quat j_dual = Pure(point.cross(h.r.vec()));
  const Quat m_real = h.r * p.kq;
  const Quat m_dual = Sum(j_dual * p.kq, h.r * p.kd);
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
    put(dr * p.kq, Sum(dj_dual * p.kq, dr * p.kd), column);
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
    const Quat dj_dual = Pure(Vector3d::Unit(i).cross(h.r.vec()));
    put(Quat(0, 0, 0, 0), dj_dual * p.kq, js.col(i));
  }
  // The axes' parameters through the hinges.
  if (p.type == JointType::kUniversal) {
    const Vector3d &g1 = p.axes[0], &g2 = p.axes[1];
    const Matrix3d dv_dg1 = s[0] * c[1] * Matrix3d::Identity() - s[0] * s[1] * Cross(g2);
    const Matrix3d dv_dg2 = c[0] * s[1] * Matrix3d::Identity() + s[0] * s[1] * Cross(g1);
    const Eigen::Matrix<double, 3, 4> dv = dv_dg1 * p.dg1 + dv_dg2 * p.dg2;
    for (int j = 0; j < 4; ++j) {
      hinge_change(Pure(dv.col(j)), Pure(point.cross(dv.col(j))), js.col(3 + j));
    }
  } else if (p.type == JointType::kRevolute) {
    for (int i = 0; i < 3; ++i) {
      const Vector3d dv = s[0] * Vector3d::Unit(i);
      hinge_change(Pure(dv), Pure(point.cross(dv)), js.col(3 + i));
    }
  }
  // Everything that turns K (the offset's turn, and the axes it is measured from).
  for (int k = 0; k < p.turn_count; ++k) {
    const PreparedJoint::Turn& turn = p.turns[k];
    Eigen::Matrix<double, 8, 1> column;
    put(h.r * turn.dq, Sum(j_dual * turn.dq, h.r * turn.half_t_dq), column.col(0));
    js.col(turn.column) += column;
  }
  // The offset's translation: K's dual part only.
  const int offset_column = StructureAmbientSize(p.type);
  for (int i = 0; i < 3; ++i) {
    put(Quat(0, 0, 0, 0), h.r * p.translation_kd[i], js.col(offset_column + 3 + i));
  }
}

bool SolveSampleAngles(const PreparedJoint& parameters, const ResidualVector& data, double* theta,
                       ResidualVector* r_out, AngleJacobian* d_theta,
                       StructureJacobian* d_structure, bool near) {
  const int dof = DegreesOfFreedom(parameters.type);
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
  if (dof == 0) {
    if (r_out) EvaluateJointResidual(parameters, data, theta, r_out, &j, d_structure);
    return true;
  }
  // The structure derivative is wanted only at the last step's start. A step is likely the
  // last when the start was predicted to first order (`near`) or the previous step was under
  // 1e-3 rad (at rates ≲1e-2 the next is then under the tolerance); a guess that turns out wrong
  // costs one more evaluation at the end.
  constexpr double kLikelyLast = 1e-3;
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
