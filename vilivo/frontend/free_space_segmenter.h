// The free-space segmentation stage: a bird's-eye image in, a free-space mask out (the paper runs
// ICNet on the 384 x 384 surround view). Here two stand-ins for the network:
//  - GroundTruthSegmenter: the per-camera semantic labels carried into the bird's-eye view through
//    the surround view's own table: what a perfect network on the surround view would see,
//    obstacles smeared outward by the inverse perspective mapping, occluded ground included;
//  - NoisySegmenter (noisy_segmenter.h): that, plus a seeded model of a CNN's errors.
// A real network plugs in by implementing FreeSpaceSegmenter, as OnnxSegmenter (onnx_segmenter.h)
// does for any ONNX model.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vilivo/frontend/surround_view.h"

namespace vilivo {

struct SegmentationInput {
  uint64_t frame = 0;               // frame index (keys the noise of seeded segmenters)
  cv::Mat surround_view;            // CV_8UC3 bird's-eye image
  std::vector<cv::Mat> labels;      // per rig camera CV_8UC1 semantic labels; empty on real data
  // Optional: `labels` already carried into the view for the free classes labels_in_view_classes
  // (SurroundView::render with labels does it in the surround view's own pass). A segmenter that
  // would carry the labels itself with those classes takes this mask instead.
  cv::Mat labels_in_view;
  std::array<bool, 256> labels_in_view_classes{};
};

class FreeSpaceSegmenter {
 public:
  virtual ~FreeSpaceSegmenter() = default;
  virtual std::string name() const = 0;
  // CV_8UC1 of the bird's-eye size: kMaskFree, kMaskObstacle, kMaskUnobserved (footprint and
  // unseen ground).
  virtual cv::Mat segment(const SegmentationInput& input) const = 0;
  // Whether segment() needs input.labels (the simulator's stand-ins do; a network does not).
  virtual bool needsLabels() const { return true; }
};

// The label ids that are free space: the simulator's drivable_ground (1) and lane_marking (2)
// (docs/sim-outputs.md); a real label set passes its own table.
std::array<bool, 256> defaultFreeClasses();

class GroundTruthSegmenter final : public FreeSpaceSegmenter {
 public:
  // Keeps a reference to `view`, which must outlive the segmenter.
  explicit GroundTruthSegmenter(const SurroundView& view,
                                const std::array<bool, 256>& free_classes = defaultFreeClasses())
      : view_(view), free_classes_(free_classes) {}
  std::string name() const override { return "ground-truth"; }
  // Needs input.labels (VILIVO_CHECK), or input.labels_in_view for its free classes.
  cv::Mat segment(const SegmentationInput& input) const override;

 private:
  const SurroundView& view_;
  std::array<bool, 256> free_classes_;
};

// Intersection over union of the free space of two masks, over the pixels that both observe
// (kMaskUnobserved in either is left out; the simulator's ego value 128 is the same). 1 when
// neither has free space.
double freeSpaceIoU(const cv::Mat& mask, const cv::Mat& reference);

}  // namespace vilivo
