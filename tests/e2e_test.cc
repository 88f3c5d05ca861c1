// End to end: short rendered sequences in both scene kinds through the whole odometry in every
// mode, scored against the exact poses; and determinism of the dataset and the trajectories
// whatever the thread count. Scenarios in tests/data/e2e/ (about 10 s, cameras at 10 Hz),
// rendered at 320x200 to keep CI short.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "eval/evaluation.h"
#include "eval/experiment.h"
#include "eval/scenario_noise.h"
#include "sim/dataset_writer.h"
#include "sim/rendered_sequence.h"
#include "sim/scenario.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/pipeline/odometry_pipeline.h"

namespace vilivo {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kModes = {"scan", "feature", "fused", "odometry"};

// As `vilivo experiment` runs a scenario: the noisy segmenter with the scenario's noise and seed.
OdometryOptions optionsFor(const sim::Scenario& s) {
  OdometryOptions o;
  o.noise = eval::frontEndNoise(s.segmentation_noise, s.seed);
  return o;
}

struct Scores {
  double re_trans_perc = 0.0;     // RE translation mean over 10..50 % lengths (%)
  double re_rot_deg_per_m = 0.0;  // RE rotation mean over the lengths (deg/m)
};

Scores score(const Trajectory& gt, const Trajectory& est) {
  eval::EvalOptions o;
  o.alignment = eval::AlignmentType::kPosYaw;
  const eval::EvalResult r = eval::evaluate(gt, est, o);
  Scores s;
  int n = 0;
  for (const auto& l : r.relative_errors) {
    if (l.samples.trans_m.empty()) continue;
    s.re_trans_perc += l.trans_perc.mean;
    s.re_rot_deg_per_m += l.rot_deg_per_m.mean;
    ++n;
  }
  EXPECT_GT(n, 0);
  if (n > 0) {
    s.re_trans_perc /= n;
    s.re_rot_deg_per_m /= n;
  }
  return s;
}

struct E2eCase {
  std::string scenario;
  // Upper bounds per mode: RE translation (%) and rotation (deg/m). Measured values (Release,
  // 2026-12-16) in the comments; the bounds leave a margin for compiler and library differences,
  // tight enough that a broken matcher or solver fails.
  std::map<std::string, Scores> bounds;
};

class EndToEnd : public ::testing::TestWithParam<E2eCase> {};

TEST_P(EndToEnd, EveryModeWithinItsMeasuredRelativeError) {
  const E2eCase& c = GetParam();
  const sim::Scenario scenario = sim::loadScenario(c.scenario);
  const sim::RenderedSequence seq(scenario, 320, 200);
  const std::vector<OdometryRun> runs = runOdometryModes(seq, optionsFor(scenario), kModes);
  ASSERT_EQ(runs.size(), kModes.size());
  std::map<std::string, Scores> got;
  for (size_t i = 0; i < kModes.size(); ++i) {
    ASSERT_EQ(runs[i].trajectory.size(), seq.frameCount()) << kModes[i];
    got[kModes[i]] = score(seq.groundTruth(), runs[i].trajectory);
    std::printf("%s %-8s RE trans %.3f %%  rot %.4f deg/m\n", c.scenario.c_str(), kModes[i].c_str(),
                got[kModes[i]].re_trans_perc, got[kModes[i]].re_rot_deg_per_m);
  }
  for (const auto& [mode, b] : c.bounds) {
    EXPECT_LT(got[mode].re_trans_perc, b.re_trans_perc) << mode;
    EXPECT_LT(got[mode].re_rot_deg_per_m, b.re_rot_deg_per_m) << mode;
  }
  // The features beat the vehicle odometry they start from; the fusion does in rotation (in
  // translation the noisy scans cost it its lead in the garage, as scan-only shows).
  EXPECT_LT(got["feature"].re_trans_perc, got["odometry"].re_trans_perc);
  EXPECT_LT(got["feature"].re_rot_deg_per_m, got["odometry"].re_rot_deg_per_m);
  EXPECT_LT(got["fused"].re_rot_deg_per_m, got["odometry"].re_rot_deg_per_m);
}

// Measured on 2026-12-16 (Release, GCC 12, 320x200, the scenarios' segmentation noise), RE
// translation % / rotation deg/m:
//   garage: scan 8.110 / 0.5943, feature 0.671 / 0.0885, fused 1.606 / 0.1408, odometry 1.416 / 0.2456
//   lot:    scan 6.056 / 0.2936, feature 0.533 / 0.0682, fused 0.759 / 0.0840, odometry 1.495 / 0.2372
// Bounds: 1.5 x the measured value.
INSTANTIATE_TEST_SUITE_P(
    Scenes, EndToEnd,
    ::testing::Values(
        E2eCase{"tests/data/e2e/garage-10s.yaml",
                {{"scan", {12.2, 0.90}}, {"feature", {1.0, 0.133}}, {"fused", {2.4, 0.211}}, {"odometry", {2.12, 0.368}}}},
        E2eCase{"tests/data/e2e/lot-10s.yaml",
                {{"scan", {9.1, 0.44}}, {"feature", {0.80, 0.102}}, {"fused", {1.14, 0.126}}, {"odometry", {2.24, 0.356}}}}),
    [](const auto& info) { return info.index == 0 ? std::string("Garage") : std::string("Lot"); });

// Every file of a folder, by relative path.
std::map<std::string, std::string> folderBytes(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = readFile(e.path().string());
  return out;
}

TEST(Determinism, DatasetsAndTrajectoriesAreByteIdenticalWhateverTheThreadCount) {
  const sim::Scenario s = sim::loadScenario("tests/data/e2e/garage-10s.yaml");
  const fs::path root = fs::temp_directory_path() / ("vilivo_e2e_determinism_" + std::to_string(::getpid()));
  fs::remove_all(root);
  for (int threads : {1, 2}) {
    sim::WriterOptions w;
    w.threads = threads;
    w.width = 320;
    w.height = 200;
    const sim::WriterResult r = sim::writeDataset(s, (root / ("threads" + std::to_string(threads))).string(), w);
    ASSERT_TRUE(r.complete);
  }
  const auto a = folderBytes(root / "threads1"), b = folderBytes(root / "threads2");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 9u * 100u);  // nine images a frame and the fixed files
  for (const auto& [rel, bytes] : a) {
    ASSERT_TRUE(b.count(rel)) << rel;
    EXPECT_TRUE(b.at(rel) == bytes) << rel << " differs between 1 and 2 threads";
  }

