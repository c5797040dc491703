#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/synthetic/performer.h>
#include <humsynth/synth/framing/segment_fit.h>

#include <cmath>
#include <limits>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::Sampler;
using ::testing::HasSubstr;
using ::testing::Not;

// Noise-free rigid clusters are fitted exactly up to rounding: a few hundred operations on
// coordinates of a few metres give ~1e-13 m; 1e-9 m holds that with room.
constexpr double kExactTol = 1e-9;

TEST(FitRigidMotion, RecoversAKnownMotion) {
  Sampler sampler;
  for (int i = 0; i < 100; ++i) {
    const DualQuaterniond motion = sampler.Displacement();
    std::vector<Eigen::Vector3d> a, b;
    for (int k = 0; k < 3 + i % 4; ++k) {
      a.push_back(sampler.Vector(0.2));
      b.push_back(motion.transformPoint(a.back()));
    }
    const RigidFit fit = FitRigidMotion(a, b);
    ASSERT_TRUE(fit.valid);
    EXPECT_LE(RotationError(DualQuaterniond::FromRotation(fit.rotation), motion), 1e-12);
    EXPECT_LE((fit.translation - motion.translation()).norm(), 1e-12);
    EXPECT_LE(fit.rms_m, 1e-12);
  }
}

TEST(FitRigidMotion, HalfTurnsAndSymmetricClusters) {
  // A half turn has w = 0 and symmetric clusters give Horn's matrix repeated eigenvalues in
  // other places: the fast eigenvector path must still land on the right rotation.
  const std::vector<Eigen::Vector3d> square = {
      {0.1, 0.1, 0}, {-0.1, 0.1, 0}, {-0.1, -0.1, 0}, {0.1, -0.1, 0}, {0, 0, 0.05}};
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0),
                                      Eigen::Vector3d(1, 1, 0).normalized()}) {
    for (double angle : {M_PI, M_PI / 2, 1e-9, 0.0}) {
      const DualQuaterniond motion = DualQuaterniond::FromRotationTranslation(
          Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)), Eigen::Vector3d(0.3, -0.2, 1.0));
      std::vector<Eigen::Vector3d> moved;
      for (const auto& p : square) moved.push_back(motion.transformPoint(p));
      const RigidFit fit = FitRigidMotion(square, moved);
      ASSERT_TRUE(fit.valid);
      EXPECT_LE(RotationError(DualQuaterniond::FromRotation(fit.rotation), motion), 1e-9)
          << "angle " << angle;
      EXPECT_LE(fit.rms_m, 1e-12);
    }
  }
}

TEST(FitRigidMotion, NeedsThreePointsOffALine) {
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(FitRigidMotion(two, two).valid);
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_FALSE(FitRigidMotion(line, line).valid);
}

void ExpectMatchesTruth(const SegmentFrames& fitted, const SegmentFrames& truth, double tol) {
  for (const SegmentTrack& track : truth.segments) {
    const SegmentTrack* fit = fitted.find(track.name);
    ASSERT_NE(fit, nullptr) << track.name;
    for (int f = 0; f < truth.frame_count; ++f) {
      if (!fit->tracked[f]) continue;
      // Poses map segment coordinates to the world: the segment origin is the local zero.
      ASSERT_LE(PositionError(fit->pose[f], track.pose[f]), tol) << track.name << " frame " << f;
      ASSERT_LE(RotationError(fit->pose[f], track.pose[f]), tol) << track.name << " frame " << f;
    }
  }
}

TEST(FitSegmentFrames, NoiseFreePerformerIsReproducedExactly) {
  for (PerformerMotion motion :
       {PerformerMotion::kWalk, PerformerMotion::kRom, PerformerMotion::kDance}) {
    PerformerOptions options;
    options.motion = motion;
    options.frames = 240;
    const Performer p = GeneratePerformer(options);
    const SegmentFrames fitted = FitSegmentFrames(p.markers, p.marker_set);
    EXPECT_EQ(fitted.reference_frame, 0);
    ASSERT_EQ(fitted.segments.size(), 15u);
    EXPECT_TRUE(fitted.messages.empty()) << fitted.messages.front();
    for (const SegmentTrack& track : fitted.segments) {
      EXPECT_EQ(track.TrackedCount(), options.frames) << track.name;
      // At the reference every segment frame is world-aligned at its cluster centroid.
      EXPECT_LE(RotationError(track.pose[0], DualQuaterniond::Identity()), 1e-12) << track.name;
    }
    ExpectMatchesTruth(fitted, p.true_segments, kExactTol);
  }
}

