#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/capture/asf_amc.h>
#include <humsynth/synth/base/input_error.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

// A root with a two-bone chain along +x: upper (length 1 inch·0.45… see units) with a local axis
// turned 90° about z, and lower along +y. Units: length 1 means lengths are in inches.
constexpr const char* kAsf = R"(:version 1.10
:name test
:units
  mass 1.0
  length 1
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name upper
     direction 1 0 0
     length 10
     axis 0 0 90 XYZ
    dof rx ry rz
  end
  begin
     id 2
     name lower
     direction 0 1 0
     length 5
     axis 0 0 0 XYZ
    dof rx
  end
:hierarchy
  begin
    root upper
    upper lower
  end
)";

constexpr double kInch = 0.0254;

TEST(AsfAmc, ReadsTheSkeleton) {
  const AsfSkeleton s = ParseAsf(kAsf, "t.asf");
  ASSERT_EQ(s.bones.size(), 3u);
  EXPECT_EQ(s.bones[0].name, "root");
  EXPECT_EQ(s.bones[1].name, "upper");
  EXPECT_EQ(s.bones[2].parent, 1);
  EXPECT_NEAR(s.bones[1].length_m, 10 * kInch, 1e-15);
  EXPECT_EQ(s.bones[0].dof, (std::vector<int>{3, 4, 5, 0, 1, 2}));
  EXPECT_EQ(s.bones[1].dof, (std::vector<int>{0, 1, 2}));
}

TEST(AsfAmc, PosesFollowTheAcclaimConventions) {
  const AsfSkeleton s = ParseAsf(kAsf, "t.asf");
  // Frame 1: root moved by (1, 2, 3) inches and turned 90° about y; upper rotates rx = 90° about
  // its local x, which its axis (90° about z) turns into the global y; lower flexes 90° about x.
  const AmcMotion m = ParseAmc(
      ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 3 0 90 0\nupper 90 0 0\n"
      "lower 90\n",
      "t.amc", s);
  ASSERT_EQ(m.frame_count, 1);
  const std::vector<DualQuaterniond> p = BonePoses(s, m, 0);
  const Eigen::Matrix3d ry90 =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  // C·Rx(90)·C⁻¹ with C = Rz(90) is a turn of 90° about C·x = y.
  const Eigen::Matrix3d upper = ry90 * ry90;
  const Eigen::Matrix3d lower =
      upper * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d root_at = kInch * Eigen::Vector3d(1, 2, 3);
  EXPECT_LE((p[0].translation() - root_at).norm(), 1e-15);
  EXPECT_LE((p[1].translation() - root_at).norm(), 1e-15);  // upper starts at the root
  const Eigen::Vector3d lower_start = root_at + upper * Eigen::Vector3d(10 * kInch, 0, 0);
  EXPECT_LE((p[2].translation() - lower_start).norm(), 1e-15);
  EXPECT_LE((p[1].rotation().toRotationMatrix() - upper).norm(), 1e-12);
  EXPECT_LE((p[2].rotation().toRotationMatrix() - lower).norm(), 1e-12);
}

TEST(AsfAmc, SegmentFramesAreWorldAlignedAtTheReferenceAndZUp) {
  const AsfSkeleton s = ParseAsf(kAsf, "t.asf");
  const AmcMotion m = ParseAmc(
      "1\nroot 0 0 0 0 0 0\nupper 10 0 0\nlower 5\n2\nroot 0 40 0 0 0 0\n"
      "upper 20 5 0\nlower 30\n",
      "t.amc", s);
  // Only the pelvis (root) maps in this skeleton; the others are named in messages.
  const SegmentFrames f = SegmentFramesFromAsfAmc(s, m, 'y', 0);
  ASSERT_EQ(f.segments.size(), 1u);
  EXPECT_EQ(f.segments[0].name, "pelvis");
  EXPECT_LE(f.segments[0].pose[0].rotation().vec().norm(), 1e-15);
  // 40 inches up along the file's y is 40 inches up along the world's z.
  EXPECT_NEAR(f.segments[0].pose[1].translation().z(), 40 * kInch, 1e-15);
  EXPECT_THAT(f.messages.front(), HasSubstr("bone 'thorax' not in t.asf"));
}

