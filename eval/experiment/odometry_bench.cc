// The odometry per frame on one core (issue 6's targets: median < 5 ms a frame with the front
// end, p99 < 40 ms with the local-BA frames), on frames that are already in memory, as a car's
// cameras would hand them over: the e2e garage sequence (tests/data/e2e/garage-10s.yaml, 116
// frames at 640x400) is rendered once into memory, then each iteration runs the whole odometry
// (surround view, noisy segmentation, virtual LiDAR, ORB, tracker) over it in one mode. The
// counters are the median and p99 of the diagnostics' t_total_ms (reading excluded) and the
// stages' medians. `vilivo run` on a dataset measures the same but decodes PNGs between frames,
// which leaves the caches cold (about 25 % slower per frame here).
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

#include "eval/experiment/scenario_noise.h"
#include "eval/statistics.h"
#include "sim/dataset/rendered_sequence.h"
#include "vilivo/pipeline/odometry_pipeline.h"

namespace vilivo {
namespace {

// A sequence's frames rendered once, then served from memory.
class FramesInMemory final : public FrameSource {
 public:
  explicit FramesInMemory(const std::string& scenario)
      : sequence_(sim::loadScenario(scenario), 640, 400) {
    for (size_t f = 0; f < sequence_.frameCount(); ++f) frames_.push_back(sequence_.frame(f));
  }
  const std::string& where() const override { return sequence_.where(); }
  const Rig& rig() const override { return sequence_.rig(); }
  size_t frameCount() const override { return frames_.size(); }
  double timestamp(size_t f) const override { return sequence_.timestamp(f); }
  const std::vector<CanSample>& odometry() const override { return sequence_.odometry(); }
  const Trajectory& groundTruth() const override { return sequence_.groundTruth(); }
  SequenceFrame frame(size_t f) const override { return frames_.at(f); }
  const sim::Scenario& scenario() const { return sequence_.scenario(); }

 private:
  sim::RenderedSequence sequence_;
  std::vector<SequenceFrame> frames_;
};

const FramesInMemory& garage() {
  static const std::unique_ptr<FramesInMemory> frames =
      std::make_unique<FramesInMemory>("tests/data/e2e/garage-10s.yaml");
  return *frames;
}

void BM_OdometryPerFrame(benchmark::State& state, const std::string& mode) {
  const FramesInMemory& source = garage();
  cv::setNumThreads(1);
  OdometryOptions options;
  options.tracker.mode = trackerModeFromName(mode);
  // As `vilivo run` on the dataset `vilivo sim` writes of it: the scenario's noise, or the default.
  const sim::Scenario& sc = source.scenario();
  options.noise = eval::frontEndNoise(sc.segmentation_noise, sc.seed);
  std::vector<double> total, surround, segment, lidar, features, tracker;
  for (auto _ : state) {
    const OdometryRun run = runOdometry(source, options);
    for (const PipelineFrame& f : run.frames) {
      total.push_back(f.t_total_ms);
      surround.push_back(f.t_surround_ms);
      segment.push_back(f.t_segment_ms);
      lidar.push_back(f.t_lidar_ms);
      features.push_back(f.t_features_ms);
      tracker.push_back(f.t_total_ms - f.t_surround_ms - f.t_segment_ms - f.t_lidar_ms - f.t_features_ms);
    }
  }
  state.counters["median_ms"] = eval::computeStatistics(total).median;
  state.counters["p99_ms"] = eval::percentile(total, 0.99);
  state.counters["surround_ms"] = eval::computeStatistics(surround).median;
  state.counters["segment_ms"] = eval::computeStatistics(segment).median;
  state.counters["lidar_ms"] = eval::computeStatistics(lidar).median;
  state.counters["features_ms"] = eval::computeStatistics(features).median;
  state.counters["tracker_ms"] = eval::computeStatistics(tracker).median;
}
BENCHMARK_CAPTURE(BM_OdometryPerFrame, fused, std::string("fused"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_OdometryPerFrame, scan, std::string("scan"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_OdometryPerFrame, feature, std::string("feature"))->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace vilivo

// main(): vilivo/core/bench_main.cc (VILIVO_SIMD_TARGET).
