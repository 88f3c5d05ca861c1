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
  // The scans alone (with the odometry as their prior) beat the odometry in rotation.
  bool scan_rotation_beats_odometry;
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
  if (c.scan_rotation_beats_odometry) {
    EXPECT_LT(got["scan"].re_rot_deg_per_m, got["odometry"].re_rot_deg_per_m);
  }
}

// Measured on 2026-12-22 (Release, GCC 12, 320x200) on the scenes with the procedural cars, RE
// translation % / rotation deg/m, scan-only's fallback share and median scan inliers; noisy = the
// fitted preset (docs/segmenters.md, refit to the network retrained on those scenes):
//   garage, noisy:  scan 1.538 / 0.2458 (0.30, 80), feature 1.005 / 0.0651, fused 1.003 / 0.0647,
//                   odometry 1.416 / 0.2456
//   lot, noisy:     scan 1.532 / 0.2336 (0.55, 73), feature 0.508 / 0.0607, fused 0.511 / 0.0605,
//                   odometry 1.495 / 0.2372
//   garage, exact:  scan 1.843 / 0.1124 (0.05, 106), feature 0.896 / 0.0651, fused 0.860 / 0.0676
//   lot, exact:     scan 1.560 / 0.1534 (0.02, 86), feature 0.628 / 0.0568, fused 0.483 / 0.0606
//   lot, harsh:     scan 1.465 / 0.2308 (0.58, 69), feature 0.675 / 0.0887, fused 0.587 / 0.0801
//   garage with moving actors (a car pulling out ahead, two pedestrians), noisy: scan 1.400 /
//                   0.1271 (0.23, 101), feature 0.826 / 0.0737, fused 0.825 / 0.0737, odometry
//                   1.392 / 0.1057
// With the box cars (before 2026-12-22) the exact labels' scans beat the odometry in translation
// too (1.36 / 1.35 against 1.42 / 1.50 %). The cause: the ground the cameras see under the
// procedural cars' bodies is free in the labels, and how far under a car it reaches changes with
// the viewpoint (docs/segmenters.md, "What the study shows", 2: with the bodies down to the ground
// the lot's labelled scans drift 0.97 % instead of 2.72 %). Their rotation still beats the
// odometry's by 35-55 %.
// Bounds: 1.5 x the measured value (the odometry's, which no change of the odometry moves, too);
// fallback shares 0.2 above, inliers about 0.7 x. A scan matcher that returns invalid fails the
// fallback share, the inliers, fused != feature-only and (exact segmentation) the scans' rotation
// below the odometry's.
INSTANTIATE_TEST_SUITE_P(
    Scenes, EndToEnd,
    ::testing::Values(
        E2eCase{"Garage", "tests/data/e2e/garage-10s.yaml", "noisy",
                {{"scan", {2.31, 0.369}}, {"feature", {1.51, 0.098}}, {"fused", {1.50, 0.097}}, {"odometry", {2.12, 0.368}}},
                0.50, 56, false},
        E2eCase{"Lot", "tests/data/e2e/lot-10s.yaml", "noisy",
                {{"scan", {2.30, 0.350}}, {"feature", {0.76, 0.091}}, {"fused", {0.77, 0.091}}, {"odometry", {2.24, 0.356}}},
                0.75, 51, false},
        E2eCase{"GarageExactSegmentation", "tests/data/e2e/garage-10s.yaml", "ground-truth",
                {{"scan", {2.76, 0.169}}, {"feature", {1.34, 0.098}}, {"fused", {1.29, 0.101}}, {"odometry", {2.12, 0.368}}},
                0.25, 74, true},
        E2eCase{"LotExactSegmentation", "tests/data/e2e/lot-10s.yaml", "ground-truth",
                {{"scan", {2.34, 0.230}}, {"feature", {0.94, 0.085}}, {"fused", {0.72, 0.091}}, {"odometry", {2.24, 0.356}}},
                0.22, 60, true},
        E2eCase{"GarageWithActors", "tests/data/e2e/garage-actors-10s.yaml", "noisy",
                {{"scan", {2.10, 0.191}}, {"feature", {1.24, 0.111}}, {"fused", {1.24, 0.111}}, {"odometry", {2.09, 0.159}}},
                0.43, 71, false},
        E2eCase{"LotHarshNoise", "tests/data/e2e/lot-10s.yaml", "noisy",
                {{"scan", {2.20, 0.347}}, {"feature", {1.02, 0.134}}, {"fused", {0.89, 0.121}}, {"odometry", {2.24, 0.356}}},
                0.79, 48, false, "harsh"}),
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