std::string ErrorOf(const std::string& asf, const std::string& amc = "") {
  try {
    const AsfSkeleton s = ParseAsf(asf, "bad.asf");
    if (!amc.empty()) ParseAmc(amc, "bad.amc", s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AsfAmc, MalformedInputIsAnInputErrorNamingFileAndLine) {
  const std::string asf = kAsf;
  EXPECT_THAT(ErrorOf(":version 1\n"), HasSubstr("bad.asf: no :bonedata"));
  std::string bad = asf;
  bad.replace(bad.find("dof rx\n"), 7, "dof rq\n");
  EXPECT_THAT(ErrorOf(bad), HasSubstr("unknown dof 'rq'"));
  bad = asf;
  bad.replace(bad.find("length 5"), 8, "length x5");
  EXPECT_THAT(ErrorOf(bad), HasSubstr("bad.asf: line 25: 'x5' is not a finite number"));
  bad = asf;
  bad.replace(bad.find("upper lower"), 11, "upper elbow");
  EXPECT_THAT(ErrorOf(bad), HasSubstr("'elbow', which :bonedata lacks"));
  bad = asf.substr(0, asf.find(":hierarchy"));
  EXPECT_THAT(ErrorOf(bad), HasSubstr("no :hierarchy"));
  bad = asf;
  bad.replace(bad.find("  end\n  begin"), 6, "");
  EXPECT_THAT(ErrorOf(bad), HasSubstr("'begin' inside a bone"));
  EXPECT_THAT(ErrorOf(asf, "1\nroot 0 0 0 0 0 0\nupper 1 2\n"),
              HasSubstr("bad.amc: line 3: bone 'upper' has 3 dof, the line gives 2 values"));
  EXPECT_THAT(ErrorOf(asf, "1\nroot 0 0 0 0 0 0\nknee 1\n"),
              HasSubstr("bone 'knee' is not in the skeleton"));
  EXPECT_THAT(ErrorOf(asf, "1\nroot 0 0 0 0 0 0\n3\n"), HasSubstr("frame 3 follows frame 1"));
  EXPECT_THAT(ErrorOf(asf, "upper 1 2 3\n"), HasSubstr("before the first frame number"));
  EXPECT_THAT(ErrorOf(asf, "1\nroot 0 0 nan 0 0 0\n"), HasSubstr("'nan' is not a finite number"));
  EXPECT_THAT(ErrorOf(asf, ":DEGREES\n"), HasSubstr("no frames"));
}

TEST(AsfAmc, SharedCmuFilesOpen) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const auto dir = humsynth::testing::SharedDir() / "mocap/cmu_asfamc_07_131";
  for (const auto& [amc, frames] :
       {std::pair{"07_05-walk.amc", 517}, std::pair{"131_04-dance.amc", 1086}}) {
    SCOPED_TRACE(amc);
    const std::string amc_path = (dir / amc).string();
    const std::string asf_path = FindAsfFor(amc_path);
    EXPECT_THAT(asf_path, HasSubstr(std::string(amc).substr(0, std::string(amc).find('_')) + "-"));
    const AsfSkeleton s = ReadAsf(asf_path);
    EXPECT_EQ(s.bones.size(), 31u);  // root + the README's 30 bones
    const AmcMotion m = ReadAmc(amc_path, s);
    EXPECT_EQ(m.frame_count, frames);
    const SegmentFrames f = SegmentFramesFromAsfAmc(s, m);
    ASSERT_EQ(f.segments.size(), 15u);
    // Z up after conversion; the pelvis of a standing adult is 0.8–1.2 m above the feet, and a
    // rigid bone keeps its length: hip to knee is the femur's length in every frame.
    const SegmentTrack* pelvis = f.find("pelvis");
    const SegmentTrack* foot = f.find("foot_l");
    const double height = pelvis->pose[0].translation().z() - foot->pose[0].translation().z();
    EXPECT_GT(height, 0.7);
    EXPECT_LT(height, 1.2);
    const double femur = s.bones[s.BoneIndex("lfemur")].length_m;
    for (int k = 0; k < m.frame_count; k += 50) {
      const double d =
          (f.find("shank_l")->pose[k].translation() - f.find("thigh_l")->pose[k].translation())
              .norm();
      EXPECT_NEAR(d, femur, 1e-9);
    }
  }
}

}  // namespace
}  // namespace humsynth::synth
