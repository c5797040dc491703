#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/model/body_model.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "framing/internal/two_marker_segments.h"

namespace humsynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One segment's cluster during fitting: the capture's point indices and its reference shape.
struct Cluster {
  std::string segment;
  std::vector<int> points;
  std::vector<std::string> labels;
  std::vector<Eigen::Vector3d> reference;  // world, at the reference frame
  std::vector<bool> known;                 // reference[k] was set
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

std::string Join(const std::vector<std::string>& labels) {
  std::string text;
  for (const std::string& label : labels) text += (text.empty() ? "" : ", ") + label;
  return text;
}

// The unit eigenvector of the largest eigenvalue of Horn's symmetric, traceless 4x4 matrix. Newton
// on the characteristic polynomial λ⁴ − ½tr(M²)λ² − ⅓tr(M³)λ + det M from an upper bound of the
// largest root converges to it monotonically (Theobald's QCP idea); the eigenvector is then the
// largest column of the adjugate of M − λI. A (nearly) repeated top eigenvalue leaves every column
// tiny: Eigen's iterative solver takes over there. Several times faster than the solver alone.
Eigen::Vector4d TopEigenvector(const Eigen::Matrix4d& m, double upper_bound) {
  const Eigen::Matrix4d m2 = m * m;
  const double c2 = -0.5 * m2.trace();
  const double c1 = -(m2.cwiseProduct(m)).sum() / 3.0;
  const double c0 = m.determinant();
  double lambda = upper_bound;
  for (int i = 0; i < 50; ++i) {
    const double l2 = lambda * lambda;
    const double f = (l2 + c2) * l2 + c1 * lambda + c0;
    const double df = 4 * l2 * lambda + 2 * c2 * lambda + c1;
    if (df == 0.0) break;
    const double step = f / df;
    lambda -= step;
    if (std::abs(step) <= 1e-14 * std::abs(lambda)) break;
  }
  const Eigen::Matrix4d a = m - lambda * Eigen::Matrix4d::Identity();
  Eigen::Vector4d best = Eigen::Vector4d::Zero();
  double best_norm = 0.0;
  static constexpr int kOthers[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d column;
    for (int i = 0; i < 4; ++i) {
      Eigen::Matrix3d minor;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) minor(r, c) = a(kOthers[k][r], kOthers[i][c]);
      }
      column[i] = ((k + i) % 2 ? -1.0 : 1.0) * minor.determinant();
    }
    const double norm = column.squaredNorm();
    if (norm > best_norm) best_norm = norm, best = column;
  }
  // Cofactors scale as the cube of the entries; below this the top eigenvalue is degenerate.
  const double scale = upper_bound * upper_bound * upper_bound;
  if (!(best_norm > 1e-16 * scale * scale)) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(m);
    return eig.eigenvectors().col(3);
  }
  return best / std::sqrt(best_norm);
}

// Horn's method on already-gathered point pairs; also checks the spread of `a`.
RigidFit Fit(const Eigen::Vector3d* a, const Eigen::Vector3d* b, int n, double min_spread) {
  RigidFit fit;
  if (n < 3) return fit;
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    ca += a[k];
    cb += b[k];
  }
  ca /= n;
  cb /= n;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double sum_squares = 0.0;  // Σ|a|² + Σ|b|², twice an upper bound of Horn's largest eigenvalue
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d da = a[k] - ca;
    const Eigen::Vector3d db = b[k] - cb;
    s += da * db.transpose();
    cov += da * da.transpose();
    sum_squares += da.squaredNorm() + db.squaredNorm();
  }
  // Points on a line leave the rotation about it free: need a second principal spread.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread;
  spread.computeDirect(cov / n, Eigen::EigenvaluesOnly);
  if (!(spread.eigenvalues()[1] >= min_spread * min_spread)) return fit;

  Eigen::Matrix4d m;
  m << s(0, 0) + s(1, 1) + s(2, 2), s(1, 2) - s(2, 1), s(2, 0) - s(0, 2), s(0, 1) - s(1, 0),  //
      s(1, 2) - s(2, 1), s(0, 0) - s(1, 1) - s(2, 2), s(0, 1) + s(1, 0), s(2, 0) + s(0, 2),   //
      s(2, 0) - s(0, 2), s(0, 1) + s(1, 0), -s(0, 0) + s(1, 1) - s(2, 2), s(1, 2) + s(2, 1),  //
      s(0, 1) - s(1, 0), s(2, 0) + s(0, 2), s(1, 2) + s(2, 1), -s(0, 0) - s(1, 1) + s(2, 2);
  const Eigen::Vector4d q = TopEigenvector(m, 0.5 * sum_squares);
  fit.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  fit.translation = cb - fit.rotation * ca;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += (fit.rotation * a[k] + fit.translation - b[k]).squaredNorm();
  fit.rms_m = std::sqrt(sum / n);
  fit.valid = true;
  return fit;
}

}  // namespace

