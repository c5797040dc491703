#include "synthesis/internal/projected_samples_cost.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace humsynth::synth::internal {
namespace {

// What one pass over the samples needs (ProjectedSamplesCost::EvaluateSamples).
struct SamplePass {
  const PreparedJoint* parameters;
  const ProjectedSamples* samples;
  std::size_t begin, end;
  const std::vector<int>* columns;  ///< the used columns of the structure derivative
  bool predict;                     ///< start from the first-order prediction
  const double* change;             ///< the parameters' change since `sensitivity` (used)
  double* sensitivity;              ///< per sample, Dof × Pad
  bool compressed;
  bool angles_only;   ///< solve the angles and sum |r|², nothing else
  double* residuals;  ///< uncompressed: 8 per sample
  double* jacobian;   ///< uncompressed: 8 per sample × used, row-major
};

// The pass with every per-sample product fixed-size (vectorised): `Pad` is the used parameter
// count rounded up to an even number (zero columns past it). Per sample: the angles by
// Gauss–Newton from their prediction, then J − Jθ·(JθᵀJθ)⁻¹·JθᵀJ (the structure's Jacobian
// with the angles' share projected out) and the angles' response −(JθᵀJθ)⁻¹·JθᵀJ for the next
// prediction; compressed, the normal equations JᵀJ and Jᵀr are summed.
template <int Dof, int Pad>
bool RunSamples(const SamplePass& pass, Eigen::MatrixXd* normal_out, Eigen::VectorXd* gradient_out,
                double* squares) {
  using Jacobian = Eigen::Matrix<double, 8, Pad>;
  using Response = Eigen::Matrix<double, Dof, Pad, Dof == 1 ? Eigen::RowMajor : Eigen::ColMajor>;
  const int used = static_cast<int>(pass.columns->size());
  Eigen::Matrix<double, Pad, 1> change = Eigen::Matrix<double, Pad, 1>::Zero();
  if (pass.predict) {
    for (int k = 0; k < used; ++k) change[k] = pass.change[k];
  }
  Eigen::Matrix<double, Pad, Pad> normal = Eigen::Matrix<double, Pad, Pad>::Zero();
  Eigen::Matrix<double, Pad, 1> gradient = Eigen::Matrix<double, Pad, 1>::Zero();
  ResidualVector r;
  AngleJacobian j_theta;
  StructureJacobian j_s;
  Jacobian j = Jacobian::Zero();
  *squares = 0.0;
  for (std::size_t i = pass.begin; i < pass.end; ++i) {
    double* theta = pass.samples->angles + pass.samples->angle_offset[i];
    Eigen::Map<Response> response(pass.sensitivity + (i - pass.begin) * Dof * Pad);
    if (pass.predict) {
      const Eigen::Matrix<double, Dof, 1> step = response * change;
      for (int k = 0; k < Dof; ++k) theta[k] += step[k];
    }
    if (!SolveSampleAngles(*pass.parameters, pass.samples->data[i], theta, &r, &j_theta,
                           pass.angles_only ? nullptr : &j_s)) {
      return false;
    }
    *squares += r.squaredNorm();
    if (pass.angles_only) continue;
    for (int k = 0; k < used; ++k) j.col(k) = j_s.col((*pass.columns)[k]);
    const Eigen::Matrix<double, 8, Dof> a = j_theta.template leftCols<Dof>();
    const Eigen::Matrix<double, Dof, Dof> inverse = (a.transpose() * a).inverse();
    const Eigen::Matrix<double, Dof, 8> w = inverse * a.transpose();
    // Column by column over the used columns only: each is a few 8-vector dot products.
    for (int c = 0; c < used; ++c) {
      const Eigen::Matrix<double, Dof, 1> coupling = w * j.col(c);
      j.col(c) -= a * coupling;
      response.col(c) = -coupling;
    }
    const std::size_t row = 8 * (i - pass.begin);
    if (pass.compressed) {
      // JᵀJ's lower triangle and Jᵀr.
      for (int c = 0; c < used; ++c) {
        gradient[c] += j.col(c).dot(r);
        for (int d = c; d < used; ++d) normal(d, c) += j.col(d).dot(j.col(c));
      }
    } else {
      Eigen::Map<ResidualVector>(pass.residuals + row) = r;
      Eigen::Map<Eigen::Matrix<double, 8, Eigen::Dynamic, Eigen::RowMajor, 8, Pad>>(
          pass.jacobian + row * used, 8, used) = j.leftCols(used);
    }
  }
  *normal_out = normal.topLeftCorner(used, used).template selfadjointView<Eigen::Lower>();
  *gradient_out = gradient.head(used);
  return true;
}

// Eigenvalues of JᵀJ below this fraction of the largest are directions the samples do not
// see at all (the ambient parameters a manifold holds fixed, like a line's point sliding along
// it): rounding of a sum over thousands of samples is ~1e-16 of the largest.
constexpr double kNullEigenvalue = 1e-14;

}  // namespace

