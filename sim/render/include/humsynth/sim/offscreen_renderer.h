#pragma once

/// Headless pictures of a MuJoCo model (no window, no X): an EGL surfaceless context on Mesa
/// (llvmpipe without a GPU), MuJoCo's own renderer into its offscreen buffer, and extra decor
/// geoms ("overlays") such as the captured segment frames drawn over the avatar.
///
/// Lives in the target humsynth::sim_render, apart from humsynth::sim, so programs that never
/// render do not link EGL. A renderer's GL context is made current on the thread that calls
/// Render; use one renderer from one thread at a time.

#include <humsynth/sim/image.h>
#include <humsynth/sim/mujoco_model.h>
#include <humsynth/synth/math/dual_quaternion.h>
#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace humsynth::sim {

/// What a picture shows and how it is drawn.
struct RenderOptions {
  int width = 640;  ///< pixels, the largest picture; the model's offscreen buffer is made this size
  int height = 480;
  /// A camera of the model, by name (e.g. the avatar's "track"); empty: the free camera below.
  std::string camera;
  /// Free camera: looks at this body's origin in every frame (follows it); empty: at the model's
  /// centre (mjModel::stat.center).
  std::string lookat_body = "pelvis";
  double azimuth_deg = 150.0;    ///< about world Z, MuJoCo's convention (0: looking along +X)
  double elevation_deg = -20.0;  ///< negative looks down
  double distance_m = 3.5;
  /// Shadows and multisampling cost 5x the time a frame under llvmpipe (MUJOCO_NOTES.md), and a
  /// reflective floor (the run folder's scene.xml has one) draws the scene twice: 53 ms a frame
  /// instead of 19 ms here (bench/render_bench). All three are off unless asked for.
  bool shadows = false;
  bool reflections = false;
  int msaa_samples = 0;     ///< 0, or the MSAA sample count of the offscreen buffer
  int max_overlays = 4000;  ///< room kept in the scene for overlays

  /// Throws InputError naming the bad option and its value.
  void Validate() const;
};

/// An extra geom added to the scene after the model's own: a sphere or a capsule, in the world.
struct Overlay {
  enum class Shape { kSphere, kCapsule };
  Shape shape = Shape::kSphere;
  Eigen::Vector3d from_world = Eigen::Vector3d::Zero();  ///< sphere centre, or capsule start
  Eigen::Vector3d to_world = Eigen::Vector3d::Zero();    ///< capsule end (unused for spheres)
  double radius_m = 0.01;
  std::array<float, 4> rgba = {1.0f, 1.0f, 1.0f, 1.0f};

  static Overlay Sphere(const Eigen::Vector3d& centre_world, double radius_m,
                        const std::array<float, 4>& rgba);
  static Overlay Capsule(const Eigen::Vector3d& from_world, const Eigen::Vector3d& to_world,
                         double radius_m, const std::array<float, 4>& rgba);
};

/// A frame's axes as three capsules from its origin, x red, y green, z blue, each `length_m` long
/// (the usual RGB triad). `T_world_frame` is the frame's pose in the world.
std::vector<Overlay> FrameTriad(const synth::DualQuaterniond& T_world_frame, double length_m,
                                double radius_m);

class OffscreenRenderer;

/// A renderer, or why there is none (no EGL display, no OpenGL context, MuJoCo could not make
/// its offscreen buffer, or HUMSYNTH_RENDER=off in the environment).
struct RendererOrError {
  std::unique_ptr<OffscreenRenderer> renderer;  ///< null when rendering is not available
  std::string error;                            ///< empty when `renderer` is set

  explicit operator bool() const { return renderer != nullptr; }
};

class OffscreenRenderer {
 public:
  /// Makes a GL context and MuJoCo's rendering context for a copy of `model` with the picture
  /// size of `options`. A missing GL platform is not an exception: it comes back as `error`, so
  /// a caller (the report) can go on without pictures. Bad options throw InputError, and so does
  /// a `camera` or `lookat_body` the model lacks.
  static RendererOrError Create(const mjModel& model, const RenderOptions& options = {});

  /// Draws `data`'s current state (positions from mj_kinematics or mj_forward on a model with
  /// the same structure as the one given to Create) plus `overlays`, and reads the picture back.
  /// `data` is only read; MuJoCo's mjv_updateScene takes it non-const. Throws InputError when the
  /// overlays exceed RenderOptions::max_overlays, MujocoError when MuJoCo fails.
  Image Render(mjData& data, const std::vector<Overlay>& overlays = {});
  /// The same at a smaller size, width x height within RenderOptions' (else InputError), drawn
  /// into a corner of the same buffer: one renderer, and one start-up cost (about half a second
  /// here, mostly mjr_makeContext), serves pictures of several sizes.
  Image Render(mjData& data, const std::vector<Overlay>& overlays, int width, int height);

  const RenderOptions& options() const;
  /// The renderer's own copy of the model. Visual settings (e.g. geom_rgba) may be changed
  /// between Render calls; the structure must not be.
  mjModel& model();

  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

 private:
  struct State;
  explicit OffscreenRenderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace humsynth::sim
