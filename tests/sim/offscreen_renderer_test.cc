// Headless rendering of a tiny scene: real pixels from MuJoCo and Mesa, checked where the camera
// model says they must land.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/sim/offscreen_renderer.h>
#include <humsynth/synth/base/input_error.h>
#include <stdlib.h>

#include <cmath>
#include <set>

#include "mujoco_fixture.h"
#include "render_support.h"
#include "support/test_support.h"

namespace humsynth::sim {
namespace {

using humsynth::sim::testing::CountRed;
using humsynth::sim::testing::IsRed;
using humsynth::testing::ThrowsInputErrorWith;

// A grey floor, a blue box beside the origin of body `pelvis` (at z = 1), nothing red, and a camera
// 4 m above the plane z = 1 looking straight down with image right = world +x, image up = +y.
constexpr const char* kSceneXml = R"(
<mujoco>
  <visual><headlight ambient="0.4 0.4 0.4" diffuse="0.5 0.5 0.5"/></visual>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <camera name="above" pos="0 0 5" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <body name="pelvis" pos="0 0 1">
      <freejoint name="root"/>
      <geom type="box" size="0.1 0.1 0.1" pos="-0.8 0 0" rgba="0.2 0.3 0.9 1"/>
    </body>
  </worldbody>
</mujoco>)";

class OffscreenRendererTest : public MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = LoadModelFromString(kSceneXml, "scene.xml");
    data_ = MakeData(*model_);
    mj_forward(model_.get(), data_.get());
  }
  RenderOptions Small() const {
    RenderOptions options;
    options.width = 320;
    options.height = 240;
    return options;
  }
  ModelPtr model_;
  DataPtr data_;
};

const std::array<float, 4> kRed = {1.0f, 0.0f, 0.0f, 1.0f};

TEST_F(OffscreenRendererTest, PictureHasTheRequestedSizeAndMoreThanOneColour) {
  RendererOrError made = OffscreenRenderer::Create(*model_, Small());
  HUMSYNTH_REQUIRE_RENDERER(made);
  const Image image = made.renderer->Render(*data_);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  ASSERT_EQ(image.rgb.size(), 320u * 240u * 3u);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < image.height; y += 4)
    for (int x = 0; x < image.width; x += 4) {
      const std::uint8_t* p = image.pixel(x, y);
      colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  EXPECT_GT(colours.size(), 3u) << "a floor, a box and the background at least";
  EXPECT_EQ(CountRed(image), 0) << "nothing in the scene is red";
}

TEST_F(OffscreenRendererTest, RedOverlayLandsWhereTheCameraProjectsIt) {
  RenderOptions options = Small();
  options.camera = "above";
  RendererOrError made = OffscreenRenderer::Create(*model_, options);
  HUMSYNTH_REQUIRE_RENDERER(made);

  const Image without = made.renderer->Render(*data_);
  EXPECT_EQ(CountRed(without), 0);

  // A short capsule along y centred at (0.5, 0.3, 1), 4 m below the camera. A pinhole with a 45°
  // vertical field of view puts it f·(0.5, 0.3)/4 from the centre, f = (h/2)/tan(22.5°), with
  // image rows counted downwards from the top.
  const Eigen::Vector3d centre(0.5, 0.3, 1.0);
  const Image with = made.renderer->Render(
      *data_, {Overlay::Capsule(centre - Eigen::Vector3d(0, 0.05, 0),
                                centre + Eigen::Vector3d(0, 0.05, 0), 0.05, kRed)});
  const double f = 120.0 / std::tan(22.5 * M_PI / 180.0);
  const double expected_x = 160.0 + f * 0.5 / 4.0, expected_y = 120.0 - f * 0.3 / 4.0;
  double sum_x = 0, sum_y = 0;
  int red = 0;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x)
      if (IsRed(with.pixel(x, y))) {
        sum_x += x + 0.5;
        sum_y += y + 0.5;
        ++red;
      }
  // The capsule is 0.1 x 0.2 m: about 7 x 14 pixels, a hundred pixels or so.
  ASSERT_GT(red, 40);
  EXPECT_LT(red, 300);
  // Within two pixels: rasterization and shading at the rim move the centroid by less.
  EXPECT_NEAR(sum_x / red, expected_x, 2.0);
  EXPECT_NEAR(sum_y / red, expected_y, 2.0);
  EXPECT_TRUE(IsRed(with.pixel(static_cast<int>(expected_x), static_cast<int>(expected_y))));
}

