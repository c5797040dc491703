// Joint angles of real captures move no faster than their markers: neither a parametrisation's
// singularity (an S joint's gimbal lock) nor a direction the markers barely see may make a hinge
// spin while the body is still.

#include <gtest/gtest.h>
#include <humsynth/synth/capture/capture_reader.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

// Nearest the middle angles (every third value from index 1) come to an odd multiple of 90°.
double GimbalMargin(const Trajectory& t, std::size_t first) {
  const std::size_t h = t.hinges.size();
  double margin = M_PI / 2;
  for (int f = 0; f < t.FrameCount(); ++f) {
    const double middle = t.angles[f * h + first + 1];
    if (std::isnan(middle)) continue;
    margin = std::min(margin, std::abs(std::remainder(middle - M_PI / 2, M_PI)));
  }
  return margin;
}

TEST(SynthesizeSkeleton, SphericalAnglesStayClearOfGimbalLockOrSaySo) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // HDM05's walk: its upper-arm clusters swap and jump, so the segment frames' rotations, which
  // synthesis chose the shoulders' axes for, are not the marker fit's; with those axes the fit's
  // left shoulder passed within 0.1° of gimbal lock, and its hinges turned at 340 rad/s.
  const std::string path =
      (testing::SharedDir() / "mocap/hdm05_mm_walk_floor/HDM_mm_01-02_03_120.c3d").string();
  const SynthesisResult r = SynthesizeSkeleton(ReadCapture(path).frames);
  std::size_t column = 0;
  int spherical = 0;
  for (const SkeletonJoint& joint : r.skeleton.joints) {
    const std::size_t first = column;
    column += DegreesOfFreedom(joint.type);
    if (joint.type != JointType::kSpherical) continue;
    ++spherical;
    const double margin = GimbalMargin(r.trajectory, first);
    const bool said = std::any_of(
        joint.observability.begin(), joint.observability.end(),
        [](const std::string& s) { return s.rfind("the S decomposition came within", 0) == 0; });
    // 10°: the observability statements' own threshold for saying so.
    EXPECT_TRUE(margin >= 10.0 * M_PI / 180 || said)
        << joint.name << " comes within " << margin * 180 / M_PI << "° unsaid";
    EXPECT_FALSE(said && margin >= 10.0 * M_PI / 180) << joint.name << " said but clear";
  }
  EXPECT_EQ(spherical, 6);  // lumbar, neck, shoulders, hips
  const int rechosen = static_cast<int>(
      std::count_if(r.messages.begin(), r.messages.end(), [](const std::string& m) {
        return m.find(": S axes chosen again from the marker fit's rotations") !=
               std::string::npos;
      }));
  EXPECT_GE(rechosen, 1);
}

TEST(SynthesizeSkeleton, AStaticTrialsHingesStayStill) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // Plug-in Gait's static trial: the subject stands with straight arms, where the shoulder's
  // and the elbow's hinges about the humerus are collinear and the upper-arm markers, nearly on
  // that line, barely see the humerus' rotation. A standing subject turns no hinge at 30 rad/s
  // (a quarter of a radian between two of its 120 Hz frames).
  const std::string path =
      (testing::SharedDir() / "mocap/pig_walk_pycgm/Static_trial.c3d").string();
  const SynthesisResult r = SynthesizeSkeleton(ReadCapture(path).frames);
  const Trajectory& t = r.trajectory;
  const std::size_t h = t.hinges.size();
  ASSERT_GT(t.FrameCount(), 100);
  for (std::size_t k = 0; k < h; ++k) {
    double fastest = 0.0;
    int at = 0;
    for (int f = 1; f < t.FrameCount(); ++f) {
      const double rate = std::abs(t.angles[f * h + k] - t.angles[(f - 1) * h + k]) /
                          (t.time_s[f] - t.time_s[f - 1]);
      if (rate > fastest) fastest = rate, at = f;
    }
    EXPECT_LE(fastest, 30.0) << t.hinges[k] << " at frame " << at;
  }
}

}  // namespace
}  // namespace humsynth::synth
