#include <humsynth/sim/mujoco_model.h>
#include <humsynth/sim/offscreen_renderer.h>
#include <humsynth/synth/base/input_error.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "internal/egl_context.h"

namespace humsynth::sim {
namespace {

// The largest picture side: MuJoCo's offscreen renderbuffer under llvmpipe allows 16384, and a
// report never needs more than a few thousand.
constexpr int kMaxSide = 8192;

int NamedId(const mjModel& model, mjtObj type, const std::string& name, const char* option) {
  const int id = mj_name2id(&model, type, name.c_str());
  if (id < 0)
    throw InputError(std::string("render option ") + option + ": the model has no " +
                     (type == mjOBJ_CAMERA ? "camera" : "body") + " named '" + name + "'");
  return id;
}

}  // namespace

void RenderOptions::Validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("render option " + what);
  };
  require(width > 0 && width <= kMaxSide && height > 0 && height <= kMaxSide,
          "size: " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1.." +
              std::to_string(kMaxSide));
  require(distance_m > 0 && distance_m < 1e3,
          "distance_m: " + std::to_string(distance_m) + " is not in (0, 1000)");
  require(std::abs(elevation_deg) <= 90,
          "elevation_deg: " + std::to_string(elevation_deg) + " is outside -90..90");
  require(std::abs(azimuth_deg) <= 360 * 4,
          "azimuth_deg: " + std::to_string(azimuth_deg) + " is not a finite angle in degrees");
  require(msaa_samples >= 0 && msaa_samples <= 16,
          "msaa_samples: " + std::to_string(msaa_samples) + " is outside 0..16");
  require(max_overlays >= 0 && max_overlays <= 1000000,
          "max_overlays: " + std::to_string(max_overlays) + " is outside 0..1000000");
}

Overlay Overlay::Sphere(const Eigen::Vector3d& centre_world, double radius_m,
                        const std::array<float, 4>& rgba) {
  return {Shape::kSphere, centre_world, centre_world, radius_m, rgba};
}

Overlay Overlay::Capsule(const Eigen::Vector3d& from_world, const Eigen::Vector3d& to_world,
                         double radius_m, const std::array<float, 4>& rgba) {
  return {Shape::kCapsule, from_world, to_world, radius_m, rgba};
}

std::vector<Overlay> FrameTriad(const synth::DualQuaterniond& T_world_frame, double length_m,
                                double radius_m) {
  const Eigen::Vector3d origin_world = T_world_frame.translation();
  const Eigen::Matrix3d R_world_frame = T_world_frame.rotation().toRotationMatrix();
  static const std::array<std::array<float, 4>, 3> kAxisRgba = {
      {{0.9f, 0.1f, 0.1f, 1.0f}, {0.1f, 0.8f, 0.1f, 1.0f}, {0.15f, 0.3f, 1.0f, 1.0f}}};
  std::vector<Overlay> triad;
  for (int axis = 0; axis < 3; ++axis)
    triad.push_back(Overlay::Capsule(origin_world,
                                     origin_world + length_m * R_world_frame.col(axis), radius_m,
                                     kAxisRgba[axis]));
  return triad;
}

struct OffscreenRenderer::State {
  RenderOptions options;
  ModelPtr model;
  std::unique_ptr<internal::EglContext> gl;
  mjvScene scene;
  mjvCamera camera;
  mjvOption visual;
  mjrContext context;
  int lookat_body = -1;
  std::vector<std::uint8_t> bottom_up;  // mjr_readPixels' row order

  State() {
    mjv_defaultScene(&scene);
    mjv_defaultCamera(&camera);
    mjv_defaultOption(&visual);
    mjr_defaultContext(&context);
  }
  ~State() {
    if (!gl) return;
    // GL objects are freed in the context that made them.
    gl->MakeCurrent();
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    gl->Release();
  }
};

