// Offscreen rendering speed (EGL surfaceless, Mesa llvmpipe without a GPU): frames per second at
// 640x480 with the default options (no shadows, no MSAA) of the avatar alone and in the run
// folder's scene, bare and with every captured segment frame drawn as a triad; with shadows and
// 4x MSAA for comparison; and the first frame apart (EGL, driver, buffers, shader compilation),
// the fixed cost a report pays once per process and, smaller, once per renderer.

#include <benchmark/benchmark.h>
#include <humsynth/mjcf_export/avatar_mjcf.h>
#include <humsynth/mjcf_export/scene_mjcf.h>
#include <humsynth/sim/mujoco_model.h>
#include <humsynth/sim/offscreen_renderer.h>
#include <humsynth/synth/synthetic/performer.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace {

using namespace humsynth;

struct Setup {
  synth::Performer performer;
  sim::ModelPtr model;  // the avatar alone
  sim::ModelPtr scene;  // in scene.xml's floor (reflective, checker texture), lights and sky
  sim::DataPtr data;
  std::vector<sim::Overlay> triads;
};

const Setup& GetSetup() {
  static std::unique_ptr<Setup> setup;
  if (!setup) {
    setup = std::make_unique<Setup>();
    synth::PerformerOptions options;
    options.motion = synth::PerformerMotion::kWalk;
    options.frames = 10;
    setup->performer = synth::GeneratePerformer(options);
    setup->model =
        sim::LoadModelFromString(mjcf_export::AvatarToMjcf(setup->performer.truth), "avatar.xml");
    // The scene includes avatar.xml by file name, so both go to disk.
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "humsynth_render_bench";
    std::filesystem::create_directories(dir);
    mjcf_export::WriteAvatar((dir / "avatar.xml").string(), setup->performer.truth);
    setup->scene = sim::LoadModelFromFile(mjcf_export::WriteScene(dir.string()));
    setup->data = sim::MakeData(*setup->model);
    mj_forward(setup->model.get(), setup->data.get());
    for (const synth::SegmentTrack& track : setup->performer.true_segments.segments)
      for (const sim::Overlay& axis : sim::FrameTriad(track.pose[0], 0.12, 0.006))
        setup->triads.push_back(axis);
  }
  return *setup;
}

sim::RenderOptions View(bool fancy) {
  sim::RenderOptions view;
  view.camera = "track";
  view.shadows = fancy;
  view.msaa_samples = fancy ? 4 : 0;
  return view;
}

// Frames per second; arg 0 bare, 1 with the triads; `fancy` turns shadows and MSAA on. The
// scene and the avatar alone have the same joints, so one mjData serves both.
void RenderFrames(benchmark::State& state, bool fancy, bool scene) {
  const Setup& s = GetSetup();
  sim::RendererOrError made =
      sim::OffscreenRenderer::Create(scene ? *s.scene : *s.model, View(fancy));
  if (!made) {
    state.SkipWithError(made.error.c_str());
    return;
  }
  const std::vector<sim::Overlay> none;
  const std::vector<sim::Overlay>& overlays = state.range(0) ? s.triads : none;
  made.renderer->Render(*s.data, overlays);  // the first frame is timed below, not here
  for (auto _ : state) benchmark::DoNotOptimize(made.renderer->Render(*s.data, overlays));
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Render640x480(benchmark::State& state) { RenderFrames(state, false, false); }
BENCHMARK(BM_Render640x480)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// What the report draws: the scene, with the triads.
void BM_Render640x480Scene(benchmark::State& state) { RenderFrames(state, false, true); }
BENCHMARK(BM_Render640x480Scene)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Render640x480ShadowsMsaa(benchmark::State& state) { RenderFrames(state, true, true); }
BENCHMARK(BM_Render640x480ShadowsMsaa)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// A new renderer and its first picture once the process has rendered before (display, driver
// and shaders warm): what each further call of RenderMotionPictures pays up front. Arg 1: the
// scene, whose textures are uploaded by mjr_makeContext.
void BM_CreateAndFirstFrame(benchmark::State& state) {
  const Setup& s = GetSetup();
  for (auto _ : state) {
    sim::RendererOrError made =
        sim::OffscreenRenderer::Create(state.range(0) ? *s.scene : *s.model, View(false));
    if (!made) {
      state.SkipWithError(made.error.c_str());
      return;
    }
    benchmark::DoNotOptimize(made.renderer->Render(*s.data, s.triads));
  }
}
BENCHMARK(BM_CreateAndFirstFrame)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

}  // namespace

// The process's very first renderer and picture, timed before any benchmark runs: later ones reuse
// the EGL display and Mesa's compiled shaders, so this is the cost a one-off `humsynth run` sees.
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const Setup& s = GetSetup();
  const auto start = std::chrono::steady_clock::now();
  sim::RendererOrError made = sim::OffscreenRenderer::Create(*s.scene, View(false));
  const auto created = std::chrono::steady_clock::now();
  if (made) made.renderer->Render(*s.data, s.triads);
  const auto first = std::chrono::steady_clock::now();
  using ms = std::chrono::duration<double, std::milli>;
  if (made)
    std::printf(
        "first renderer in this process: create %.1f ms, first 640x480 frame of the scene %.1f "
        "ms\n",
        ms(created - start).count(), ms(first - created).count());
  else
    std::printf("no renderer: %s\n", made.error.c_str());
  made.renderer.reset();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
