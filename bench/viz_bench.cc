// Video speed: frames per second for a 1280×720 video of the Fig. 2 round (paper_sec5_transitions),
// 1,800 frames (a minute at 30 fps), rendering (EGL/llvmpipe) plus encoding.
// Target: ≥ 60 frames/s, i.e. 1,800 frames in under 30 s (docs/figures.md records measurements).
//
// BM_Fig2VideoDefault is what `ferry render --video` writes with no options: 2× supersampling,
// codec avc1 (H.264 by libx264; mp4v where FFmpeg has no H.264 encoder). Every video case's label
// names the codec and FFmpeg encoder actually used and the file size.
//
// The trajectory is the synthetic round of tests/viz/synthetic_trajectory.h (no physics needed to
// time drawing), or the CSV named by the environment variable FERRY_VIZ_BENCH_TRAJECTORY (e.g. from
// `ferry simulate assets/scenarios/paper_sec5_transitions.yaml`). The playback speed is chosen so
// that round 0 spans exactly 1,800 frames.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "tests/viz/synthetic_trajectory.h"
#include "viz/figures.h"
#include "viz/renderer.h"
#include "viz/video.h"

namespace {
using namespace ferry;

constexpr int kFrames = 1800;

struct Fig2Round {
  scenario::Scenario scenario;
  scenario::Trajectory trajectory;
  viz::FigureOptions options;
  viz::VideoOptions video;
};

const Fig2Round& fig2_round() {
  static const std::unique_ptr<Fig2Round> round = [] {
    auto r = std::make_unique<Fig2Round>();
    r->scenario = scenario::load_scenario(std::filesystem::path(FERRY_ASSETS_DIR) / "scenarios/paper_sec5_transitions.yaml");
    const char* csv = std::getenv("FERRY_VIZ_BENCH_TRAJECTORY");
    r->trajectory = csv != nullptr && *csv != 0 ? scenario::read_trajectory(csv, r->scenario)
                                                : viz::testing::synthetic_trajectory(r->scenario);
    const auto [begin, end] = viz::round_samples(r->trajectory, 0);
    const double duration = r->trajectory.samples[end - 1].t - r->trajectory.samples[begin].t;
    r->options.width = 1280;  // the defaults, stated so that the cases' sizes do not drift with them
    r->options.height = 720;
    r->options.supersample = 2;
    r->video.fps = 30;
    r->video.round = 0;
    r->video.speed = duration * r->video.fps / (kFrames - 1);
    return r;
  }();
  return *round;
}

void report(benchmark::State& state, int frames) {
  state.counters["frames"] = frames;
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
}

// Rendering, read-back, downsampling and overlay only (2× supersampling).
void BM_Fig2FramesRenderOnly(benchmark::State& state) {
  const Fig2Round& r = fig2_round();
  int frames = 0;
  for (auto _ : state) {
    viz::TrajectoryAnimation animation(r.scenario, r.trajectory, r.options, r.video);
    for (int f = 0; f < animation.frames(); ++f) benchmark::DoNotOptimize(animation.frame(f).rgb.data());
    frames += animation.frames();
  }
  report(state, frames);
}

// The whole `ferry render --video` path: render and encode with `codec` ("" = the default).
void render_and_encode(benchmark::State& state, const std::string& codec, int supersample) {
  const Fig2Round& r = fig2_round();
  viz::FigureOptions options = r.options;
  options.supersample = supersample;
  viz::VideoOptions video = r.video;
  if (!codec.empty()) video.codec = codec;
  const auto path = std::filesystem::temp_directory_path() / ("ferry_viz_bench_" + video.codec + ".mp4");
  int frames = 0;
  for (auto _ : state) {
    const viz::VideoReport written = viz::write_trajectory_video(path, r.scenario, r.trajectory, options, video);
    frames += written.frames;
    state.SetLabel("codec " + written.codec + " (" + written.encoder + "), supersample " + std::to_string(supersample) +
                   ", " + std::to_string(std::filesystem::file_size(path) / 1024) + " KiB");
  }
  std::filesystem::remove(path);
  report(state, frames);
}

void BM_Fig2VideoDefault(benchmark::State& state) { render_and_encode(state, "", viz::FigureOptions().supersample); }
void BM_Fig2VideoMp4v(benchmark::State& state) { render_and_encode(state, "mp4v", 2); }
// Without supersampling: a quarter of the pixels to rasterize and read back, no anti-aliasing.
void BM_Fig2VideoMp4vNoSupersampling(benchmark::State& state) { render_and_encode(state, "mp4v", 1); }

BENCHMARK(BM_Fig2VideoDefault)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Fig2FramesRenderOnly)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Fig2VideoMp4v)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Fig2VideoMp4vNoSupersampling)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