RendererOrError OffscreenRenderer::Create(const mjModel& model, const RenderOptions& options) {
  options.Validate();
  InstallMujocoHandlers();
  auto state = std::make_unique<State>();
  state->options = options;
  state->model.reset(mj_copyModel(nullptr, &model));
  if (!state->model) throw MujocoError("mj_copyModel failed");
  mjModel* m = state->model.get();

  if (!options.camera.empty()) {
    state->camera.type = mjCAMERA_FIXED;
    state->camera.fixedcamid = NamedId(*m, mjOBJ_CAMERA, options.camera, "camera");
  } else {
    state->camera.type = mjCAMERA_FREE;
    state->camera.azimuth = options.azimuth_deg;
    state->camera.elevation = options.elevation_deg;
    state->camera.distance = options.distance_m;
    if (!options.lookat_body.empty())
      state->lookat_body = NamedId(*m, mjOBJ_BODY, options.lookat_body, "lookat_body");
    else
      std::copy_n(m->stat.center, 3, state->camera.lookat);
  }

  const char* switch_word = std::getenv("HUMSYNTH_RENDER");
  if (switch_word && std::strcmp(switch_word, "off") == 0)
    return {nullptr, "rendering is switched off (HUMSYNTH_RENDER=off in the environment)"};

  std::string error;
  state->gl = internal::EglContext::Create(error);
  if (!state->gl) return {nullptr, "no offscreen OpenGL: " + error};
  state->gl->MakeCurrent();

  // The offscreen buffer's size and sampling are read by mjr_makeContext, so set them first.
  m->vis.global.offwidth = options.width;
  m->vis.global.offheight = options.height;
  m->vis.quality.offsamples = options.msaa_samples;
  // Without shadows the shadow map is never drawn; the scene's 4096² would still be allocated.
  if (!options.shadows) m->vis.quality.shadowsize = 256;
  // Room for the model's geoms, its sites and MuJoCo's decor (generously), then the overlays.
  mjv_makeScene(m, &state->scene, m->ngeom + 4 * m->nsite + 1000 + options.max_overlays);
  state->scene.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  state->scene.flags[mjRND_REFLECTION] = options.reflections ? 1 : 0;
  try {
    mjr_makeContext(m, &state->context, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &state->context);
  } catch (const MujocoError& e) {
    // E.g. MuJoCo's GL loader finding no usable OpenGL: no pictures, not a crash.
    return {nullptr, std::string("MuJoCo could not start rendering: ") + e.what()};
  }
  if (state->context.currentBuffer != mjFB_OFFSCREEN || state->context.offWidth < options.width ||
      state->context.offHeight < options.height) {
    return {nullptr, "MuJoCo could not make a " + std::to_string(options.width) + "x" +
                         std::to_string(options.height) + " offscreen buffer (got " +
                         std::to_string(state->context.offWidth) + "x" +
                         std::to_string(state->context.offHeight) + ")"};
  }
  state->bottom_up.resize(std::size_t(options.width) * options.height * 3);
  return {std::unique_ptr<OffscreenRenderer>(new OffscreenRenderer(std::move(state))), ""};
}

OffscreenRenderer::OffscreenRenderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
OffscreenRenderer::~OffscreenRenderer() = default;

const RenderOptions& OffscreenRenderer::options() const { return state_->options; }
mjModel& OffscreenRenderer::model() { return *state_->model; }

Image OffscreenRenderer::Render(mjData& data, const std::vector<Overlay>& overlays) {
  return Render(data, overlays, state_->options.width, state_->options.height);
}

Image OffscreenRenderer::Render(mjData& data, const std::vector<Overlay>& overlays, int width,
                                int height) {
  State& s = *state_;
  if (width <= 0 || height <= 0 || width > s.options.width || height > s.options.height)
    throw InputError("Render: " + std::to_string(width) + "x" + std::to_string(height) +
                     " does not fit the renderer's " + std::to_string(s.options.width) + "x" +
                     std::to_string(s.options.height));
  const int room = s.options.max_overlays;
  if (static_cast<int>(overlays.size()) > room)
    throw InputError("Render: " + std::to_string(overlays.size()) +
                     " overlays, but RenderOptions::max_overlays is " + std::to_string(room));
  s.gl->MakeCurrent();
  const mjModel* m = s.model.get();
  if (s.lookat_body >= 0) std::copy_n(data.xpos + 3 * s.lookat_body, 3, s.camera.lookat);
  mjv_updateScene(m, &data, &s.visual, nullptr, &s.camera, mjCAT_ALL, &s.scene);

  for (const Overlay& overlay : overlays) {
    if (s.scene.ngeom >= s.scene.maxgeom)
      throw InputError("Render: the scene is full (" + std::to_string(s.scene.maxgeom) +
                       " geoms) before every overlay was added");
    mjvGeom* g = s.scene.geoms + s.scene.ngeom++;
    const mjtNum size[3] = {overlay.radius_m, overlay.radius_m, overlay.radius_m};
    const mjtNum* from = overlay.from_world.data();
    mjv_initGeom(g, mjGEOM_SPHERE, size, from, nullptr, overlay.rgba.data());
    if (overlay.shape == Overlay::Shape::kCapsule) {
      const mjtNum* to = overlay.to_world.data();
      mjv_makeConnector(g, mjGEOM_CAPSULE, overlay.radius_m, from[0], from[1], from[2], to[0],
                        to[1], to[2]);
    }
    g->category = mjCAT_DECOR;
    // A little self-light keeps thin axes readable in shade.
    g->emission = 0.3f;
  }

  // The lower left corner of the offscreen buffer; MuJoCo takes the aspect ratio from it.
  const mjrRect viewport = {0, 0, width, height};
  mjr_render(viewport, &s.scene, &s.context);
  mjr_readPixels(s.bottom_up.data(), nullptr, viewport, &s.context);

  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(std::size_t(width) * height * 3);
  const std::size_t row_bytes = std::size_t(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::copy_n(&s.bottom_up[std::size_t(image.height - 1 - y) * row_bytes], row_bytes,
                &image.rgb[std::size_t(y) * row_bytes]);
  return image;
}

}  // namespace humsynth::sim
