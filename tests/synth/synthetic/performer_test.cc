#include <gtest/gtest.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/c3d.h>
#include <humsynth/synth/capture/marker_set.h>
#include <humsynth/synth/capture/trc.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/io/skeleton_json.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/synthetic/performer.h>

#include <cmath>
#include <filesystem>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

constexpr double kDeg = M_PI / 180.0;

PerformerOptions Short(PerformerMotion motion, int frames = 120) {
  PerformerOptions o;
  o.motion = motion;
  o.frames = frames;
  return o;
}

TEST(Performer, IsDeterministicForASeed) {
  const Performer a = GeneratePerformer(Short(PerformerMotion::kDance));
  const Performer b = GeneratePerformer(Short(PerformerMotion::kDance));
  ASSERT_EQ(a.markers.positions.size(), b.markers.positions.size());
  for (std::size_t i = 0; i < a.markers.positions.size(); ++i) {
    ASSERT_EQ(a.markers.positions[i], b.markers.positions[i]);
  }
  PerformerOptions other = Short(PerformerMotion::kDance);
  other.seed = 2;
  EXPECT_NE(GeneratePerformer(other).truth.joints[2].center, a.truth.joints[2].center);
}

TEST(Performer, HasThePapersTopologyAndHumanProportions) {
  const Performer p = GeneratePerformer(Short(PerformerMotion::kWalk));
  ASSERT_EQ(p.truth.joints.size(), 14u);  // 13 joints + the rigid lumbar
  EXPECT_EQ(p.truth.Dof(), 27);
  EXPECT_EQ(p.truth_trajectory.hinges.size(), 27u);
  const auto c = [&](const char* name) { return p.truth.find(name)->center; };
  // Thigh and shank are each about a quarter of a 1.55–1.95 m height (±7 %).
  for (const char* side : {"l", "r"}) {
    const double thigh =
        (c((std::string("hip_") + side).c_str()) - c((std::string("knee_") + side).c_str())).norm();
    EXPECT_GT(thigh, 0.245 * 1.55 * 0.92);
    EXPECT_LT(thigh, 0.245 * 1.95 * 1.08);
  }
  EXPECT_GT(c("neck").z(), c("shoulder_l").z());
  EXPECT_GT(c("shoulder_l").y(), 0.0);  // left is +y
  EXPECT_LT(c("shoulder_r").y(), 0.0);
}

TEST(Performer, HingeAxesAreTiltedFromTheAnatomicalIdeal) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PerformerOptions o = Short(PerformerMotion::kWalk, 10);
    o.seed = seed;
    const Performer p = GeneratePerformer(o);
    for (const SkeletonJoint& joint : p.truth.joints) {
      joint.joint().Validate(1e-9);
      if (joint.type != JointType::kRevolute && joint.type != JointType::kUniversal) continue;
      // The flexion axis is the lateral axis tilted by 3–12°.
      const double tilt = std::acos(std::min(1.0, joint.axes[0].dot(Eigen::Vector3d::UnitY())));
      EXPECT_GE(tilt, 3 * kDeg - 1e-12) << joint.name;
      EXPECT_LE(tilt, 12 * kDeg + 1e-12) << joint.name;
    }
  }
}

TEST(Performer, FrameZeroIsTheReferenceConfiguration) {
  for (PerformerMotion m :
       {PerformerMotion::kWalk, PerformerMotion::kArms, PerformerMotion::kLegs,
        PerformerMotion::kWander, PerformerMotion::kDance, PerformerMotion::kRom}) {
    const Performer p = GeneratePerformer(Short(m, 20));
    for (std::size_t h = 0; h < p.truth_trajectory.hinges.size(); ++h) {
      EXPECT_EQ(p.truth_trajectory.Angle(0, static_cast<int>(h)), 0.0);
    }
    for (const SegmentTrack& track : p.true_segments.segments) {
      EXPECT_LE(RotationError(track.pose[0], DualQuaterniond::Identity()), 1e-15) << track.name;
    }
  }
}

