// The shipped ONNX free-space model on rendered frames of the committed scenes, which it was not
// trained on (scripts/train-segmenter.sh trains on generated scenes of other seeds): its IoU
// against the carried labels and against the geometric free space, above bounds set from
// measurement; and the odometry runs with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "eval/experiment/segmentation_data.h"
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
                         // Measured when the model was committed (mask, exact): outdoor-park 0.9370, 0.7823; indoor-park
                         // 0.9053, 0.7480; fig8-scan-poor 0.9999, 0.9999; fig8-feature-poor 0.9217, 0.5475.
                         ::testing::Values(Case{"outdoor-park", 0.907, 0.732}, Case{"indoor-park", 0.875, 0.698},
                                           Case{"fig8-scan-poor", 0.969, 0.949}, Case{"fig8-feature-poor", 0.891, 0.497}),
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
  EXPECT_GE(iou_min, 0.76);  // measured 0.8134
}

}  // namespace
}  // namespace vilivo
