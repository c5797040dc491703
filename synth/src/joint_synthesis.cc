#include <ceres/ceres.h>
#include <ceres/line_manifold.h>
#include <ceres/rotation.h>
#include <humsynth/synth/error_metric.h>
#include <humsynth/synth/input_error.h>
#include <humsynth/synth/joint_synthesis.h>

#include <chrono>
#include <cmath>
#include <memory>

namespace humsynth::synth {
namespace {

using Clock = std::chrono::steady_clock;

// The paper's residual for one sample: the 8 coefficients of J(θ) − X, with the dual part
// multiplied by `dual_weight` (1 for the paper's metric).
template <typename T>
void WriteResidual(const DualQuaternion<T>& model, const Eigen::Matrix<double, 8, 1>& data,
                   double dual_weight, T* r) {
  const Eigen::Matrix<T, 8, 1> m = model.vector8();
  for (int k = 0; k < 4; ++k) r[k] = m[k] - T(data[k]);
  for (int k = 4; k < 8; ++k) r[k] = (m[k] - T(data[k])) * T(dual_weight);
}

template <typename T>
Vector3<T> Cast(const Eigen::Vector3d& v) {
  return v.cast<T>();
}

// S: structure is the centre (3); the triad is the fixed choice of ChooseSphericalTriad.
struct SphericalResidual {
  Eigen::Matrix<double, 8, 1> data;
  std::array<Eigen::Vector3d, 3> axes;
  double dual_weight;

  template <typename T>
  bool operator()(const T* c, const T* theta, T* r) const {
    const Vector3<T> centre(c[0], c[1], c[2]);
    WriteResidual(SphericalDisplacement(centre, Cast<T>(axes[0]), Cast<T>(axes[1]),
                                        Cast<T>(axes[2]), theta[0], theta[1], theta[2]),
                  data, dual_weight, r);
    return true;
  }
};

// T: structure is the centre (3) and a unit quaternion (w, x, y, z) turning the initial axes;
// g1 ⟂ g2 holds by construction.
struct UniversalResidual {
  Eigen::Matrix<double, 8, 1> data;
  std::array<Eigen::Vector3d, 2> axes;
  double dual_weight;

  template <typename T>
  bool operator()(const T* c, const T* q, const T* theta, T* r) const {
    const Vector3<T> centre(c[0], c[1], c[2]);
    Vector3<T> g1, g2;
    const Vector3<T> a1 = Cast<T>(axes[0]), a2 = Cast<T>(axes[1]);
    ceres::UnitQuaternionRotatePoint(q, a1.data(), g1.data());
    ceres::UnitQuaternionRotatePoint(q, a2.data(), g2.data());
    WriteResidual(UniversalDisplacement(centre, g1, g2, theta[0], theta[1]), data, dual_weight, r);
    return true;
  }
};

// R: structure is the axis line, a point and a unit direction (Ceres' LineManifold moves the
// point only across the line, so the unobservable slide along it is no unknown at all).
struct RevoluteResidual {
  Eigen::Matrix<double, 8, 1> data;
  double dual_weight;