TEST(Performer, JointCentresStayTogetherThroughTheMotion) {
  // The defining property of S and T joints: the centre, carried by the parent segment and by the
  // child segment, is the same point in every frame. (R joints keep their whole axis line.)
  const Performer p = GeneratePerformer(Short(PerformerMotion::kDance, 200));
  for (const SkeletonJoint& joint : p.truth.joints) {
    if (joint.type == JointType::kRigid) continue;
    const SegmentTrack* parent = p.true_segments.find(joint.parent);
    const SegmentTrack* child = p.true_segments.find(joint.child);
    // Both poses are world ← segment; move the centre into each segment's own frame at frame 0.
    const Eigen::Vector3d in_parent = parent->pose[0].conjugate().transformPoint(joint.center);
    const Eigen::Vector3d in_child = child->pose[0].conjugate().transformPoint(joint.center);
    for (int f = 0; f < 200; ++f) {
      const Eigen::Vector3d a = parent->pose[f].transformPoint(in_parent);
      const Eigen::Vector3d b = child->pose[f].transformPoint(in_child);
      ASSERT_LE((a - b).norm(), 1e-12) << joint.name << " frame " << f;
    }
  }
}

TEST(Performer, MotionIsLargeEnoughToSee) {
  const Performer p = GeneratePerformer(Short(PerformerMotion::kRom, 600));
  for (std::size_t h = 0; h < p.truth_trajectory.hinges.size(); ++h) {
    double lo = 0, hi = 0;
    for (int f = 0; f < 600; ++f) {
      lo = std::min(lo, p.truth_trajectory.Angle(f, static_cast<int>(h)));
      hi = std::max(hi, p.truth_trajectory.Angle(f, static_cast<int>(h)));
    }
    EXPECT_GT(hi - lo, 20 * kDeg) << p.truth_trajectory.hinges[h];  // rom moves every hinge
  }
  const Performer walk = GeneratePerformer(Short(PerformerMotion::kWalk, 240));
  const double travelled = (walk.truth_trajectory.root.back().translation() -
                            walk.truth_trajectory.root.front().translation())
                               .norm();
  EXPECT_GT(travelled, 1.5);  // two seconds of walking at 0.75 body heights per stride
}

TEST(Performer, NoiseArtefactAndGapsAsAsked) {
  PerformerOptions o = Short(PerformerMotion::kRom, 600);
  const Performer clean = GeneratePerformer(o);
  o.noise_mm = 2.0;
  const Performer noisy = GeneratePerformer(o);
  double sum2 = 0;
  for (std::size_t i = 0; i < clean.markers.positions.size(); ++i) {
    sum2 += (noisy.markers.positions[i] - clean.markers.positions[i]).squaredNorm();
  }
  // σ per coordinate: the RMS over 3 coordinates and ~36,000 samples is within 1 % of σ·√3.
  EXPECT_NEAR(std::sqrt(sum2 / clean.markers.positions.size()), 2e-3 * std::sqrt(3.0), 2e-5);

  o.noise_mm = 0.0;
  o.sta_mm_per_rad = 10.0;
  const Performer sta = GeneratePerformer(o);
  double worst = 0;
  for (std::size_t i = 0; i < clean.markers.positions.size(); ++i) {
    worst = std::max(worst, (sta.markers.positions[i] - clean.markers.positions[i]).norm());
  }
  // 10 mm/rad times angles of up to ~1.3 rad on up to 3 hinges: centimetres, not metres.
  EXPECT_GT(worst, 5e-3);
  EXPECT_LT(worst, 0.05);
  for (int k = 0; k < clean.markers.PointCount(); ++k) {
    EXPECT_EQ(sta.markers.position(0, k), clean.markers.position(0, k));  // none at the reference
  }

  o.sta_mm_per_rad = 0.0;
  o.gaps = 0.2;
  const Performer gappy = GeneratePerformer(o);
  int missing = 0;
  for (int f = 0; f < 600; ++f) {
    for (int k = 0; k < gappy.markers.PointCount(); ++k) {
      if (!gappy.markers.Visible(f, k)) {
        ++missing;
        EXPECT_GE(f, 3);
      }
    }
  }
  EXPECT_NEAR(missing / double(600 * gappy.markers.PointCount()), 0.2, 0.005);
}