RigidFit FitRigidMotion(const std::vector<Eigen::Vector3d>& a,
                        const std::vector<Eigen::Vector3d>& b) {
  if (a.size() != b.size()) return {};
  return Fit(a.data(), b.data(), static_cast<int>(a.size()), 1e-9);
}

namespace {
SegmentFrames FitClusters(const MarkerCapture& capture, const MarkerSet& set,
                          const SegmentFitOptions& options, std::vector<std::string> messages);
}  // namespace

WorldMarkers MarkersInWorld(const MarkerCapture& capture, const MarkerSet& set, char up) {
  const Eigen::Matrix3d to_world = UpAxisRotation(up ? up : capture.up_axis);
  WorldMarkers out;
  out.rate_hz = capture.rate_hz;
  std::vector<int> points;
  for (const std::string& label : set.AllLabels()) {
    const int index = capture.MarkerIndex(label);
    if (index < 0) continue;
    out.labels.push_back(label);
    points.push_back(index);
  }
  const int frames = capture.FrameCount();
  out.positions.reserve(static_cast<std::size_t>(frames) * points.size());
  for (int f = 0; f < frames; ++f) {
    for (int index : points) out.positions.push_back(to_world * capture.position(f, index));
  }
  return out;
}

SegmentFrames FitSegmentFrames(const MarkerCapture& capture, const MarkerSet& set,
                               const SegmentFitOptions& options) {
  internal::Completion completion = internal::CompleteTwoMarkerSegments(capture, set, options);
  SegmentFrames out =
      completion.changed
          ? FitClusters(completion.capture, completion.set, options,
                        std::move(completion.messages))
          : FitClusters(capture, set, options, std::move(completion.messages));
  out.source = capture.path;
  // From the capture as read: the virtual markers completion added are not captured markers.
  out.markers = MarkersInWorld(capture, set, options.up);
  return out;
}

namespace {

// Faster than a body segment turns: the quickest human motions (a pitcher's shoulder, a kick)
// reach some tens of rad/s for a moment; 50 rad/s between two frames is a frame that jumped.
constexpr double kJumpRadPerSecond = 50.0;

// Says when a segment's fitted frame turns faster than kJumpRadPerSecond between two tracked
// frames: markers that fix its roll poorly (nearly on a line) or swap labels. Every joint on the
// segment inherits the jump, and a simulation fed its finite differences would too.
std::string JumpMessage(const SegmentTrack& track, const std::vector<std::string>& labels,
                        const MarkerCapture& capture) {
  if (!(capture.rate_hz > 0)) return "";
  int count = 0, worst_frame = -1;
  double worst = 0.0;
  for (std::size_t f = 1; f < track.pose.size(); ++f) {
    if (!track.tracked[f] || !track.tracked[f - 1]) continue;
    const double turn = track.pose[f - 1].rotation().angularDistance(track.pose[f].rotation());
    if (turn * capture.rate_hz <= kJumpRadPerSecond) continue;
    ++count;
    if (turn > worst) worst = turn, worst_frame = static_cast<int>(f);
  }
  if (count == 0) return "";
  char numbers[160];
  std::snprintf(numbers, sizeof numbers,
                "its frame turns faster than %.0f rad/s between %d pair%s of frames, the "
                "largest %.0f° into frame %d",
                kJumpRadPerSecond, count, count == 1 ? "" : "s", worst * 180.0 / M_PI, worst_frame);
  return track.name + ": " + numbers + ": its markers (" + Join(labels) +
         ") fix its roll poorly or swap labels there, and the joints on it jump with it";
}

// The capture's positions in the world frame, once, so every segment reads the same converted
// data.
class WorldPositions {
 public:
  WorldPositions(const MarkerCapture& capture, const Eigen::Matrix3d& to_world)
      : world_(capture.positions.size()), stride_(capture.PointCount()) {
    for (std::size_t i = 0; i < world_.size(); ++i) world_[i] = to_world * capture.positions[i];
  }
  const Eigen::Vector3d& at(int frame, int point) const {
    return world_[static_cast<std::size_t>(frame) * stride_ + point];
  }
  bool Visible(int frame, int point) const { return !at(frame, point).hasNaN(); }