TEST(FitSegmentFrames, GapsLeaveFramesUntrackedNeverInvented) {
  PerformerOptions options;
  options.frames = 300;
  options.gaps = 0.3;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames fitted = FitSegmentFrames(p.markers, p.marker_set);
  int untracked = 0;
  for (const SegmentTrack& track : fitted.segments) {
    const auto* labels = p.marker_set.find(track.name);
    for (int f = 0; f < options.frames; ++f) {
      int visible = 0;
      for (const std::string& label : *labels)
        visible += p.markers.Visible(f, p.markers.MarkerIndex(label));
      EXPECT_EQ(track.tracked[f] != 0, visible >= 3) << track.name << " frame " << f;
      if (!track.tracked[f]) {
        ++untracked;
        EXPECT_TRUE(std::isnan(track.residual_m[f]));
      }
    }
  }
  EXPECT_GT(untracked, 0);  // 30 % gaps in runs must hide some clusters
  ExpectMatchesTruth(fitted, p.true_segments, kExactTol);  // any 3 exact markers give the pose
}

TEST(FitSegmentFrames, MarkerHiddenAtTheReferenceIsCarriedBack) {
  PerformerOptions options;
  options.frames = 50;
  Performer p = GeneratePerformer(options);
  const int hidden = p.markers.MarkerIndex("thigh_l_2");
  for (int f = 0; f < 10; ++f) p.markers.position(f, hidden).setConstant(std::nan(""));
  const SegmentFrames fitted = FitSegmentFrames(p.markers, p.marker_set);
  EXPECT_EQ(fitted.reference_frame, 0);
  EXPECT_EQ(fitted.find("thigh_l")->markers.size(), 4u);
  ExpectMatchesTruth(fitted, p.true_segments, kExactTol);
}

TEST(FitSegmentFrames, NoiseGivesErrorsOfTheNoiseLevel) {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 400;
  options.noise_mm = 1.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames fitted = FitSegmentFrames(p.markers, p.marker_set);
  ErrorStatistics position;
  double residual_sum = 0;
  int residual_count = 0;
  for (const SegmentTrack& truth : p.true_segments.segments) {
    const SegmentTrack* fit = fitted.find(truth.name);
    for (int f = 0; f < options.frames; ++f) {
      position.Add(PositionError(fit->pose[f], truth.pose[f]));
      residual_sum += fit->residual_m[f];
      ++residual_count;
    }
  }
  // The origin is a centroid of 4 markers each with σ = 1 mm per axis: its error is
  // σ·sqrt(3/4) ≈ 0.87 mm rms in 3D, plus as much again from the noisy reference shape
  // (frame 0), so ≈ 1.2 mm. Rotation errors move the origin little (it is the centroid).
  EXPECT_GT(position.Rms(), 0.6e-3);
  EXPECT_LT(position.Rms(), 2.0e-3);
  // The RMS residual of 4 points after a 6-parameter fit of 12 coordinates: σ·sqrt(12−6)/2
  // ≈ 1.2 mm per point in 3D, with the reference shape's noise adding up to as much again.
  EXPECT_GT(residual_sum / residual_count, 0.8e-3);
  EXPECT_LT(residual_sum / residual_count, 2.5e-3);
}

TEST(FitSegmentFrames, YUpFilesGiveTheSameWorld) {
  PerformerOptions options;
  options.frames = 60;
  const Performer p = GeneratePerformer(options);
  MarkerCapture y_up = p.markers;
  for (Eigen::Vector3d& v : y_up.positions) v = UpAxisRotation('y').transpose() * v;
  SegmentFitOptions fit_options;
  fit_options.up = 'y';
  ExpectMatchesTruth(FitSegmentFrames(y_up, p.marker_set, fit_options), p.true_segments, kExactTol);
  y_up.up_axis = 'y';  // the file's own convention is used when no --up is given
  ExpectMatchesTruth(FitSegmentFrames(y_up, p.marker_set), p.true_segments, kExactTol);
}

TEST(FitSegmentFrames, SegmentsWithTooFewMarkersAreLeftOutWithAMessage) {
  PerformerOptions options;
  options.frames = 20;
  const Performer p = GeneratePerformer(options);
  MarkerSet set = p.marker_set;
  for (auto& [segment, labels] : set.segments) {
    if (segment == "thigh_l") labels = {"thigh_l_1"};
    if (segment == "foot_r") labels.push_back("RTOE");
  }
  const SegmentFrames fitted = FitSegmentFrames(p.markers, set);
  EXPECT_EQ(fitted.find("thigh_l"), nullptr);
  EXPECT_NE(fitted.find("foot_r"), nullptr);
  std::string all;
  for (const std::string& m : fitted.messages) all += m + "\n";
  EXPECT_THAT(all,
              HasSubstr("thigh_l: 1 of its markers in the file (thigh_l_1), at least 3 needed"));
  EXPECT_THAT(all, HasSubstr("foot_r: marker RTOE not in the file"));
}