TEST(Performer, FilesReadBackToTheGeneratorsPositions) {
  PerformerOptions o = Short(PerformerMotion::kWander, 200);
  o.gaps = 0.1;
  const Performer p = GeneratePerformer(o);
  const std::string dir =
      (std::filesystem::temp_directory_path() / "humsynth_performer_files").string();
  std::filesystem::remove_all(dir);
  WritePerformer(p, dir);
  const MarkerCapture c3d = ReadC3d(dir + "/capture.c3d");
  MarkerCapture trc = ReadTrc(dir + "/capture.trc");
  ASSERT_EQ(c3d.FrameCount(), 200);
  ASSERT_EQ(trc.FrameCount(), 200);
  EXPECT_EQ(c3d.labels, p.markers.labels);
  EXPECT_EQ(trc.labels, p.markers.labels);
  EXPECT_EQ(trc.up_axis, 'y');
  const Eigen::Matrix3d trc_to_world = UpAxisRotation('y');
  for (std::size_t i = 0; i < p.markers.positions.size(); ++i) {
    const Eigen::Vector3d& truth = p.markers.positions[i];
    if (truth.hasNaN()) {
      EXPECT_TRUE(c3d.positions[i].hasNaN());
      EXPECT_TRUE(trc.positions[i].hasNaN());
      continue;
    }
    // C3D float storage in mm: float32 keeps 24 bits, so |x|·2⁻²⁴ per coordinate (under 0.2 µm
    // within 3 m of the origin). TRC writes mm with 6 decimals: half a nanometre per coordinate.
    const double c3d_tol = std::sqrt(3.0) * truth.cwiseAbs().maxCoeff() * std::ldexp(1.0, -24);
    ASSERT_LE((c3d.positions[i] - truth).norm(), c3d_tol) << i;
    ASSERT_LE((trc_to_world * trc.positions[i] - truth).norm(), std::sqrt(3.0) * 0.5e-9 + 1e-15)
        << i;
  }
  // The marker set and the truth come back too, and fitting the read-back file gives the truth's
  // segment motion to the files' precision (float32 in mm over cluster sizes of ~0.1 m: 1e-5 rad).
  const MarkerSet set = ReadMarkerSet(dir + "/markerset.json");
  EXPECT_EQ(set.segments, p.marker_set.segments);
  EXPECT_EQ(ReadSkeleton(dir + "/truth.json").joints.size(), p.truth.joints.size());
  const SegmentFrames fitted = FitSegmentFrames(c3d, set);
  for (const SegmentTrack& truth : p.true_segments.segments) {
    const SegmentTrack* fit = fitted.find(truth.name);
    ASSERT_NE(fit, nullptr);
    for (int f = 0; f < 200; ++f) {
      if (!fit->tracked[f]) continue;
      ASSERT_LE(RotationError(fit->pose[f], truth.pose[f]), 1e-5) << truth.name << " " << f;
      ASSERT_LE(PositionError(fit->pose[f], truth.pose[f]), 1e-6) << truth.name << " " << f;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Performer, OptionsAreValidated) {
  using Change = void (*)(PerformerOptions&);
  for (Change bad : std::initializer_list<Change>{
           [](PerformerOptions& o) { o.noise_mm = -1; }, [](PerformerOptions& o) { o.gaps = 0.9; },
           [](PerformerOptions& o) { o.frames = 1; }, [](PerformerOptions& o) { o.rate_hz = 0; },
           [](PerformerOptions& o) { o.rate_hz = std::nan(""); }}) {
    PerformerOptions o;
    bad(o);
    EXPECT_THROW(GeneratePerformer(o), InputError);
  }
  EXPECT_THROW(ParsePerformerMotion("jog", "--motion"), InputError);
  EXPECT_EQ(ParsePerformerMotion("rom", "--motion"), PerformerMotion::kRom);
}

}  // namespace
}  // namespace humsynth::synth
