#include "vilivo/frontend/free_space_segmenter.h"

#include "vilivo/core/error.h"

namespace vilivo {

std::array<bool, 256> defaultFreeClasses() {
  std::array<bool, 256> t{};
  t[1] = true;  // drivable_ground
  t[2] = true;  // lane_marking
  return t;
}

cv::Mat GroundTruthSegmenter::segment(const SegmentationInput& input) const {
  if (!input.labels_in_view.empty() && input.labels_in_view_classes == free_classes_) {
    VILIVO_CHECK(input.labels_in_view.type() == CV_8UC1 && input.labels_in_view.rows == view_.size() &&
                 input.labels_in_view.cols == view_.size());
    return input.labels_in_view.clone();
  }
  VILIVO_CHECK_MSG(input.labels.size() == view_.cameraCount(),
                   "the ground-truth segmenter needs one label image per camera");
  return view_.labelsToMask(input.labels, free_classes_);
}

double freeSpaceIoU(const cv::Mat& mask, const cv::Mat& reference) {
  VILIVO_CHECK(mask.type() == CV_8UC1 && reference.type() == CV_8UC1 &&
               mask.size() == reference.size());
  size_t inter = 0, uni = 0;
  for (int r = 0; r < mask.rows; ++r) {
    const uint8_t* a = mask.ptr<uint8_t>(r);
    const uint8_t* b = reference.ptr<uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) {
      if (a[c] == kMaskUnobserved || b[c] == kMaskUnobserved) continue;
      const bool fa = a[c] != kMaskObstacle, fb = b[c] != kMaskObstacle;
      inter += fa && fb;
      uni += fa || fb;
    }
  }
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 1.0;
}

}  // namespace vilivo