  // A segment can be fitted in a frame when ≥ 3 of its markers are visible there and they are
  // not on a line (the spread test of Fit); the reference frame needs every cluster fittable.
  bool Fittable(const Cluster& c, int frame, double min_spread) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int n = 0;
    for (int p : c.points) {
      if (!Visible(frame, p)) continue;
      const Eigen::Vector3d& x = at(frame, p);
      sum += x;
      outer += x * x.transpose();
      ++n;
    }
    if (n < 3) return false;
    const Eigen::Vector3d mean = sum / n;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread;
    spread.computeDirect(outer / n - mean * mean.transpose(), Eigen::EigenvaluesOnly);
    return spread.eigenvalues()[1] >= min_spread * min_spread;
  }

 private:
  std::vector<Eigen::Vector3d> world_;
  int stride_;
};

// Each segment of the marker set with at least 3 of its markers in the file.
std::vector<Cluster> GatherClusters(const MarkerCapture& capture, const MarkerSet& set,
                                    std::vector<std::string>& messages) {
  std::vector<Cluster> clusters;
  for (const auto& segment : Segments()) {
    const std::vector<std::string>* labels = set.find(segment.name);
    if (!labels) continue;
    Cluster cluster{segment.name, {}, {}, {}, {}, {}};
    std::vector<std::string> absent;
    for (const std::string& label : *labels) {
      const int index = capture.MarkerIndex(label);
      if (index < 0) {
        absent.push_back(label);
      } else {
        cluster.points.push_back(index);
        cluster.labels.push_back(label);
      }
    }
    if (cluster.points.empty()) {
      messages.push_back(segment.name + ": none of its markers (" + Join(absent) +
                         ") in the file: not tracked");
      continue;
    }
    if (!absent.empty()) {
      messages.push_back(segment.name + ": marker" + (absent.size() > 1 ? "s " : " ") +
                         Join(absent) + " not in the file");
    }
    if (cluster.points.size() < 3) {
      messages.push_back(segment.name + ": " + std::to_string(cluster.points.size()) +
                         " of its markers in the file (" + Join(cluster.labels) +
                         "), at least 3 needed: not tracked");
      continue;
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

// The clusters that can be fitted in some frame.
std::vector<Cluster> KeepFittable(std::vector<Cluster>& clusters, const WorldPositions& world,
                                  int frames, double min_spread,
                                  std::vector<std::string>& messages) {
  std::vector<Cluster> kept;
  for (Cluster& c : clusters) {
    bool any = false;
    for (int f = 0; f < frames && !any; ++f) any = world.Fittable(c, f, min_spread);
    if (any) {
      kept.push_back(std::move(c));
    } else {
      messages.push_back(c.segment +
                         ": never 3 markers visible off a line in one frame: not tracked");
    }
  }
  return kept;
}

// The reference frame the options name, which must show every cluster.
int NamedReference(const MarkerCapture& capture, const std::vector<Cluster>& clusters,
                   const WorldPositions& world, int frames, const SegmentFitOptions& options) {
  const int reference = *options.reference_frame;
  if (reference < 0 || reference >= frames) {
    throw InputError(capture.path + ": --reference-frame " + std::to_string(reference) +
                     " is outside the capture's frames 0.." + std::to_string(frames - 1));
  }
  for (const Cluster& c : clusters) {
    if (!world.Fittable(c, reference, options.min_spread_m)) {
      throw InputError(capture.path + ": frame " + std::to_string(reference) + ": segment " +
                       c.segment +
                       " has fewer than 3 visible markers off a line there, so it cannot be "
                       "the reference frame");
    }
  }
  return reference;
}

// The first frame that shows every cluster. When none does, the one that shows the most, and
// the clusters it does not show are left out.
int ChooseReference(std::vector<Cluster>& clusters, const WorldPositions& world, int frames,
                    double min_spread, std::vector<std::string>& messages) {
  int reference = -1;
  for (int f = 0; f < frames && reference < 0; ++f) {
    bool all = true;
    for (const Cluster& c : clusters) all = all && world.Fittable(c, f, min_spread);
    if (all) reference = f;
  }
  if (reference >= 0) return reference;
  int best = -1, best_count = -1;
  for (int f = 0; f < frames; ++f) {
    int n = 0;
    for (const Cluster& c : clusters) n += world.Fittable(c, f, min_spread);
    if (n > best_count) best = f, best_count = n;
  }
  reference = best;
  std::vector<Cluster> seen;
  for (Cluster& c : clusters) {
    if (world.Fittable(c, reference, min_spread)) {
      seen.push_back(std::move(c));
    } else {
      messages.push_back(c.segment + ": not visible at reference frame " +
                         std::to_string(reference) +
                         " (no frame shows every segment): not tracked");
    }
  }
  clusters = std::move(seen);
  return reference;
}

// The cluster's shape at the reference frame. A marker hidden there is carried back from the
// nearest frame that sees it and at least 3 of the markers known at the reference; one never
// seen so is left out.
void ReferenceShape(Cluster& c, const WorldPositions& world, int reference, int frames,
                    double min_spread, std::vector<std::string>& messages) {
  const int n = static_cast<int>(c.points.size());
  c.reference.assign(n, Eigen::Vector3d::Zero());
  c.known.assign(n, false);
  for (int k = 0; k < n; ++k) {
    if (world.Visible(reference, c.points[k])) {
      c.reference[k] = world.at(reference, c.points[k]);
      c.known[k] = true;
    }
  }
  for (int k = 0; k < n; ++k) {
    if (c.known[k]) continue;
    for (int d = 1; d < frames && !c.known[k]; ++d) {
      for (int f : {reference - d, reference + d}) {
        if (f < 0 || f >= frames || c.known[k] || !world.Visible(f, c.points[k])) continue;
        std::vector<Eigen::Vector3d> a, b;
        for (int j = 0; j < n; ++j) {
          if (c.known[j] && world.Visible(f, c.points[j])) {
            a.push_back(c.reference[j]);
            b.push_back(world.at(f, c.points[j]));
          }
        }
        const RigidFit fit = Fit(b.data(), a.data(), static_cast<int>(a.size()),
                                 min_spread);  // frame f → reference
        if (!fit.valid) continue;
        c.reference[k] = fit.rotation * world.at(f, c.points[k]) + fit.translation;
        c.known[k] = true;
      }
    }
  }
  std::vector<std::string> dropped;
  for (int k = n - 1; k >= 0; --k) {
    if (c.known[k]) continue;
    dropped.push_back(c.labels[k]);
    c.points.erase(c.points.begin() + k);
    c.labels.erase(c.labels.begin() + k);
    c.reference.erase(c.reference.begin() + k);
    c.known.erase(c.known.begin() + k);
  }
  if (!dropped.empty()) {
    messages.push_back(c.segment + ": marker" + (dropped.size() > 1 ? "s " : " ") + Join(dropped) +
                       " never seen together with 3 others: left out of the cluster");
  }
  c.centroid = Eigen::Vector3d::Zero();
  for (const auto& p : c.reference) c.centroid += p;
  c.centroid /= static_cast<double>(c.reference.size());
}

// The segment's frame in every frame where its cluster can be fitted, and its markers' mean
// shape in the segment frame.
SegmentTrack Track(const Cluster& c, const WorldPositions& world, int reference, int frames,
                   double min_spread) {
  SegmentTrack track;
  track.name = c.segment;
  track.markers = c.labels;
  track.pose.assign(frames, DualQuaterniond::Identity());
  track.tracked.assign(frames, 0);
  track.residual_m.assign(frames, kNaN);
  const int n = static_cast<int>(c.points.size());
  std::vector<Eigen::Vector3d> a(n), b(n);
  std::vector<Eigen::Vector3d> shape_sum(n, Eigen::Vector3d::Zero());
  std::vector<int> shape_count(n, 0);
  for (int f = 0; f < frames; ++f) {
    int m = 0;
    for (int k = 0; k < n; ++k) {
      if (!world.Visible(f, c.points[k])) continue;
      a[m] = c.reference[k];
      b[m] = world.at(f, c.points[k]);
      ++m;
    }
    const RigidFit fit = Fit(a.data(), b.data(), m, min_spread);
    if (!fit.valid) continue;
    // The segment frame sits at the reference centroid, world-aligned at the reference.
    track.pose[f] = DualQuaterniond::FromRotationTranslation(
        fit.rotation, fit.rotation * c.centroid + fit.translation);
    track.tracked[f] = 1;
    track.residual_m[f] = fit.rms_m;
    if (f == reference) continue;  // the reference frame's own noise is what the mean removes
    const Eigen::Quaterniond back = fit.rotation.conjugate();
    for (int k = 0; k < n; ++k) {
      if (!world.Visible(f, c.points[k])) continue;
      shape_sum[k] += back * (world.at(f, c.points[k]) - fit.translation);
      ++shape_count[k];
    }
  }
  track.marker_shape.resize(n);
  track.reference_markers.resize(n);
  for (int k = 0; k < n; ++k) {
    track.marker_shape[k] =
        shape_count[k] ? Eigen::Vector3d(shape_sum[k] / shape_count[k]) : c.reference[k];
    track.reference_markers[k] = world.Visible(reference, c.points[k])
                                     ? world.at(reference, c.points[k])
                                     : Eigen::Vector3d::Constant(kNaN);
  }
  return track;
}

// The fit itself, for a marker set whose two-marker segments were already completed (or could
// not be); `messages` are what the completion said.
SegmentFrames FitClusters(const MarkerCapture& capture, const MarkerSet& set,
                          const SegmentFitOptions& options, std::vector<std::string> messages) {
  SegmentFrames out;
  out.messages = std::move(messages);
  out.source = capture.path;
  out.rate_hz = capture.rate_hz;
  out.frame_count = capture.FrameCount();
  const int frames = out.frame_count;
  const double min_spread = options.min_spread_m;
  const WorldPositions world(capture, UpAxisRotation(options.up ? options.up : capture.up_axis));

  std::vector<Cluster> clusters = GatherClusters(capture, set, out.messages);
  clusters = KeepFittable(clusters, world, frames, min_spread, out.messages);
  if (clusters.empty()) {
    throw InputError(capture.path + ": no segment of marker set '" + set.name +
                     "' can be tracked (see the messages above for each segment)");
  }
  const int reference = options.reference_frame
                            ? NamedReference(capture, clusters, world, frames, options)
                            : ChooseReference(clusters, world, frames, min_spread, out.messages);
  out.reference_frame = reference;

  for (Cluster& c : clusters) ReferenceShape(c, world, reference, frames, min_spread, out.messages);
  for (const Cluster& c : clusters) {
    SegmentTrack track = Track(c, world, reference, frames, min_spread);
    if (std::string jumps = JumpMessage(track, c.labels, capture); !jumps.empty()) {
      out.messages.push_back(std::move(jumps));
    }
    out.segments.push_back(std::move(track));
  }
  return out;
}

}  // namespace

}  // namespace humsynth::synth