  template <typename T>
  bool operator()(const T* line, const T* theta, T* r) const {
    const Vector3<T> point(line[0], line[1], line[2]);
    const Vector3<T> direction(line[3], line[4], line[5]);
    WriteResidual(RevoluteDisplacement(point, direction, theta[0]), data, dual_weight, r);
    return true;
  }
};

std::unique_ptr<ceres::LossFunction> MakeLoss(const JointSynthesisOptions& options) {
  if (options.loss == "huber") return std::make_unique<ceres::HuberLoss>(options.loss_scale);
  if (options.loss == "cauchy") return std::make_unique<ceres::CauchyLoss>(options.loss_scale);
  return nullptr;
}

}  // namespace

void JointSynthesisOptions::Validate() const {
  if (!(translation_scale_m >= 0 && std::isfinite(translation_scale_m))) {
    throw InputError(
        "--translation-scale must be 0 (the paper's metric) or a length in metres, got " +
        std::to_string(translation_scale_m));
  }
  if (loss != "none" && loss != "huber" && loss != "cauchy") {
    throw InputError("--loss must be none, huber or cauchy, got '" + loss + "'");
  }
  if (!(loss_scale > 0)) throw InputError("--loss-scale must be positive");
  if (max_iterations < 1) throw InputError("--max-iterations must be at least 1");
}

JointErrors MeasureJointErrors(const Joint& joint, const std::vector<double>& angles,
                               const std::vector<DualQuaterniond>& relative,
                               const Eigen::Vector3d& point) {
  ErrorStatistics dq, position, rotation;
  const int dof = joint.dof();
  for (std::size_t i = 0; i < relative.size(); ++i) {
    const DualQuaterniond model = joint.displacement(dof ? &angles[i * dof] : nullptr);
    const DisplacementError e = CompareDisplacements(model, relative[i], point);
    dq.Add(e.dq);
    position.Add(e.position_m);
    rotation.Add(e.rotation_rad);
  }
  return {{dq.rms(), dq.max()}, {position.rms(), position.max()}, {rotation.rms(), rotation.max()}};
}

JointSolution SolveJoint(const std::string& name, JointType type, const JointMotion& motion,
                         const JointEstimate& initial, const JointSynthesisOptions& options) {
  options.Validate();
  const auto start = Clock::now();
  JointSolution out;
  out.frames = motion.frames;
  out.joint = initial.joint;
  out.joint.name = name;
  out.joint.type = type;
  out.angles = initial.angles;
  out.gimbal_margin_rad = initial.gimbal_margin_rad;
  const int dof = DegreesOfFreedom(type);
  const std::size_t n = motion.relative.size();

  if (dof > 0 && n > 0) {
    // Work about a point at the joint: X' = T(−o)·X·T(o), centre c' = c − o.
    const Eigen::Vector3d o =
        options.local_origin ? Eigen::Vector3d(0.5 * (motion.parent_origin + motion.child_origin))
                             : Eigen::Vector3d::Zero();
    const DualQuaterniond to_local = DualQuaterniond::FromTranslation(-o);
    const DualQuaterniond from_local = DualQuaterniond::FromTranslation(o);
    const double dual_weight =
        options.translation_scale_m > 0 ? 1.0 / options.translation_scale_m : 1.0;

    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options);

    Eigen::Vector3d centre = initial.joint.center - o;
    double rotation[4] = {1, 0, 0, 0};
    double line[6] = {centre.x(), centre.y(), centre.z(), 0, 0, 0};
    if (type == JointType::kRevolute) {
      for (int k = 0; k < 3; ++k) line[3 + k] = initial.joint.axes[0][k];
    }
    for (std::size_t i = 0; i < n; ++i) {
      DualQuaterniond x = to_local * motion.relative[i] * from_local;
      // J(θ + 2π) = −J(θ): match the data's sign to the starting model so that each frame's
      // angles stay on the branch they start on.
      Joint local = initial.joint;
      local.center -= o;
      const DualQuaterniond start_model = local.displacement(&out.angles[i * dof]);
      if (start_model.vector8().dot(x.vector8()) < 0) x = -x;
      double* theta = &out.angles[i * dof];
      switch (type) {
        case JointType::kSpherical: {
          auto* cost =
              new ceres::AutoDiffCostFunction<SphericalResidual, 8, 3, 3>(new SphericalResidual{
                  x.vector8(),
                  {initial.joint.axes[0], initial.joint.axes[1], initial.joint.axes[2]},
                  dual_weight});
          problem.AddResidualBlock(cost, loss.get(), centre.data(), theta);
          break;
        }
        case JointType::kUniversal: {
          auto* cost =
              new ceres::AutoDiffCostFunction<UniversalResidual, 8, 3, 4, 2>(new UniversalResidual{
                  x.vector8(), {initial.joint.axes[0], initial.joint.axes[1]}, dual_weight});
          problem.AddResidualBlock(cost, loss.get(), centre.data(), rotation, theta);
          break;
        }
        case JointType::kRevolute: {
          auto* cost = new ceres::AutoDiffCostFunction<RevoluteResidual, 8, 6, 1>(
              new RevoluteResidual{x.vector8(), dual_weight});
          problem.AddResidualBlock(cost, loss.get(), line, theta);
          break;
        }
        case JointType::kRigid:
          break;
      }
    }
    if (type == JointType::kUniversal) {
      problem.SetManifold(rotation, new ceres::QuaternionManifold);
    }
    if (type == JointType::kRevolute) problem.SetManifold(line, new ceres::LineManifold<3>);

    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_SCHUR;  // angles eliminated frame by frame
    solver.max_num_iterations = options.max_iterations;
    solver.function_tolerance = 1e-12;
    solver.gradient_tolerance = 1e-14;
    solver.parameter_tolerance = 1e-12;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    solver.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);

    out.report.converged = summary.termination_type == ceres::CONVERGENCE;
    out.report.iterations = static_cast<int>(summary.iterations.size()) - 1;
    out.report.initial_cost = summary.initial_cost;
    out.report.final_cost = summary.final_cost;
    out.report.message = summary.message;

    switch (type) {
      case JointType::kSpherical:
        out.joint.center = centre + o;
        break;
      case JointType::kUniversal: {
        out.joint.center = centre + o;
        for (int k = 0; k < 2; ++k) {
          Eigen::Vector3d g;
          ceres::UnitQuaternionRotatePoint(rotation, initial.joint.axes[k].data(), g.data());
          out.joint.axes[k] = g.normalized();
        }
        // Keep them exactly perpendicular after the rounding of the rotation.
        out.joint.axes[1] =
            (out.joint.axes[1] - out.joint.axes[1].dot(out.joint.axes[0]) * out.joint.axes[0])
                .normalized();
        break;
      }
      case JointType::kRevolute: {
        const Eigen::Vector3d point(line[0], line[1], line[2]);
        const Eigen::Vector3d direction = Eigen::Vector3d(line[3], line[4], line[5]).normalized();
        // Report the point of the axis nearest the initial centre: where along a hinge axis the
        // centre lies is never determined by the motion.
        const Eigen::Vector3d start_point = initial.joint.center - o;
        out.joint.center = point + direction * direction.dot(start_point - point) + o;
        out.joint.axes[0] = direction;
        break;
      }
      case JointType::kRigid:
        break;
    }
  }

  out.errors = MeasureJointErrors(out.joint, out.angles, motion.relative, motion.child_origin);
  for (int k = 0; k < dof; ++k) {
    HingeRange range{out.joint.hingeNames()[k], 0.0, 0.0};
    for (std::size_t i = 0; i < n; ++i) {
      range.min = std::min(range.min, out.angles[i * dof + k]);
      range.max = std::max(range.max, out.angles[i * dof + k]);
    }
    out.ranges.push_back(range);
  }
  out.report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace humsynth::synth