std::vector<int> OffsetParameters(JointType type) {
  switch (type) {
    case JointType::kSpherical:
      return {3, 4, 5};
    case JointType::kUniversal:
      return {0, 3, 4, 5};
    case JointType::kRevolute:
      return {0, 1, 3, 4, 5};
    case JointType::kRigid:
      break;
  }
  return {};
}

std::vector<int> StructureBlockSizes(JointType type) {
  const int offset = static_cast<int>(OffsetParameters(type).size());
  switch (type) {
    case JointType::kSpherical:
      return {3, offset};
    case JointType::kUniversal:
      return {3, 4, offset};
    case JointType::kRevolute:
      return {6, offset};
    case JointType::kRigid:
      break;
  }
  return {};
}

void BindParameters(const double* const* blocks, JointParameters* parameters) {
  parameters->centre = blocks[0];
  const double* offset = blocks[1];
  if (parameters->type == JointType::kUniversal) {
    parameters->rotation = blocks[1];
    offset = blocks[2];
  }
  const std::vector<int> used = OffsetParameters(parameters->type);
  for (std::size_t k = 0; k < used.size(); ++k) parameters->offset[used[k]] = offset[k];
}

ProjectedSamplesCost::ProjectedSamplesCost(ProjectedSamples* samples, std::size_t begin,
                                           std::size_t end, bool compressed)
    : samples_(samples), begin_(begin), end_(end), compressed_(compressed) {
  for (int size : StructureBlockSizes(samples->fixed.type)) {
    mutable_parameter_block_sizes()->push_back(size);
    used_ += size;
  }
  set_num_residuals(compressed ? used_ + 1 : static_cast<int>(8 * (end - begin)));
}

std::vector<double> Flatten(double const* const* blocks, const std::vector<int>& sizes) {
  std::vector<double> flat;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    flat.insert(flat.end(), blocks[b], blocks[b] + sizes[b]);
  }
  return flat;
}

void Unflatten(const std::vector<double>& flat, const std::vector<int>& sizes,
               double* const* blocks) {
  for (std::size_t b = 0, first = 0; b < sizes.size(); first += sizes[b], ++b) {
    std::copy(flat.begin() + first, flat.begin() + first + sizes[b], blocks[b]);
  }
}