TEST(FitSegmentFrames, AFrameThatJumpsIsNamedWithItsMarkers) {
  // Noise-free walk: no segment turns anywhere near 50 rad/s, so nothing is said. Then, with the
  // left forearm on 3 markers as the CMU set's upper arm is, two of them swap labels from frame
  // 60 to 89, as a labelling slip does: the fitted frame flips into frame 60 and back into frame
  // 90, and the message says so, naming the markers.
  PerformerOptions options;
  options.frames = 120;
  options.motion = PerformerMotion::kWalk;
  Performer p = GeneratePerformer(options);
  MarkerSet set = p.marker_set;
  std::vector<std::string> labels;
  for (auto& [segment, names] : set.segments) {
    if (segment != "forearm_l") continue;
    names.resize(3);
    labels = names;
  }
  const auto said = [&](const MarkerCapture& capture) {
    std::string all;
    for (const std::string& m : FitSegmentFrames(capture, set).messages) all += m + "\n";
    return all;
  };
  EXPECT_THAT(said(p.markers), Not(HasSubstr("faster than")));
  const int a = p.markers.MarkerIndex(labels[0]), b = p.markers.MarkerIndex(labels[1]);
  for (int f = 60; f < 90; ++f) std::swap(p.markers.position(f, a), p.markers.position(f, b));
  const std::string all = said(p.markers);
  EXPECT_THAT(all, HasSubstr("forearm_l: its frame turns faster than 50 rad/s between 2 pairs"));
  EXPECT_THAT(all, ::testing::ContainsRegex("into frame (60|90)"));
  EXPECT_THAT(all, HasSubstr("(" + labels[0] + ", " + labels[1] + ", " + labels[2] + ")"));
}

// Plug-in Gait and CMU put two markers on the thigh; the hip centre completes the cluster.
MarkerSet WithTwoThighMarkers(MarkerSet set) {
  for (auto& [segment, labels] : set.segments) {
    if (segment == "thigh_l" || segment == "thigh_r") labels.resize(2);
  }
  return set;
}

TEST(FitSegmentFrames, TwoMarkerThighIsCompletedWithTheHipCentre) {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 400;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames fitted = FitSegmentFrames(p.markers, WithTwoThighMarkers(p.marker_set));
  ASSERT_NE(fitted.find("thigh_l"), nullptr);
  EXPECT_THAT(fitted.messages.front(), HasSubstr("completed with the hip_l centre"));
  // Exact data lie exactly on the spheres; the 5x5 normal equations square a condition number
  // of ~1e3 (marker radii ~0.3 m about a centre ~1 m from the origin), so ~1e-10 m, and the
  // thigh's pose from three points 0.1–0.3 m apart inherits that: 1e-7 is a safe bound.
  for (const char* name : {"thigh_l", "thigh_r"}) {
    const SegmentTrack* fit = fitted.find(name);
    const SegmentTrack* truth = p.true_segments.find(name);
    for (int f = 0; f < options.frames; ++f) {
      ASSERT_TRUE(fit->tracked[f]);
      ASSERT_LE(RotationError(fit->pose[f], truth->pose[f]), 1e-7) << name << " frame " << f;
    }
  }
}

TEST(FitSegmentFrames, TwoMarkerThighWithNoise) {
  PerformerOptions options;
  options.motion = PerformerMotion::kWalk;
  options.frames = 600;
  options.noise_mm = 1.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames fitted = FitSegmentFrames(p.markers, WithTwoThighMarkers(p.marker_set));
  const SegmentTrack* fit = fitted.find("thigh_l");
  const SegmentTrack* truth = p.true_segments.find("thigh_l");
  ASSERT_NE(fit, nullptr);
  ErrorStatistics rotation;
  for (int f = 0; f < options.frames; ++f)
    rotation.Add(RotationError(fit->pose[f], truth->pose[f]));
  // Three points: the two markers carry σ = 1 mm in the frame and again in the reference shape
  // (σ·√2 ≈ 1.4 mm); the fitted centre's own error is smaller (1,200 samples). The rotation
  // about the line through two of the points is set by the third one's distance from that line,
  // at least the marker radius (~0.07 m): 1.4 mm / 0.07 m ≈ 0.02 rad, with a factor 2 for the
  // worst geometry of a random seed, so 0.05 rad rms; a wrong centre gives tenths of a radian.
  EXPECT_LT(rotation.Rms(), 0.05);
}

TEST(FitSegmentFrames, ReferenceFrameOption) {
  PerformerOptions options;
  options.frames = 20;
  const Performer p = GeneratePerformer(options);
  SegmentFitOptions fit_options;
  fit_options.reference_frame = 7;
  const SegmentFrames fitted = FitSegmentFrames(p.markers, p.marker_set, fit_options);
  EXPECT_EQ(fitted.reference_frame, 7);
  for (const SegmentTrack& track : fitted.segments) {
    EXPECT_LE(RotationError(track.pose[7], DualQuaterniond::Identity()), 1e-12);
  }
  fit_options.reference_frame = 20;
  try {
    FitSegmentFrames(p.markers, p.marker_set, fit_options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--reference-frame 20"));
  }
}

}  // namespace
}  // namespace humsynth::synth
