// End to end: short rendered sequences in both scene kinds through the whole odometry in every
// mode, scored against the exact poses; and determinism of the dataset and the trajectories
// whatever the thread count. Scenarios in tests/data/e2e/ (about 10 s, cameras at 10 Hz),
// rendered at 320x200 to keep CI short.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "eval/evaluation.h"
#include "eval/experiment/experiment.h"
#include "eval/experiment/scenario_noise.h"
#include "sim/dataset/dataset_writer.h"
#include "sim/dataset/rendered_sequence.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/pipeline/odometry_pipeline.h"

namespace vilivo {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kModes = {"scan", "feature", "fused", "odometry"};

// As `vilivo experiment` runs a scenario: the scenario's noise and seed for the noisy segmenter.
// noise_preset: another preset than the scenario's (the harsh stress case).
OdometryOptions optionsFor(const sim::Scenario& s, const std::string& segmenter = "noisy",
                           const std::string& noise_preset = "") {
  OdometryOptions o;
  o.segmenter = segmenter;
  o.noise = eval::frontEndNoise(
      noise_preset.empty() ? s.segmentation_noise : sim::SegmentationNoise::fromPreset(noise_preset), s.seed);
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

// What the scan path did in a run: the share of frames that fell back to the odometry and the
// median number of scan inliers over the frames after the first.
struct ScanPath {
  double fallback_share = 0.0;
  int median_scan_inliers = 0;
};

ScanPath scanPath(const OdometryRun& run) {
  ScanPath p;
  std::vector<int> inliers;
  int fallbacks = 0;
  for (size_t i = 1; i < run.frames.size(); ++i) {
    fallbacks += run.frames[i].tracker.fallback != Fallback::kNone;
    inliers.push_back(run.frames[i].tracker.scan_inliers);
  }
  if (inliers.empty()) return p;
  p.fallback_share = static_cast<double>(fallbacks) / static_cast<double>(inliers.size());
  std::nth_element(inliers.begin(), inliers.begin() + inliers.size() / 2, inliers.end());
  p.median_scan_inliers = inliers[inliers.size() / 2];
  return p;
}

struct E2eCase {
  std::string name;
  std::string scenario;
  std::string segmenter;
  // Upper bounds per mode: RE translation (%) and rotation (deg/m). Measured values (Release,
  // 2026-12-21) in the comments below; the bounds leave a margin for compiler and library
  // differences, tight enough that a broken matcher, solver or fusion fails.
  std::map<std::string, Scores> bounds;
  // The scan path: scan-only's fallback share at most, its median scan inliers at least.
  double max_scan_fallback_share;
  int min_scan_inliers;
  // The scans alone (with the odometry as their prior) beat the odometry in translation and rotation.
  bool scan_beats_odometry;
  std::string noise_preset = "";  // "": the scenario's (fitted)
};

class EndToEnd : public ::testing::TestWithParam<E2eCase> {};

TEST_P(EndToEnd, EveryModeWithinItsMeasuredRelativeError) {
  const E2eCase& c = GetParam();
  const sim::Scenario scenario = sim::loadScenario(c.scenario);
  const sim::RenderedSequence seq(scenario, 320, 200);
  const std::vector<OdometryRun> runs =
      runOdometryModes(seq, optionsFor(scenario, c.segmenter, c.noise_preset), kModes);
  ASSERT_EQ(runs.size(), kModes.size());
  std::map<std::string, Scores> got;
  std::map<std::string, ScanPath> path;
  for (size_t i = 0; i < kModes.size(); ++i) {
    ASSERT_EQ(runs[i].trajectory.size(), seq.frameCount()) << kModes[i];
    got[kModes[i]] = score(seq.groundTruth(), runs[i].trajectory);
    path[kModes[i]] = scanPath(runs[i]);
    std::printf("%s %-8s RE trans %.3f %%  rot %.4f deg/m  fallbacks %.3f  scan inliers %d\n",
                c.name.c_str(), kModes[i].c_str(), got[kModes[i]].re_trans_perc,
                got[kModes[i]].re_rot_deg_per_m, path[kModes[i]].fallback_share,
                path[kModes[i]].median_scan_inliers);
  }
  for (const auto& [mode, b] : c.bounds) {
    EXPECT_LT(got[mode].re_trans_perc, b.re_trans_perc) << mode;
    EXPECT_LT(got[mode].re_rot_deg_per_m, b.re_rot_deg_per_m) << mode;
  }
  // Features and the fusion beat the vehicle odometry they start from.
  for (const char* mode : {"feature", "fused"}) {
    EXPECT_LT(got[mode].re_trans_perc, got["odometry"].re_trans_perc) << mode;
    EXPECT_LT(got[mode].re_rot_deg_per_m, got["odometry"].re_rot_deg_per_m) << mode;
  }
  // The scan path is alive: scan-only matches most frames with many inliers (a matcher that
  // returns invalid falls back on every frame), and the fusion is not feature-only.
  EXPECT_LE(path["scan"].fallback_share, c.max_scan_fallback_share);
  EXPECT_GE(path["scan"].median_scan_inliers, c.min_scan_inliers);
  EXPECT_NE(formatTum(runs[2].trajectory), formatTum(runs[1].trajectory)) << "fused equals feature-only";
  if (c.scan_beats_odometry) {
    EXPECT_LT(got["scan"].re_trans_perc, got["odometry"].re_trans_perc);
    EXPECT_LT(got["scan"].re_rot_deg_per_m, got["odometry"].re_rot_deg_per_m);
  }
}

// Measured on 2026-12-25 (Release, GCC 12, 320x200) on the scenes with the procedural cars, with
// labels whose ground under an object is the object's, RE translation % / rotation deg/m,
// scan-only's fallback share and median scan inliers; noisy = the fitted preset (docs/segmenters.md,
// refit to the network retrained on those labels):
//   garage, noisy:  scan 1.451 / 0.2385 (0.42, 86), feature 0.868 / 0.0754, fused 0.868 / 0.0754,
//                   odometry 1.416 / 0.2456
//   lot, noisy:     scan 1.526 / 0.2414 (0.46, 74), feature 0.463 / 0.0680, fused 0.464 / 0.0593,
//                   odometry 1.495 / 0.2372
//   garage, exact:  scan 1.094 / 0.1335 (0, 115), feature 0.815 / 0.0743, fused 0.857 / 0.0621
//   lot, exact:     scan 1.171 / 0.1448 (0, 99), feature 0.525 / 0.0481, fused 0.526 / 0.0477
//   lot, harsh:     scan 1.519 / 0.2242 (0.49, 79), feature 0.520 / 0.0683, fused 0.519 / 0.0683
//   garage with moving actors (a car pulling out ahead, two pedestrians), noisy: scan 1.514 /
//                   0.1108 (0.13, 117), feature 0.793 / 0.0714, fused 0.792 / 0.0714, odometry
//                   1.392 / 0.1057
// With exact labels the scans beat the odometry in translation and rotation again (1.09 / 1.17
// against 1.42 / 1.50 %); with labels that called the ground seen under the cars' bodies free
// (before 2026-12-25) they did not (1.84 / 1.56 %), and the noise model's scans still do not (the
// noisy cases: within 3 % of the odometry, their rotation no better, 42-46 % of frames rejected).
// Bounds: 1.5 x the measured value (the odometry's, which no change of the odometry moves, too);
// fallback shares 0.2 above, inliers about 0.7 x. A scan matcher that returns invalid fails the
// fallback share, the inliers, fused != feature-only and (exact segmentation) the scans below the
// odometry.
INSTANTIATE_TEST_SUITE_P(
    Scenes, EndToEnd,
    ::testing::Values(
        E2eCase{"Garage", "tests/data/e2e/garage-10s.yaml", "noisy",
                {{"scan", {2.18, 0.358}}, {"feature", {1.30, 0.113}}, {"fused", {1.30, 0.113}}, {"odometry", {2.12, 0.368}}},
                0.62, 60, false},
        E2eCase{"Lot", "tests/data/e2e/lot-10s.yaml", "noisy",
                {{"scan", {2.29, 0.362}}, {"feature", {0.69, 0.102}}, {"fused", {0.70, 0.089}}, {"odometry", {2.24, 0.356}}},
                0.66, 52, false},
        E2eCase{"GarageExactSegmentation", "tests/data/e2e/garage-10s.yaml", "ground-truth",
                {{"scan", {1.64, 0.200}}, {"feature", {1.22, 0.111}}, {"fused", {1.29, 0.093}}, {"odometry", {2.12, 0.368}}},
                0.20, 80, true},
        E2eCase{"LotExactSegmentation", "tests/data/e2e/lot-10s.yaml", "ground-truth",
                {{"scan", {1.76, 0.217}}, {"feature", {0.79, 0.072}}, {"fused", {0.79, 0.072}}, {"odometry", {2.24, 0.356}}},
                0.20, 69, true},
        E2eCase{"GarageWithActors", "tests/data/e2e/garage-actors-10s.yaml", "noisy",
                {{"scan", {2.27, 0.166}}, {"feature", {1.19, 0.107}}, {"fused", {1.19, 0.107}}, {"odometry", {2.09, 0.159}}},
                0.33, 82, false},
        E2eCase{"LotHarshNoise", "tests/data/e2e/lot-10s.yaml", "noisy",
                {{"scan", {2.28, 0.336}}, {"feature", {0.78, 0.102}}, {"fused", {0.78, 0.102}}, {"odometry", {2.24, 0.356}}},
                0.69, 55, false, "harsh"}),
    [](const auto& info) { return info.param.name; });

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