bool ProjectedSamplesCost::EvaluateSamples(const std::vector<double>& now, double* residuals,
                                           double* jacobian, double* squares_out) const {
  JointParameters p = samples_->fixed;
  const std::vector<int> sizes = StructureBlockSizes(p.type);
  std::vector<const double*> blocks;
  for (std::size_t b = 0, first = 0; b < sizes.size(); first += sizes[b], ++b) {
    blocks.push_back(now.data() + first);
  }
  BindParameters(blocks.data(), &p);
  const int dof = DegreesOfFreedom(p.type);
  const int used = used_;
  // The Jacobian's columns: the structure's ambient ones, then the offset's used ones.
  std::vector<int> columns;
  for (int k = 0; k < StructureAmbientSize(p.type); ++k) columns.push_back(k);
  for (int k : OffsetParameters(p.type)) columns.push_back(StructureAmbientSize(p.type) + k);
  const std::size_t count = end_ - begin_;
  // The first-order prediction of each sample's angles at `now` (see sensitivity_).
  const int pad = used + used % 2;
  const std::size_t stride = static_cast<std::size_t>(dof) * pad;
  const bool predict = sensitivity_.size() == count * stride && last_.size() == now.size();
  std::vector<double> change(used, 0.0);
  if (predict) {
    for (int k = 0; k < used; ++k) change[k] = now[k] - last_[k];
  } else {
    sensitivity_.assign(count * stride, 0.0);
  }
  const PreparedJoint prepared = PrepareJoint(p);
  const bool angles_only = !residuals;
  const SamplePass pass{&prepared,   samples_,    begin_,        end_,
                        &columns,    predict,     change.data(), sensitivity_.data(),
                        compressed_, angles_only, residuals,     jacobian};
  Eigen::MatrixXd normal;
  Eigen::VectorXd gradient;
  double squares = 0.0;
  bool ok = false;
  switch (p.type) {
    case JointType::kSpherical:
      ok = RunSamples<3, 6>(pass, &normal, &gradient, &squares);
      break;
    case JointType::kUniversal:
      ok = RunSamples<2, 12>(pass, &normal, &gradient, &squares);
      break;
    case JointType::kRevolute:
      ok = RunSamples<1, 12>(pass, &normal, &gradient, &squares);
      break;
    case JointType::kRigid:
      ok = true;
      break;
  }
  if (!ok) return false;
  *squares_out = squares;
  if (angles_only || !compressed_) return true;

  // The samples' Gauss–Newton information in used + 1 numbers: a square root R of JᵀJ
  // (RᵀR = JᵀJ), r̃ with Rᵀr̃ = Jᵀr, and one last residual carrying the rest of |r|², so the
  // cost, the gradient and JᵀJ Levenberg–Marquardt works from are exactly the samples' own.
  // (Once per evaluation, so heap-sized matrices cost nothing that shows.)
  Eigen::Map<Eigen::VectorXd> out(residuals, used + 1);
  out.setZero();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normal);
  const Eigen::VectorXd& lambda = eigen.eigenvalues();
  const double floor = kNullEigenvalue * std::max(lambda.maxCoeff(), 0.0);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> root(
      jacobian, used + 1, used);
  root.setZero();
  for (int k = 0; k < used; ++k) {
    if (!(lambda[k] > floor)) continue;
    const double sqrt_lambda = std::sqrt(lambda[k]);
    root.row(k) = sqrt_lambda * eigen.eigenvectors().col(k).transpose();
    out[k] = eigen.eigenvectors().col(k).dot(gradient) / sqrt_lambda;
  }
  out[used] = std::sqrt(std::max(0.0, squares - out.head(used).squaredNorm()));
  return true;
}

bool ProjectedSamplesCost::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  const std::vector<int> sizes = StructureBlockSizes(samples_->fixed.type);
  std::vector<double> now = Flatten(parameters, sizes);
  if (now != last_ || last_residuals_.empty()) {
    // Keep the angles of the point being left: Ceres ends on a rejected candidate or on one
    // whose gain is below tolerance, and then returns the point before it (SolveAnglesAt).
    KeepAngles(&kept_angles_);
    kept_ = last_;
    kept_squares_ = last_squares_;
    last_residuals_.assign(num_residuals(), 0.0);
    last_jacobian_.assign(static_cast<std::size_t>(num_residuals()) * used_, 0.0);
    if (!EvaluateSamples(now, last_residuals_.data(), last_jacobian_.data(), &last_squares_)) {
      last_.clear();
      last_residuals_.clear();
      sensitivity_.clear();
      return false;
    }
    last_ = std::move(now);
  }
  std::copy(last_residuals_.begin(), last_residuals_.end(), residuals);
  if (!jacobians) return true;
  for (std::size_t b = 0, first = 0; b < sizes.size(); first += sizes[b], ++b) {
    if (!jacobians[b]) continue;
    for (int row = 0; row < num_residuals(); ++row) {
      const double* from = last_jacobian_.data() + static_cast<std::size_t>(row) * used_ + first;
      std::copy(from, from + sizes[b], jacobians[b] + static_cast<std::size_t>(row) * sizes[b]);
    }
  }
  return true;
}

