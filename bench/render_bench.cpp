// Renderer speed: 2D frames per second at 1280x720 (goal >= 100), 3D frames per second on
// llvmpipe (goal >= 15) and the time to make the video of a recorded trial. The trial is the
// bundled `small` scenario run once into a temporary database (300 steps).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "explora/config.h"
#include "explora/render/gl_view.h"
#include "explora/render/map_view.h"
#include "explora/render/trial_frames.h"
#include "explora/render/video.h"
#include "explora/store.h"
#include "explora/trial.h"

namespace {

using namespace explora;

struct Recorded {
  std::string db;
  std::unique_ptr<Store> store;
  std::unique_ptr<render::TrialFrames> trial;
};

Recorded& recorded() {
  static Recorded r = [] {
    Recorded x;
    x.db = (std::filesystem::temp_directory_path() / ("explora_render_bench_" + std::to_string(::getpid()) + ".db")).string();
    {
      auto store = Store::open(x.db, OpenMode::kReadWrite);
      const Scenario scenario = load_scenario("small");
      TrialConfig config;
      apply_scenario_defaults(config, scenario);
      config.robots = 2;
      config.slam.backend = "ekf";
      config.simulation.max_steps = 300;
      config.recording.grid_every = 10;
      auto recorder = store->make_recorder();
      run_trial(scenario, config, recorder.get());
    }
    x.store = Store::open(x.db, OpenMode::kReadOnly);
    x.trial = render::TrialFrames::load(*x.store, x.store->trials().front().trial_id);
    return x;
  }();
  return r;
}

void BM_Map2dFrame(benchmark::State& state) {
  auto& r = recorded();
  render::MapView view(*r.trial, render::default_style());
  const auto& steps = r.trial->steps();
  std::size_t i = 0;
  for (auto _ : state) {
    const render::Frame frame = r.trial->frame(steps[i++ % steps.size()]);
    benchmark::DoNotOptimize(view.render_image(frame, 1280, 720));
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Map2dFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Gl3dFrame(benchmark::State& state) {
  auto& r = recorded();
  const auto backend = static_cast<render::GlBackend>(state.range(0));
  std::unique_ptr<render::GlView> view;
  try {
    view = std::make_unique<render::GlView>(*r.trial, 1280, 720, backend);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto& steps = r.trial->steps();
  std::size_t i = 0;
  for (auto _ : state) {
    const render::Frame frame = r.trial->frame(steps[i++ % steps.size()]);
    benchmark::DoNotOptimize(view->render_image(frame, render::GlCamera{}));
  }
  state.SetLabel(render::gl_backend_name(backend));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Gl3dFrame)->Arg(static_cast<int>(render::GlBackend::kOsmesa))->Arg(static_cast<int>(render::GlBackend::kEgl))
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// the whole trial, one frame per recorded step, 2D at 1280x720, H.264
void BM_Video2dMp4(benchmark::State& state) {
  auto& r = recorded();
  if (render::find_program("ffmpeg").empty()) {
    state.SkipWithError("ffmpeg is not on PATH");
    return;
  }
  const std::string out = r.db + ".mp4";
  for (auto _ : state) {
    render::MapView view(*r.trial, render::default_style());
    render::VideoWriter video(out, 1280, 720, 20.0);
    for (const int step : r.trial->steps()) {
      cairo_surface_t* image = view.render_image(r.trial->frame(step), 1280, 720);
      video.add_frame(cairo_image_surface_get_data(image), cairo_image_surface_get_stride(image));
    }
    video.close();
  }
  state.counters["frames"] = static_cast<double>(r.trial->steps().size());
  std::filesystem::remove(out);
}
BENCHMARK(BM_Video2dMp4)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove(recorded().db);
  return 0;
}
