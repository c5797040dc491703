// The report's pictures of a generated performer on the avatar exported from its true skeleton.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/mjcf_export/avatar_mjcf.h>
#include <humsynth/sim/motion_pictures.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/synthetic/performer.h>
#include <stdlib.h>

#include <set>

#include "mujoco_fixture.h"
#include "render_support.h"
#include "support/test_support.h"

namespace humsynth::sim {
namespace {

using humsynth::sim::testing::CountRed;
using humsynth::testing::ThrowsInputErrorWith;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class MotionPicturesTest : public MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    synth::PerformerOptions options;
    options.motion = synth::PerformerMotion::kWalk;
    options.frames = 20;
    options.seed = 3;
    performer_ = synth::GeneratePerformer(options);
    model_ = LoadModelFromString(mjcf_export::AvatarToMjcf(performer_.truth), "avatar.xml");
  }
  // Small pictures: the checks need pixels, not detail, and llvmpipe is a CPU.
  static PictureOptions Small() {
    PictureOptions options;
    options.view.width = 160;
    options.view.height = 120;
    options.strip_frame_width = 50;
    options.strip_frame_height = 80;
    return options;
  }
  synth::Performer performer_;
  ModelPtr model_;
};

TEST(EvenlySpacedFrames, IncludesBothEndsWithoutRepeats) {
  EXPECT_THAT(EvenlySpacedFrames(20, 4), ElementsAre(0, 6, 13, 19));
  EXPECT_THAT(EvenlySpacedFrames(3, 8), ElementsAre(0, 1, 2));
  EXPECT_THAT(EvenlySpacedFrames(5, 1), ElementsAre(0));
  EXPECT_TRUE(EvenlySpacedFrames(0, 4).empty());
  EXPECT_TRUE(EvenlySpacedFrames(5, 0).empty());
}

TEST_F(MotionPicturesTest, RendersTheMomentsAndTheStrip) {
  const MotionPictures pictures =
      RenderMotionPictures(*model_, performer_.truth_trajectory, performer_.true_segments, Small());
  if (!pictures.rendered) GTEST_SKIP() << "no offscreen GL on this machine: " << pictures.message;
  ASSERT_EQ(pictures.pictures.size(), 5u);
  std::vector<int> frames;
  for (int k = 0; k < 4; ++k) {
    const Picture& moment = pictures.pictures[k];
    EXPECT_EQ(moment.name, "moment_" + std::to_string(k + 1));
    EXPECT_THAT(moment.caption, HasSubstr("of 20"));
    EXPECT_EQ(moment.image.width, 160);
    EXPECT_EQ(moment.image.height, 120);
    frames.push_back(moment.frame);
    // The avatar's skin is not red; the captured frames' x axes are.
    EXPECT_GT(CountRed(moment.image), 5) << moment.name << ": the captured triads are drawn";
  }
  EXPECT_THAT(frames, ElementsAre(0, 6, 13, 19));
  const Picture& strip = pictures.pictures[4];
  EXPECT_EQ(strip.name, "strip");
  EXPECT_EQ(strip.image.width, 8 * 50);
  EXPECT_EQ(strip.image.height, 80);
  // A walk moves the body: the first and last frame of the strip differ.
  const Image& s = strip.image;
  int differing = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < 50; ++x) differing += s.pixel(x, y)[0] != s.pixel(x + 7 * 50, y)[0] ? 1 : 0;
  EXPECT_GT(differing, 20);
}

TEST_F(MotionPicturesTest, TheAvatarIsInTheMiddleOfThePicture) {
  // The same moment with the avatar's geoms fully transparent: what differs is the avatar, and
  // the track camera must put it in the middle half of the picture.
  PictureOptions options = Small();
  options.strip_frames = 0;
  options.moments = 1;
  const MotionPictures with =
      RenderMotionPictures(*model_, performer_.truth_trajectory, performer_.true_segments, options);
  if (!with.rendered) GTEST_SKIP() << "no offscreen GL on this machine: " << with.message;
  ModelPtr invisible(mj_copyModel(nullptr, model_.get()));
  for (int g = 0; g < invisible->ngeom; ++g) invisible->geom_rgba[4 * g + 3] = 0.0f;
  const MotionPictures without = RenderMotionPictures(*invisible, performer_.truth_trajectory,
                                                      performer_.true_segments, options);
  ASSERT_TRUE(without.rendered) << without.message;
  const Image& a = with.pictures.at(0).image;
  const Image& b = without.pictures.at(0).image;
  int inside = 0, outside = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const bool differs = a.pixel(x, y)[1] != b.pixel(x, y)[1];
      const bool middle = x >= a.width / 4 && x < 3 * a.width / 4;
      (middle ? inside : outside) += differs ? 1 : 0;
    }
  EXPECT_GT(inside, 200) << "the avatar covers a good part of the middle";
  EXPECT_GT(inside, 3 * outside) << "and little of the sides";
}

TEST_F(MotionPicturesTest, BadTrajectoryIsTheReplaysInputError) {
  synth::Trajectory short_one = performer_.truth_trajectory;
  short_one.hinges.pop_back();
  short_one.angles.clear();
  for (int f = 0; f < performer_.truth_trajectory.FrameCount(); ++f)
    for (std::size_t h = 0; h < short_one.hinges.size(); ++h)
      short_one.angles.push_back(performer_.truth_trajectory.Angle(f, static_cast<int>(h)));
  EXPECT_TRUE(ThrowsInputErrorWith(
      [&] { RenderMotionPictures(*model_, short_one, performer_.true_segments, Small()); },
      {"trajectory.csv"}));
  PictureOptions bad = Small();
  bad.moments = -1;
  EXPECT_TRUE(ThrowsInputErrorWith(
      [&] {
        RenderMotionPictures(*model_, performer_.truth_trajectory, performer_.true_segments, bad);
      },
      {"moments: -1"}));
}

TEST_F(MotionPicturesTest, NoGlMeansNoPicturesAndAReason) {
  setenv("HUMSYNTH_RENDER", "off", 1);
  const MotionPictures pictures =
      RenderMotionPictures(*model_, performer_.truth_trajectory, performer_.true_segments, Small());
  unsetenv("HUMSYNTH_RENDER");
  EXPECT_FALSE(pictures.rendered);
  EXPECT_TRUE(pictures.pictures.empty());
  EXPECT_THAT(pictures.message, HasSubstr("HUMSYNTH_RENDER=off"));
}

}  // namespace
}  // namespace humsynth::sim
