// The shipped ONNX free-space model on rendered frames of the committed scenes, which it was not
// trained on (scripts/train-segmenter.sh trains on generated scenes of other seeds): its IoU
// against the carried labels and against the geometric free space, above bounds set from
// measurement; and the odometry runs with it.
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <cstdio>

#include "eval/experiment/segmentation_data.h"
#include "eval/experiment/segmentation_noise_fit.h"
#include "vilivo/frontend/segmenters.h"
#include "vilivo/pipeline/odometry_pipeline.h"
#include "sim/dataset/rendered_sequence.h"

namespace vilivo {
namespace {

struct Case {
  const char* scenario;
  double min_iou_mask;   // mean over the frames, against the carried labels
  double min_iou_exact;  // against the geometric free space
};

class ShippedModelTest : public ::testing::TestWithParam<Case> {};

// Bounds: the values measured on these frames when the model was committed, less 0.03 (0.05 for
// the mean against the geometric free space, which the model never saw); docs/frontend.md.
TEST_P(ShippedModelTest, IoUOnScenesItWasNotTrainedOn) {
  const Case c = GetParam();
  const sim::Scenario s = sim::loadScenario(std::string("scenes/scenarios/") + c.scenario + ".yaml");
  eval::SampleOptions o;
  o.first_frame = 100;
  o.end_frame = 701;
  o.every = 150;  // five frames
  const eval::SegmenterScore r = eval::scoreSegmenter(s, o, [](const SurroundView& view) {
    SegmenterOptions so;
    so.name = "onnx";
    so.onnx_threads = 1;
    return makeSegmenter(so, view);
  });
  ASSERT_EQ(r.frames, 5u);
  std::printf("%s: IoU mask %.4f (min %.4f), exact %.4f, %.1f ms/frame\n", c.scenario, r.iou_mask_mean,
              r.iou_mask_min, r.iou_exact_mean, r.ms_median);
  EXPECT_GE(r.iou_mask_mean, c.min_iou_mask) << c.scenario;
  EXPECT_GE(r.iou_exact_mean, c.min_iou_exact) << c.scenario;
}

INSTANTIATE_TEST_SUITE_P(CommittedScenes, ShippedModelTest,
                         // Measured when the model was committed (mask, exact; retrained on 2026-12-25 on the
                         // labels whose ground under an object is the object's): outdoor-park 0.9570, 0.8716;
                         // indoor-park 0.9411, 0.8413; fig8-scan-poor 1.0000, 1.0000; fig8-feature-poor 0.9224,
                         // 0.5546.
                         ::testing::Values(Case{"outdoor-park", 0.927, 0.821}, Case{"indoor-park", 0.911, 0.791},
                                           Case{"fig8-scan-poor", 0.970, 0.950}, Case{"fig8-feature-poor", 0.892, 0.504}),
                         [](const auto& info) {
                           std::string n = info.param.scenario;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// The odometry with the learned segmenter: every frame segmented (no labels needed), IoU logged.
TEST(ShippedModelTest, OdometryRunsWithTheOnnxSegmenter) {
  const sim::Scenario s = sim::loadScenario("tests/data/e2e/garage-10s.yaml");
  const sim::RenderedSequence seq(s, 320, 200);
  OdometryOptions o;
  o.segmenter = "onnx";
  o.end_frame = 12;
  o.tracker.mode = trackerModeFromName("fused");
  const OdometryRun run = runOdometry(seq, o);
  ASSERT_EQ(run.trajectory.size(), 12u);
  double iou_min = 1.0;
  for (const PipelineFrame& f : run.frames) {
    EXPECT_GT(f.t_segment_ms, 0.0);
    iou_min = std::min(iou_min, f.segmentation_iou);
  }
  std::printf("garage-10s at 320x200, frames 0-11: least IoU %.4f\n", iou_min);
  EXPECT_GE(iou_min, 0.89);  // measured 0.9210 (0.8637 before the labels' footprint rule, 0.8134 on box cars)
}

// The fitted noise preset is the network's errors (docs/segmenters.md): on frames the fit never
// saw (the test garage, another route through another scene than most of the fit's), the model
// with the preset and the network agree on the statistics the scan matcher feels, and the harsh
// preset is well above the network. A retrained network or a changed noise model that drifts
// apart fails here; `vilivo segmenter fit` then gives the new values.
TEST(ShippedModelTest, TheFittedNoisePresetIsTheNetworksErrors) {
  const sim::Scenario s = sim::loadScenario("tests/data/e2e/lot-10s.yaml");
  const sim::RenderedSequence seq(s, 320, 200);
  eval::SampleOptions o;
  o.end_frame = 60;
  o.every = 1;
  eval::SegmentationErrorMeter network;
  eval::TruthMasks truths;
  eval::measureSegmenter(
      seq, o,
      [](const SurroundView& view) {
        SegmenterOptions so;
        so.name = "onnx";
        so.onnx_threads = 1;
        return makeSegmenter(so, view);
      },
      &network, &truths);
  const eval::SegmentationErrors net = network.result();
  const eval::SegmentationErrorOptions opt;
  const eval::SegmentationErrors fitted =
      eval::modelErrors(sim::SegmentationNoise::fromPreset("fitted"), s.seed, {truths}, opt);
  const eval::SegmentationErrors harsh =
      eval::modelErrors(sim::SegmentationNoise::fromPreset("harsh"), s.seed, {truths}, opt);
  std::printf("%s", eval::segmentationErrorsTable({{"network", net}, {"fitted", fitted}, {"harsh", harsh}}, opt).c_str());
  ASSERT_EQ(net.frames, 60u);
  // Measured (2026-12-25, 320x200, the network retrained on labels whose ground under an object is
  // the object's and the preset refit to it): spread network 3.58 / fitted 3.71 / harsh 3.83 px;
  // spatial correlation at 8 px 0.644 / 0.699 / 0.825; lag-1 correlation 0.812 / 0.842 / 0.901;
  // false obstacles 10.5 / 4.7 / 1.1 a frame at a mean range of 7.92 / 8.05 / 5.67 m. This lot runs
  // at 10 Hz, where the network's errors decorrelate more in a frame than the model's, whose
  // period counts frames, not seconds; the fit is over its five scenes at 25 Hz. Hence bounds of
  // 0.2 and 0.12, and the fitted preset at most half as far from the network as the harsh one.
  EXPECT_NEAR(fitted.displacement_spread_px, net.displacement_spread_px, 0.35 * net.displacement_spread_px);
  EXPECT_NEAR(fitted.spatial_correlation[1], net.spatial_correlation[1], 0.2);  // 8 px
  EXPECT_LT(std::abs(fitted.spatial_correlation[1] - net.spatial_correlation[1]),
            0.5 * std::abs(harsh.spatial_correlation[1] - net.spatial_correlation[1]));
  EXPECT_NEAR(fitted.temporal_correlation[0], net.temporal_correlation[0], 0.12);
  EXPECT_LT(std::abs(fitted.temporal_correlation[0] - net.temporal_correlation[0]),
            0.5 * std::abs(harsh.temporal_correlation[0] - net.temporal_correlation[0]));
  EXPECT_GT(fitted.false_obstacles_per_frame, 0.4 * net.false_obstacles_per_frame);
  EXPECT_LT(fitted.false_obstacles_per_frame, 2.5 * net.false_obstacles_per_frame);
  EXPECT_NEAR(fitted.false_obstacle_mean_range_m, net.false_obstacle_mean_range_m, 0.8);
  EXPECT_LT(harsh.false_obstacle_mean_range_m, net.false_obstacle_mean_range_m - 1.5);
}

}  // namespace
}  // namespace vilivo
