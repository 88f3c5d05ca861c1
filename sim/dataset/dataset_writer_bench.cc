// Where the dataset writer's time goes at 640 x 400: rendering one frame (four cameras, labels,
// free space), encoding its nine PNGs (in parallel, at the scenario's compression level), and the
// whole writer (set-up, pipeline, files) over 100 frames of outdoor-park, with the rate of the
// frames alone beside it.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "sim/dataset/dataset_writer.h"
#include "sim/scene/gltf_loader.h"
#include "sim/render/renderer.h"
#include "vilivo/dataset/png_encoder.h"

namespace {

using namespace vilivo::sim;
namespace fs = std::filesystem;

struct Fixture {
  Scenario scenario = loadScenario("scenes/scenarios/outdoor-park.yaml");
  Scene scene = loadGltfScene(scenario.scene_path);
  AckermannTrajectory trajectory = buildTrajectory(scenario);
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_RenderFrame(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  Fixture& f = fixture();
  RenderOptions o;
  o.sensor = f.scenario.camera;
  const Renderer r(f.scene, f.scenario.rig, o);
  uint64_t frame = 0;
  for (auto _ : state) {
    auto out = r.render(f.trajectory.state(10.0 + 0.04 * (frame % 50)).pose.toIsometry(), frame);
    benchmark::DoNotOptimize(out.cameras[0].rgb.data);
    ++frame;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeFrame(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  Fixture& f = fixture();
  const Renderer r(f.scene, f.scenario.rig, RenderOptions{});
  const RenderedFrame frame = r.render(f.trajectory.state(10.0).pose.toIsometry(), 0);
  std::vector<const cv::Mat*> mats;
  for (const auto& c : frame.cameras) {
    mats.push_back(&c.rgb);
    mats.push_back(&c.label);
  }
  mats.push_back(&frame.free_space);
  const bool jpg = state.range(1) != 0;
  const bool opencv = state.range(2) != 0;  // OpenCV's PNG encoder instead of the writer's
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, static_cast<int>(state.range(0))};
  const std::vector<int> jq = {cv::IMWRITE_JPEG_QUALITY, 95};
  size_t bytes = 0;
  for (auto _ : state) {
    std::vector<size_t> sizes(mats.size());
    tbb::parallel_for(size_t(0), mats.size(), [&](size_t i) {
      const bool lossy = jpg && i % 2 == 0 && i + 1 < mats.size();
      if (lossy || opencv) {
        std::vector<uchar> buf;
        cv::imencode(lossy ? ".jpg" : ".png", *mats[i], buf, lossy ? jq : png);
        sizes[i] = buf.size();
      } else {
        sizes[i] = vilivo::encodePng(*mats[i], static_cast<int>(state.range(0))).size();
      }
    });
    bytes = 0;
    for (size_t s : sizes) bytes += s;
  }
  state.counters["MB/frame"] = bytes / 1e6;
}
// Args: PNG level, RGB as JPEG, OpenCV's PNG encoder.
BENCHMARK(BM_EncodeFrame)
    ->Args({1, 0, 0})
    ->Args({3, 0, 0})
    ->Args({1, 0, 1})
    ->Args({3, 0, 1})
    ->Args({1, 1, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WriteDataset(benchmark::State& state) {
  Fixture& f = fixture();
  const fs::path dir = fs::temp_directory_path() / "vilivo_writer_bench";
  size_t frames = 0;
  double frames_seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    state.ResumeTiming();
    WriterOptions o;
    o.threads = 2;
    o.first_frame = 250;
    o.end_frame = 350;
    const WriterResult r = writeDataset(f.scenario, dir.string(), o);
    frames += r.rendered;
    frames_seconds += r.frames_seconds;
  }
  fs::remove_all(dir);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["frames/s_after_setup"] = frames / frames_seconds;
}
BENCHMARK(BM_WriteDataset)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

// main(): vilivo/core/bench_main.cc (VILIVO_SIMD_TARGET).