  // The odometry on the 1-thread dataset with one thread, and on the same scenario rendered on
  // the fly with two: every mode's trajectory the same to the byte.
  std::vector<OdometryRun> from_disk, streamed;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    from_disk = runOdometryModes(DatasetReader((root / "threads1").string()), optionsFor(s), kModes);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    streamed = runOdometryModes(sim::RenderedSequence(s, 320, 200), optionsFor(s), kModes);
  }
  ASSERT_EQ(from_disk.size(), streamed.size());
  for (size_t i = 0; i < kModes.size(); ++i) {
    EXPECT_EQ(formatTum(from_disk[i].trajectory), formatTum(streamed[i].trajectory)) << kModes[i];
    EXPECT_EQ(formatTum(from_disk[i].keyframes), formatTum(streamed[i].keyframes)) << kModes[i];
  }
  fs::remove_all(root);
}

// A sequence whose frames take at least 200 ms to read: the diagnostics must put that time in
// t_read_ms and keep it out of the odometry's own t_total_ms.
class SlowSource final : public FrameSource {
 public:
  explicit SlowSource(const FrameSource& inner) : inner_(inner) {}
  const std::string& where() const override { return inner_.where(); }
  const Rig& rig() const override { return inner_.rig(); }
  size_t frameCount() const override { return inner_.frameCount(); }
  double timestamp(size_t f) const override { return inner_.timestamp(f); }
  const std::vector<CanSample>& odometry() const override { return inner_.odometry(); }
  const Trajectory& groundTruth() const override { return inner_.groundTruth(); }
  SequenceFrame frame(size_t f) const override {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    return inner_.frame(f);
  }

 private:
  const FrameSource& inner_;
};

TEST(Diagnostics, ReadingIsTimedApartFromTheOdometry) {
  const sim::Scenario s = sim::loadScenario("tests/data/e2e/garage-10s.yaml");
  const sim::RenderedSequence rendered(s, 320, 200);
  OdometryOptions o = optionsFor(s);
  o.first_frame = 10;
  o.end_frame = 13;
  const OdometryRun run = runOdometry(SlowSource(rendered), o);
  ASSERT_EQ(run.frames.size(), 3u);
  for (const PipelineFrame& f : run.frames) {
    EXPECT_GE(f.t_read_ms, 200.0);
    EXPECT_LT(f.t_total_ms, f.t_read_ms);
    EXPECT_GT(f.t_total_ms, 0.0);
    EXPECT_GE(f.t_total_ms, f.t_surround_ms + f.t_segment_ms + f.t_lidar_ms + f.t_features_ms);
  }
}

}  // namespace
}  // namespace vilivo
