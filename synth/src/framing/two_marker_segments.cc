#include "framing/internal/two_marker_segments.h"

#include <humsynth/synth/model/body_model.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>

namespace humsynth::synth::internal {
namespace {

constexpr int kMaxSamples = 20000;         // plenty for 5 unknowns; keeps long captures cheap
constexpr double kMaxCentreSigma = 0.015;  // metres: beyond this the virtual marker misleads

struct SphereFit {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double rms_m = 0.0;
  double sigma_m = std::numeric_limits<double>::infinity();  // centre's standard deviation
  int samples = 0;
};

// Points x on spheres about one centre c with radii r_k: |x|² = 2·x·c − (|c|² − r_k²) is linear
// in (c, d_k). Algebraic least squares, exact for exact data.
SphereFit FitSpheres(const std::vector<std::vector<Eigen::Vector3d>>& points) {
  SphereFit fit;
  Eigen::Matrix<double, 5, 5> ata = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> atb = Eigen::Matrix<double, 5, 1>::Zero();
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (const Eigen::Vector3d& x : points[k]) {
      Eigen::Matrix<double, 5, 1> row = Eigen::Matrix<double, 5, 1>::Zero();
      row.head<3>() = 2 * x;
      row[3 + k] = -1;
      ata += row * row.transpose();
      atb += row * x.squaredNorm();
      ++fit.samples;
    }
  }
  if (fit.samples < 10) return fit;
  const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return fit;
  const Eigen::Matrix<double, 5, 1> u = ldlt.solve(atb);
  fit.centre = u.head<3>();
  double sum = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double r2 = fit.centre.squaredNorm() - u[3 + k];
    const double r = std::sqrt(std::max(r2, 0.0));
    for (const Eigen::Vector3d& x : points[k]) sum += std::pow((x - fit.centre).norm() - r, 2);
  }
  fit.rms_m = std::sqrt(sum / fit.samples);
  // Covariance of the centre from the algebraic residuals (|x|² units ≈ 2·r·distance).
  double algebraic = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (const Eigen::Vector3d& x : points[k]) {
      Eigen::Matrix<double, 5, 1> row = Eigen::Matrix<double, 5, 1>::Zero();
      row.head<3>() = 2 * x;
      row[3 + k] = -1;
      algebraic += std::pow(row.dot(u) - x.squaredNorm(), 2);
    }
  }
  const double variance = algebraic / std::max(1, fit.samples - 5);
  const Eigen::Matrix<double, 5, 5> cov =
      variance * ldlt.solve(Eigen::Matrix<double, 5, 5>::Identity());
  // Noise-free data leave no residual; the centre is then as exact as the data.
  const Eigen::Matrix3d centre_cov = cov.topLeftCorner<3, 3>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(centre_cov, Eigen::EigenvaluesOnly);
  fit.sigma_m = std::sqrt(std::max(eig.eigenvalues()[2], 0.0));
  return fit;
}

}  // namespace

Completion CompleteTwoMarkerSegments(const MarkerCapture& capture, const MarkerSet& set,
                                     const SegmentFitOptions& options) {
  Completion out{capture, set, {}, false};
  const char up = options.up ? options.up : capture.up_axis;
  const Eigen::Matrix3d to_world = UpAxisRotation(up);
  for (const JointDef& joint : DefaultJoints()) {
    const std::vector<std::string>* child = set.find(joint.child);
    const std::vector<std::string>* parent = set.find(joint.parent);
    if (!child || !parent) continue;
    std::vector<int> present;
    std::vector<std::string> labels;
    for (const std::string& label : *child) {
      const int index = capture.MarkerIndex(label);
      if (index >= 0) present.push_back(index), labels.push_back(label);
    }
    if (present.size() != 2) continue;

    // The parent's own frames (it has ≥ 3 markers, so this does not recurse further).
    SegmentFrames parent_frames;
    try {
      parent_frames = FitSegmentFrames(capture, MarkerSet{"parent", {{joint.parent, *parent}}},
                                       SegmentFitOptions{up, std::nullopt, options.min_spread_m});
    } catch (const std::exception&) {
      continue;  // the parent cannot be tracked: the child's message says so later
    }
    const SegmentTrack* track = parent_frames.find(joint.parent);
    if (!track) continue;
    const int frames = capture.FrameCount();
    const int stride = std::max(1, frames / kMaxSamples);
    std::vector<std::vector<Eigen::Vector3d>> local(2);
    for (int f = 0; f < frames; f += stride) {
      if (!track->tracked[f]) continue;
      const DualQuaterniond to_parent = track->pose[f].conjugate();
      for (int k = 0; k < 2; ++k) {
        if (!capture.Visible(f, present[k])) continue;
        local[k].push_back(to_parent.transformPoint(to_world * capture.position(f, present[k])));
      }
    }
    const SphereFit fit = FitSpheres(local);
    char detail[200];
    if (!(fit.sigma_m <= kMaxCentreSigma)) {
      std::snprintf(detail, sizeof detail,
                    ": only 2 markers (%s, %s), and the motion about the %s does not determine "
                    "the %s centre (uncertainty %.0f mm over %d samples): not completed",
                    labels[0].c_str(), labels[1].c_str(), joint.parent.c_str(), joint.name.c_str(),
                    1e3 * fit.sigma_m, fit.samples);
      out.messages.push_back(joint.child + detail);
      continue;
    }
    const std::string virtual_label = joint.name + "_centre";
    const int old_points = out.capture.PointCount();
    std::vector<Eigen::Vector3d> positions(static_cast<std::size_t>(frames) * (old_points + 1));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int f = 0; f < frames; ++f) {
      std::copy(out.capture.positions.begin() + static_cast<std::size_t>(f) * old_points,
                out.capture.positions.begin() + static_cast<std::size_t>(f + 1) * old_points,
                positions.begin() + static_cast<std::size_t>(f) * (old_points + 1));
      positions[static_cast<std::size_t>(f) * (old_points + 1) + old_points] =
          track->tracked[f]
              ? Eigen::Vector3d(to_world.transpose() * track->pose[f].transformPoint(fit.centre))
              : Eigen::Vector3d::Constant(nan);
    }
    out.capture.positions = std::move(positions);
    out.capture.labels.push_back(virtual_label);
    out.capture.types.push_back(PointType::kMarker);
    for (auto& [segment, names] : out.set.segments) {
      if (segment == joint.child) names.push_back(virtual_label);
    }
    std::snprintf(detail, sizeof detail,
                  ": only 2 markers (%s, %s): completed with the %s centre fitted from their "
                  "motion about the %s (sphere fit, %d samples, residual %.1f mm, centre ±%.1f mm)",
                  labels[0].c_str(), labels[1].c_str(), joint.name.c_str(), joint.parent.c_str(),
                  fit.samples, 1e3 * fit.rms_m, 1e3 * fit.sigma_m);
    out.messages.push_back(joint.child + detail);
    out.changed = true;
  }
  return out;
}

}  // namespace humsynth::synth::internal