TEST_F(OffscreenRendererTest, FreeCameraLooksAtTheBodyAndTriadsAreDrawn) {
  RendererOrError made = OffscreenRenderer::Create(*model_, Small());
  HUMSYNTH_REQUIRE_RENDERER(made);
  // Move the body: the camera follows it, so a triad at the body's origin is at the centre.
  data_->qpos[0] = 1.0;
  data_->qpos[1] = -0.5;
  mj_forward(model_.get(), data_.get());
  const synth::DualQuaterniond T_world_body = synth::DualQuaterniond::FromRotationTranslation(
      Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.0, -0.5, 1.0));
  const Image image = made.renderer->Render(*data_, FrameTriad(T_world_body, 0.4, 0.03));
  EXPECT_GT(CountRed(image), 30) << "the triad's x axis";
  // The triad's origin is the image centre; its axes start there, so red is near it.
  bool red_near_centre = false;
  for (int dy = -12; dy <= 12; ++dy)
    for (int dx = -12; dx <= 12; ++dx) red_near_centre |= IsRed(image.pixel(160 + dx, 120 + dy));
  EXPECT_TRUE(red_near_centre);
}

TEST_F(OffscreenRendererTest, TwoRenderersLiveSideBySide) {
  RendererOrError first = OffscreenRenderer::Create(*model_, Small());
  HUMSYNTH_REQUIRE_RENDERER(first);
  const Image before = first.renderer->Render(*data_);
  {
    RenderOptions other = Small();
    other.width = 100;
    other.height = 80;
    RendererOrError second = OffscreenRenderer::Create(*model_, other);
    ASSERT_TRUE(second) << second.error;
    EXPECT_EQ(second.renderer->Render(*data_).width, 100);
  }
  // The second one's end must not take the shared EGL display with it.
  EXPECT_EQ(first.renderer->Render(*data_).rgb, before.rgb);
}

TEST_F(OffscreenRendererTest, TooManyOverlaysAreBadInput) {
  RenderOptions options = Small();
  options.max_overlays = 2;
  RendererOrError made = OffscreenRenderer::Create(*model_, options);
  HUMSYNTH_REQUIRE_RENDERER(made);
  const Overlay dot = Overlay::Sphere(Eigen::Vector3d::Zero(), 0.1, kRed);
  EXPECT_TRUE(ThrowsInputErrorWith(
      [&] {
        made.renderer->Render(*data_, {dot, dot, dot});
      },
      {"3 overlays, but RenderOptions::max_overlays is 2"}));
}

TEST_F(OffscreenRendererTest, BadOptionsAreInputErrors) {
  RenderOptions options = Small();
  options.width = 0;
  EXPECT_TRUE(
      ThrowsInputErrorWith([&] { OffscreenRenderer::Create(*model_, options); }, {"size: 0x240"}));
  options = Small();
  options.distance_m = std::nan("");
  EXPECT_TRUE(
      ThrowsInputErrorWith([&] { OffscreenRenderer::Create(*model_, options); }, {"distance_m"}));
  options = Small();
  options.camera = "nowhere";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { OffscreenRenderer::Create(*model_, options); },
                                   {"no camera named 'nowhere'"}));
  options = Small();
  options.lookat_body = "thorax";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { OffscreenRenderer::Create(*model_, options); },
                                   {"no body named 'thorax'"}));
}

TEST_F(OffscreenRendererTest, SwitchedOffIsAnErrorMessageNotAnException) {
  setenv("HUMSYNTH_RENDER", "off", 1);
  const RendererOrError made = OffscreenRenderer::Create(*model_, Small());
  unsetenv("HUMSYNTH_RENDER");
  EXPECT_FALSE(made);
  EXPECT_THAT(made.error, ::testing::HasSubstr("HUMSYNTH_RENDER=off"));
}

}  // namespace
}  // namespace humsynth::sim