void ProjectedSamplesCost::KeepAngles(std::vector<double>* angles) const {
  const int dof = DegreesOfFreedom(samples_->fixed.type);
  angles->resize((end_ - begin_) * dof);
  for (std::size_t i = begin_; i < end_; ++i) {
    const double* theta = samples_->angles + samples_->angle_offset[i];
    std::copy(theta, theta + dof, angles->data() + (i - begin_) * dof);
  }
}

void ProjectedSamplesCost::RestoreAngles(const std::vector<double>& angles) const {
  const int dof = DegreesOfFreedom(samples_->fixed.type);
  for (std::size_t i = begin_; i < end_; ++i) {
    const double* from = angles.data() + (i - begin_) * dof;
    std::copy(from, from + dof, samples_->angles + samples_->angle_offset[i]);
  }
}

bool ProjectedSamplesCost::SolveAnglesAt(double const* const* parameters, double* squares) const {
  const std::vector<double> now = Flatten(parameters, StructureBlockSizes(samples_->fixed.type));
  double sum = 0.0;
  if (now == last_ && !last_residuals_.empty()) {
    sum = last_squares_;
  } else if (now == kept_ && !kept_.empty()) {
    RestoreAngles(kept_angles_);
    sum = kept_squares_;
  } else if (!EvaluateSamples(now, nullptr, nullptr, &sum)) {
    return false;
  }
  // (The cached evaluation, if any, is no longer the angles'.)
  if (now != last_) {
    last_.clear();
    last_residuals_.clear();
    sensitivity_.clear();
  }
  if (squares) *squares = sum;
  return true;
}

int ProjectedSamplesCost::PredictAnglesAt(double const* const* parameters,
                                          double solve_past) const {
  const std::vector<int> sizes = StructureBlockSizes(samples_->fixed.type);
  const std::vector<double> now = Flatten(parameters, sizes);
  const int dof = DegreesOfFreedom(samples_->fixed.type);
  const int pad = used_ + used_ % 2;
  const std::size_t count = end_ - begin_;
  if (last_.size() != now.size() || sensitivity_.size() != count * dof * pad) return -1;
  JointParameters p = samples_->fixed;
  BindParameters(parameters, &p);
  const PreparedJoint prepared = PrepareJoint(p);
  int solved = 0;
  for (std::size_t i = 0; i < count; ++i) {
    // (RunSamples' layout: per sample Dof × Pad, column-major; row-major for one angle, which
    // is the same order.)
    const double* response = sensitivity_.data() + i * dof * pad;
    double* theta = samples_->angles + samples_->angle_offset[begin_ + i];
    double move[3] = {0, 0, 0};
    for (int c = 0; c < used_; ++c) {
      const double change = now[c] - last_[c];
      for (int k = 0; k < dof; ++k) move[k] += response[c * dof + k] * change;
    }
    double largest = 0.0;
    for (int k = 0; k < dof; ++k) {
      theta[k] += move[k];
      largest = std::max(largest, std::abs(move[k]));
    }
    if (largest <= solve_past) continue;
    if (!SolveSampleAngles(prepared, samples_->data[begin_ + i], theta)) {
      return -1;
    }
    ++solved;
  }
  Forget();
  return solved;
}

void ProjectedSamplesCost::Forget() const {
  last_.clear();
  last_residuals_.clear();
  sensitivity_.clear();
  kept_.clear();
}

bool ProjectedSamplesCost::LastInformationAt(double const* const* parameters, Eigen::MatrixXd* root,
                                             Eigen::VectorXd* residual) const {
  if (!compressed_ || last_residuals_.empty()) return false;
  if (Flatten(parameters, StructureBlockSizes(samples_->fixed.type)) != last_) return false;
  *root = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      last_jacobian_.data(), num_residuals(), used_);
  *residual = Eigen::Map<const Eigen::VectorXd>(last_residuals_.data(), num_residuals());
  return true;
}

}  // namespace humsynth::synth::internal
