// Free-space segmentation as a learning problem: bird's-eye images of a scenario's path with their
// exact masks (to train a network, scripts/train_segmenter.py), and a segmenter's score on them
// (to validate it, and in the test of the shipped model).
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/experiment/segmentation_errors.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/dataset/frame_source.h"
#include "vilivo/frontend/free_space_segmenter.h"

namespace vilivo::eval {

struct SegmentationSample {
  size_t frame = 0;
  cv::Mat view;   // CV_8UC3, the surround view (BGR in memory)
  cv::Mat mask;   // CV_8UC1, the labels carried into the view (GroundTruthSegmenter): the target
  cv::Mat exact;  // CV_8UC1, the renderer's geometric free space (0, 128 ego, 255)
  std::vector<cv::Mat> labels;  // per camera, the rendered labels (what the stand-ins start from)
};

struct SampleOptions {
  size_t first_frame = 0, end_frame = static_cast<size_t>(-1), every = 10;
  int width = 0, height = 0;  // 0 x 0: the rig's resolution
};

// Renders every `every`th frame of the scenario's path and calls f with the frame's sample and the
// surround view that made it.
void forEachSegmentationSample(const sim::Scenario& scenario, const SampleOptions& options,
                               const std::function<void(const SegmentationSample&, const SurroundView&)>& f);

// Writes the samples as DIR/<frame>_view.png, _mask.png and _exact.png (atomically); returns
// how many.
size_t writeSegmentationSamples(const sim::Scenario& scenario, const SampleOptions& options, const std::string& dir);

struct SegmenterScore {
  size_t frames = 0;
  double iou_mask_mean = 0.0;   // freeSpaceIoU against the carried labels (what the view shows)
  double iou_exact_mean = 0.0;  // against the geometric free space (what the odometry logs)
  double iou_mask_min = 1.0;
  double ms_median = 0.0;       // segment() per frame
};

// make(view) builds the segmenter for the scenario's surround view (once).
SegmenterScore scoreSegmenter(
    const sim::Scenario& scenario, const SampleOptions& options,
    const std::function<std::unique_ptr<FreeSpaceSegmenter>(const SurroundView&)>& make);

// The frames of `source` (first_frame, end_frame and every of `options`; its size fixed) through
// the segmenter that make(view) builds, each added to `meter` against the labels carried into the
// view, with per-class masks for the obstacle classes of the labels. truths, when given, receives
// the carried labels' masks (frame, mask), the noise model's input for a fit on the same frames.
// Needs the source's labels (an InputError naming it otherwise).
void measureSegmenter(const FrameSource& source, const SampleOptions& options,
                      const std::function<std::unique_ptr<FreeSpaceSegmenter>(const SurroundView&)>& make,
                      SegmentationErrorMeter* meter, std::vector<std::pair<uint64_t, cv::Mat>>* truths = nullptr);

}  // namespace vilivo::eval
