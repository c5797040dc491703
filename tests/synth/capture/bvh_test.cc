#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/capture/bvh.h>
#include <humsynth/synth/base/input_error.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = M_PI / 180.0;

// A root with 6 channels (rotation order ZXY) and an elbow with rotation order YXZ, in cm.
constexpr const char* kArm =
    "HIERARCHY\r\n"
    "ROOT Shoulder\n"
    "{\n"
    "  OFFSET 1 2 3\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Elbow\n"
    "  {\n"
    "    OFFSET 0 -30 0\n"
    "    CHANNELS 3 Yrotation Xrotation Zrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 -25 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: .0083333\n"
    "0 0 0 0 0 0 0 0 0\n"
    "10 20 30 30 45 60 90 -20 15\n";

Eigen::Matrix3d Rot(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(degrees * kDeg, axis).toRotationMatrix();
}

/// Pose comparison: rotation matrices and translations, both printed on failure.
::testing::AssertionResult PoseNear(const DualQuaterniond& actual,
                                    const Eigen::Isometry3d& expected, double tol) {
  const Eigen::Isometry3d a = actual.toIsometry();
  const double rot = (a.linear() - expected.linear()).norm();
  const double pos = (a.translation() - expected.translation()).norm();
  if (rot <= tol && pos <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "rotation difference " << rot << ", position difference "
                                       << pos << " > " << tol << "\n actual:\n"
                                       << a.matrix() << "\n expected:\n"
                                       << expected.matrix();
}

// Every pose is a handful of products of unit quaternions and 3-vectors of size ≤ 1: each costs a
// few ulp (1e-16), so 1e-12 is a wide margin that still catches any wrong axis or order.
constexpr double kPoseTol = 1e-12;

TEST(BvhReader, HandWrittenArmMatchesIndependentGeometry) {
  const BvhMotion m = ParseBvh(kArm, "arm.bvh", 0.01);
  ASSERT_EQ(m.joints.size(), 3u);
  EXPECT_EQ(m.joints[0].name, "Shoulder");
  EXPECT_EQ(m.joints[1].name, "Elbow");
  EXPECT_EQ(m.joints[2].name, "Elbow_end");
  EXPECT_TRUE(m.joints[2].end_site);
  EXPECT_EQ(m.joints[1].parent, 0);
  EXPECT_EQ(m.joints[1].first_channel, 6);
  EXPECT_EQ(m.channel_count, 9);
  EXPECT_EQ(m.frame_count, 2);
  EXPECT_DOUBLE_EQ(m.frame_time_s, 0.0083333);
  EXPECT_EQ(m.metres_per_unit, 0.01);
  EXPECT_TRUE(testing::MatrixNear(m.joints[1].offset, Eigen::Vector3d(0, -0.30, 0), 1e-17));
  EXPECT_EQ(m.JointIndex("Elbow"), 1);
  EXPECT_EQ(m.JointIndex("Wrist"), -1);

  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  // Frame 0: all channels zero, so poses are the summed offsets.
  Eigen::Isometry3d rest = Eigen::Isometry3d::Identity();
  rest.translation() = Eigen::Vector3d(0.01, 0.02, 0.03);
  EXPECT_TRUE(PoseNear(m.JointPose(0, 0), rest, kPoseTol));
  rest.translation() = Eigen::Vector3d(0.01, -0.28, 0.03);
  EXPECT_TRUE(PoseNear(m.JointPose(0, 1), rest, kPoseTol));
  rest.translation() = Eigen::Vector3d(0.01, -0.53, 0.03);
  EXPECT_TRUE(PoseNear(m.JointPose(0, 2), rest, kPoseTol));

  // Frame 1, by hand: root = T(offset + position) · Rz(30) · Rx(45) · Ry(60);
  // elbow = root · T(0, -0.3, 0) · Ry(90) · Rx(-20) · Rz(15); end = elbow · T(0, -0.25, 0).
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.translation() = Eigen::Vector3d(0.11, 0.22, 0.33);
  root.linear() = Rot(30, z) * Rot(45, x) * Rot(60, y);
  Eigen::Isometry3d elbow_local = Eigen::Isometry3d::Identity();
  elbow_local.translation() = Eigen::Vector3d(0, -0.30, 0);
  elbow_local.linear() = Rot(90, y) * Rot(-20, x) * Rot(15, z);
  const Eigen::Isometry3d elbow = root * elbow_local;
  const Eigen::Isometry3d end = elbow * Eigen::Translation3d(0, -0.25, 0);
  EXPECT_TRUE(PoseNear(m.JointPose(1, 0), root, kPoseTol));
  EXPECT_TRUE(PoseNear(m.JointPose(1, 1), elbow, kPoseTol));
  EXPECT_TRUE(PoseNear(m.JointPose(1, 2), end, kPoseTol));
  // The forearm is rigid: 25 cm from elbow to end in every frame.
  EXPECT_NEAR((m.JointPose(1, 2).translation() - m.JointPose(1, 1).translation()).norm(), 0.25,
              1e-15);

  EXPECT_THROW(m.JointPose(2, 0), std::invalid_argument);
  EXPECT_THROW(m.JointPose(0, 3), std::invalid_argument);
}

TEST(BvhReader, ChannelsComposeInListedOrderIncludingPositions) {
  // A rotation listed before a translation moves along the rotated axis: Rz(90)·T(1, 0, 0) puts
  // the joint at (0, 1, 0).
  const BvhMotion m = ParseBvh(
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 2 Zrotation Xposition\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.5\n90 1\n",
      "order.bvh", 1.0);
  EXPECT_EQ(m.RateHz(), 2.0);
  EXPECT_TRUE(
      testing::MatrixNear(m.JointPose(0, 0).translation(), Eigen::Vector3d(0, 1, 0), 1e-15));
}

/// A two-joint chain `height` file units tall (root at the top, end site straight down).
std::string Pole(double height) {
  return "HIERARCHY\nROOT Top\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "End Site\n{\nOFFSET 0 " +
         std::to_string(-height) + " 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0\n";
}

TEST(BvhReader, GuessesTheLengthUnitFromStandingHeightAndNotesIt) {
  struct Case {
    double height;
    double metres_per_unit;
  };
  for (const Case& c : {Case{1.75, 1.0}, Case{172.0, 0.01}, Case{1650.0, 0.001}, Case{68.0, 0.0254},
                        Case{28.0, 0.0254 / 0.45}, Case{24.2, 0.0254 / 0.45}}) {
    SCOPED_TRACE(c.height);
    const BvhMotion m = ParseBvh(Pole(c.height), "pole.bvh");
    EXPECT_DOUBLE_EQ(m.metres_per_unit, c.metres_per_unit);
    EXPECT_THAT(m.notes, ::testing::Contains(HasSubstr("guessed the length unit")));
    EXPECT_NEAR(m.joints[1].offset.norm(), c.height * c.metres_per_unit, 1e-12);
  }
  // An explicit unit is used as given, without a note.
  const BvhMotion given = ParseBvh(Pole(28.0), "pole.bvh", 0.01);
  EXPECT_EQ(given.metres_per_unit, 0.01);
  EXPECT_TRUE(given.notes.empty());
  EXPECT_THROW(ParseBvh(Pole(1.0), "pole.bvh", -1.0), InputError);
}

::testing::AssertionResult ThrowsInputError(const std::string& text,
                                            const std::vector<std::string>& parts) {
  return humsynth::testing::ThrowsInputErrorWith([&] { ParseBvh(text, "/data/bad.bvh", 1.0); },
                                                 parts);
}

/// kArm with the first occurrence of `from` replaced by `to`.
std::string ArmWith(const std::string& from, const std::string& to) {
  std::string s = kArm;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(BvhReader, RejectsUnknownChannelName) {
  EXPECT_TRUE(ThrowsInputError(
      ArmWith("Yrotation Xrotation Zrotation", "Yrotation Wrotation Zrotation"),
      {"/data/bad.bvh: line 9", "unknown channel name 'Wrotation'", "JOINT Elbow"}));
}

TEST(BvhReader, RejectsChannelsCountMismatch) {
  EXPECT_TRUE(ThrowsInputError(ArmWith("CHANNELS 3 Yrotation", "CHANNELS 4 Yrotation"),
                               {"/data/bad.bvh: line 9", "CHANNELS says 4", "lists 3"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("CHANNELS 3 Yrotation", "CHANNELS 2 Yrotation"),
                               {"line 9", "CHANNELS says 2", "more channel names"}));
}

TEST(BvhReader, RejectsAbsurdChannelsCount) {
  EXPECT_TRUE(ThrowsInputError(ArmWith("CHANNELS 3 Yrotation", "CHANNELS 1000000000 Yrotation"),
                               {"line 9", "CHANNELS count '1000000000'", "not 0 to 6"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("CHANNELS 3 Yrotation", "CHANNELS -3 Yrotation"),
                               {"line 9", "not 0 to 6"}));
}

TEST(BvhReader, RejectsMissingBraces) {
  // The elbow's closing brace removed: the root's '}' closes the elbow and MOTION arrives inside
  // the root.
  EXPECT_TRUE(ThrowsInputError(
      ArmWith("    }\n  }\n", "    }\n"),
      {"/data/bad.bvh: line 15", "missing '}' closing ROOT Shoulder", "opened at line 3"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("  JOINT Elbow\n  {\n", "  JOINT Elbow\n"),
                               {"line 7", "expected '{' after JOINT Elbow"}));
  EXPECT_TRUE(ThrowsInputError("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\n",
                               {"line 5", "missing '}' closing ROOT A"}));
}

TEST(BvhReader, RejectsWrongValueCountOnAMotionLine) {
  EXPECT_TRUE(ThrowsInputError(ArmWith("10 20 30 30 45 60 90 -20 15", "10 20 30 30 45 60 90 -20"),
                               {"/data/bad.bvh: line 20", "expected 9 values", "got 8"}));
  EXPECT_TRUE(
      ThrowsInputError(ArmWith("10 20 30 30 45 60 90 -20 15", "10 20 30 30 45 60 90 -20 15 4"),
                       {"line 20", "expected 9 values", "got more"}));
}

TEST(BvhReader, RejectsFramesCountDisagreeingWithLines) {
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frames: 2", "Frames: 3"),
                               {"/data/bad.bvh", "Frames: 3 (line 17)", "after 2 lines"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frames: 2", "Frames: 1"),
                               {"line 20", "more lines of values than Frames: 1"}));
}

TEST(BvhReader, RejectsAbsurdFramesCountBeforeAllocating) {
  EXPECT_TRUE(
      ThrowsInputError(ArmWith("Frames: 2", "Frames: 2000000000"), {"line 17", "cannot fit"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frames: 2", "Frames: 1e300"), {"line 17"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frames: 2", "Frames: -1"), {"line 17"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frames: 2", "Frames: two"), {"line 17"}));
}

TEST(BvhReader, RejectsNonNumericAndNonFiniteValues) {
  EXPECT_TRUE(ThrowsInputError(ArmWith("90 -20 15", "90 abc 15"),
                               {"/data/bad.bvh: line 20", "value 8", "'abc' is not a finite"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("90 -20 15", "90 nan 15"), {"line 20", "'nan'"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("90 -20 15", "90 -inf 15"), {"line 20", "'-inf'"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("OFFSET 0 -30 0", "OFFSET 0 x 0"),
                               {"line 8", "OFFSET of JOINT Elbow", "'x'"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("OFFSET 0 -30 0", "OFFSET 0 inf 0"), {"line 8"}));
}

TEST(BvhReader, RejectsNonPositiveFrameTime) {
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frame Time: .0083333", "Frame Time: 0"),
                               {"/data/bad.bvh: line 18", "not positive"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frame Time: .0083333", "Frame Time: -0.01"),
                               {"line 18", "not positive"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frame Time: .0083333", "Frame Time: nan"), {"line 18"}));
}

TEST(BvhReader, RejectsMissingSectionsAndStrayWords) {
  EXPECT_TRUE(ThrowsInputError("ROOT A\n", {"line 1", "HIERARCHY"}));
  EXPECT_TRUE(ThrowsInputError("HIERARCHY\n", {"MOTION"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("  OFFSET 1 2 3\n", "  OFFSET 1 2 3\n  SCALE 2\n"),
                               {"line 5", "unexpected 'SCALE'"}));
  EXPECT_TRUE(ThrowsInputError(ArmWith("Frames: 2\n", ""), {"line 17", "Frames:"}));
}

TEST(BvhReader, ReadBvhNamesAMissingFile) {
  try {
    ReadBvh("/nonexistent/walk.bvh");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/walk.bvh"));
  }
}

/// Writes `text` to a temporary file and returns its path.
std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(BvhMapping, ReadsAUserMappingFile) {
  const std::string path = TempFile(
      "humsynth_bvhmap_ok.json",
      R"({"format": "humsynth.bvhmap/1", "segments": {"pelvis": "Hips", "thigh_l": "LeftUpLeg"}})");
  const BvhMapping mapping = ReadBvhMapping(path);
  std::filesystem::remove(path);
  ASSERT_EQ(mapping.segment_joint.size(), 2u);
  EXPECT_THAT(
      mapping.segment_joint,
      ::testing::UnorderedElementsAre(std::pair<std::string, std::string>("pelvis", "Hips"),
                                      std::pair<std::string, std::string>("thigh_l", "LeftUpLeg")));
}

TEST(BvhMapping, RejectsBadMappingFilesNamingTheFile) {
  struct Case {
    const char* text;
    const char* says;
  };
  for (const Case& c : {
           Case{R"({"format": "humsynth.bvhmap/1", "segments": {)",
                "byte 46"},  // 46 bytes: the JSON ends mid-object
           Case{R"({"format": "humsynth.bvhmap/2", "segments": {}})", "humsynth.bvhmap/1"},
           Case{R"({"segments": {}})", "\"format\""},
           Case{R"({"format": "humsynth.bvhmap/1", "segments": {"pelvis": 3}})",
                "\"pelvis\" must name"},
           Case{R"({"format": "humsynth.bvhmap/1", "segments": {"torso": "Chest"}})",
                "unknown segment \"torso\""},
           Case{R"({"format": "humsynth.bvhmap/1", "segments": ["Hips"]})", "\"segments\""},
           Case{R"([1, 2])", "object"},
       }) {
    SCOPED_TRACE(c.text);
    const std::string path = TempFile("humsynth_bvhmap_bad.json", c.text);
    try {
      ReadBvhMapping(path);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path));
      EXPECT_THAT(e.what(), HasSubstr(c.says));
    }
    std::filesystem::remove(path);
  }
}

TEST(BvhMapping, CmuMappingCoversEverySegmentOnce) {
  const BvhMapping mapping = CmuBvhMapping();
  ASSERT_EQ(mapping.segment_joint.size(), Segments().size());
  for (const SegmentDef& def : Segments()) {
    EXPECT_EQ(std::count_if(mapping.segment_joint.begin(), mapping.segment_joint.end(),
                            [&](const auto& p) { return p.first == def.name; }),
              1)
        << def.name;
  }
}

TEST(BvhSegmentFrames, HandWrittenArmIsWorldAlignedAtReferenceAndZUp) {
  const BvhMotion m = ParseBvh(kArm, "arm.bvh", 0.01);
  const BvhMapping mapping{
      {{"upper_arm_l", "Shoulder"}, {"forearm_l", "Elbow"}, {"hand_l", "Wrist"}}};
  const SegmentFrames frames = SegmentFramesFromBvh(m, mapping, 'y', 1);
  EXPECT_EQ(frames.source, "arm.bvh");
  EXPECT_EQ(frames.frame_count, 2);
  EXPECT_EQ(frames.reference_frame, 1);
  EXPECT_DOUBLE_EQ(frames.rate_hz, 1.0 / 0.0083333);
  ASSERT_EQ(frames.segments.size(), 2u);
  EXPECT_EQ(frames.segments[0].name, "upper_arm_l");
  EXPECT_EQ(frames.segments[1].name, "forearm_l");
  EXPECT_THAT(frames.messages, ::testing::Contains(HasSubstr("hand_l: joint 'Wrist'")));
  EXPECT_THAT(frames.messages, ::testing::Contains(HasSubstr("pelvis")));

  const Eigen::Matrix3d up = UpAxisRotation('y');
  for (int s = 0; s < 2; ++s) {
    const SegmentTrack& track = frames.segments[s];
    EXPECT_EQ(track.TrackedCount(), 2);
    EXPECT_EQ(track.residual_m, (std::vector<double>{0.0, 0.0}));
    // At the reference: identity rotation, origin at the joint in the Z-up world.
    Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
    expected.translation() = up * m.JointPose(1, s).translation();
    EXPECT_TRUE(PoseNear(track.pose[1], expected, kPoseTol));
    // Frame 0: R_up · R_file(0) · R_file(1)⁻¹ · R_up⁻¹.
    const Eigen::Matrix3d r0 = m.JointPose(0, s).toIsometry().linear();
    const Eigen::Matrix3d r1 = m.JointPose(1, s).toIsometry().linear();
    expected.linear() = up * r0 * r1.transpose() * up.transpose();
    expected.translation() = up * m.JointPose(0, s).translation();
    EXPECT_TRUE(PoseNear(track.pose[0], expected, kPoseTol));
  }
  // File Y up becomes world Z up: the rest-pose elbow is 30 cm below the shoulder in world z.
  EXPECT_NEAR(
      frames.segments[1].pose[0].translation().z() - frames.segments[0].pose[0].translation().z(),
      -0.30, 1e-15);
  EXPECT_THROW(SegmentFramesFromBvh(m, mapping, 'w'), InputError);
  EXPECT_THROW(SegmentFramesFromBvh(m, mapping, 'y', 2), InputError);
}

std::string SharedBvh(const char* name) {
  return (testing::SharedDir() / "mocap" / "cmu_bvh_131" / name).string();
}

TEST(BvhReader, SharedCmuFilesOpenWithTheirCounts) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  struct Case {
    const char* file;
    int frames;
  };
  for (const Case& c : {Case{"131_01.bvh", 994}, Case{"131_03.bvh", 1102}}) {
    SCOPED_TRACE(c.file);
    const BvhMotion m = ReadBvh(SharedBvh(c.file));
    EXPECT_EQ(m.frame_count, c.frames);
    EXPECT_NEAR(m.RateHz(), 120.0, 0.001);  // Frame Time .0083333 is 1/120 rounded to 7 digits
    const auto joints = std::count_if(m.joints.begin(), m.joints.end(),
                                      [](const BvhJoint& j) { return !j.end_site; });
    EXPECT_EQ(joints, 31);
    EXPECT_EQ(m.joints.size(), 31u + 7u);  // and 7 end sites: toes, head, fingers, thumbs
    EXPECT_EQ(m.channel_count, 6 + 30 * 3);
    EXPECT_EQ(m.values.size(), static_cast<std::size_t>(c.frames) * m.channel_count);
    EXPECT_DOUBLE_EQ(m.metres_per_unit, 0.0254 / 0.45);
    EXPECT_THAT(m.notes, ::testing::Contains(HasSubstr("CMU ASF unit")));
    // Per-joint rotation orders differ within the file: legs ZYX, arms ZXY.
    const BvhJoint& knee = m.joints[m.JointIndex("LeftKnee")];
    const BvhJoint& elbow = m.joints[m.JointIndex("LeftElbow")];
    EXPECT_EQ(knee.channels,
              (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kYrotation,
                                       BvhChannel::kXrotation}));
    EXPECT_EQ(elbow.channels,
              (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation,
                                       BvhChannel::kYrotation}));
    for (const auto& [segment, joint] : CmuBvhMapping().segment_joint) {
      EXPECT_GE(m.JointIndex(joint), 0) << segment << " → " << joint;
    }
  }
}

TEST(BvhSegmentFrames, SharedCmuWalkGivesFifteenPlausibleSegments) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const BvhMotion m = ReadBvh(SharedBvh("131_01.bvh"));
  const SegmentFrames frames = SegmentFramesFromBvh(m, CmuBvhMapping(), 'y', 0);
  EXPECT_TRUE(frames.messages.empty()) << frames.messages.front();
  ASSERT_EQ(frames.segments.size(), 15u);
  for (std::size_t s = 0; s < Segments().size(); ++s) {
    const SegmentTrack& track = frames.segments[s];
    EXPECT_EQ(track.name, Segments()[s].name);
    EXPECT_EQ(track.TrackedCount(), 994);
    ASSERT_EQ(track.pose.size(), 994u);
    // World-aligned at the reference: the rotation is the identity up to the rounding of the
    // product R·R⁻¹ over a chain of ~10 joints (a few ulp each).
    EXPECT_TRUE(testing::MatrixNear(track.pose[0].rotation().coeffs(),
                                    Eigen::Quaterniond::Identity().coeffs(), 1e-14))
        << track.name;
  }
  // Z up: the pelvis (Hips) of a standing adult, 16.9 CMU units = 0.95 m at frame 0.
  const double pelvis_z = frames.find("pelvis")->pose[0].translation().z();
  EXPECT_GT(pelvis_z, 0.8);
  EXPECT_LT(pelvis_z, 1.1);
  EXPECT_GT(frames.find("head")->pose[0].translation().z(), pelvis_z + 0.3);
  // Thigh and shank origins are hip and knee: a rigid bone, so one length in every frame. Its
  // value is the LeftKnee offset (about 7.29 CMU units = 0.41 m); constancy is limited by rounding
  // in a chain of products of ~1 m values, 1e-15 each, so 1e-9 m is a very wide margin.
  for (const char* side : {"_l", "_r"}) {
    const SegmentTrack& thigh = *frames.find(std::string("thigh") + side);
    const SegmentTrack& shank = *frames.find(std::string("shank") + side);
    const double length0 = (shank.pose[0].translation() - thigh.pose[0].translation()).norm();
    EXPECT_GT(length0, 0.3);
    EXPECT_LT(length0, 0.6);
    for (int f = 0; f < frames.frame_count; ++f) {
      const double length = (shank.pose[f].translation() - thigh.pose[f].translation()).norm();
      ASSERT_NEAR(length, length0, 1e-9) << side << " frame " << f;
    }
  }
  // Segment frames are joint poses re-expressed: origin = R_up · joint position, every frame.
  const Eigen::Matrix3d up = UpAxisRotation('y');
  const int knee = m.JointIndex("LeftKnee");
  for (int f : {0, 100, 993}) {
    EXPECT_TRUE(testing::MatrixNear(frames.find("shank_l")->pose[f].translation(),
                                    up * m.JointPose(f, knee).translation(), 1e-12));
  }
}

}  // namespace
}  // namespace humsynth::synth
