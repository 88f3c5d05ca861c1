// cv::ORB's features to the bit, in less time where a mask leaves part of the image out.
//
// The same keypoints in the same order (position, size, angle, Harris response, octave) and the
// same descriptors as cv::ORB::create(max_features, scale_factor, levels, edge_threshold, 0, 2,
// HARRIS_SCORE, patch_size, fast_threshold)->detectAndCompute(grey, mask, ...), so that results
// (and the e2e bounds and published tables that rest on them) do not move. What it does
// differently is only where the work goes: the pyramid levels of the image and of the mask come
// from LinearExactResizer (cv::resize INTER_LINEAR_EXACT to the bit, with the interpolation
// weights computed once), FAST runs only over the mask's bounding box inside the edge threshold
// (cv::FAST on that window finds the same corners there: the ring and the non-maximum test reach
// 4 px), levels keep their own borders instead of one pyramid buffer, and the descriptors' 7x7
// Gaussian blur (cv::GaussianBlur on the level inside its border, as cv::ORB calls it) covers
// only the rows the sampling patterns reach, on the levels that have keypoints.
//
// The descriptor pattern for patch sizes other than 31 is the one cv::ORB draws (256 point pairs
// from cv::RNG(0x34985739), uniform in the patch); for patch size 31 cv::ORB uses its learned
// pattern, and MaskedOrb hands that case to cv::ORB itself.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "vilivo/frontend/exact_resize.h"

namespace vilivo {

struct OrbParams {
  int max_features = 500;
  float scale_factor = 1.2f;
  int levels = 8;
  int edge_threshold = 31;  // px from a level's border; also a bound on the patch radius
  int patch_size = 31;
  int fast_threshold = 20;
};

class MaskedOrb final {
 public:
  // image_size: the size most calls will see (the pyramid's resize weights are prepared for it;
  // other sizes work too, at the cost of preparing them per call).
  MaskedOrb(const OrbParams& params, cv::Size image_size);

  // grey: CV_8UC1; mask: empty or CV_8UC1 of grey's size, detection where non-zero.
  // descriptors: CV_8U, 32 bytes a row, row i for keypoints[i] (released when there are none).
  void detectAndCompute(const cv::Mat& grey, const cv::Mat& mask,
                        std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) const;

  const OrbParams& params() const { return params_; }

 private:
  // Everything that depends only on the parameters and the image size.
  struct Plan {
    cv::Size image_size;
    std::vector<cv::Size> level_size;
    std::vector<float> level_scale;
    std::vector<int> features_per_level;
    std::vector<LinearExactResizer> resizers;  // resizers[l - 1]: level l - 1 to level l
  };
  Plan makePlan(cv::Size image_size) const;
  void detect(const Plan& plan, const cv::Mat& grey, const cv::Mat& mask,
              std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) const;
  void describe(const uint8_t* center, int step, float cos_angle, float sin_angle,
                uint8_t* descriptor) const;

  OrbParams params_;
  int border_;                    // each level's border, as cv::ORB pads its pyramid
  std::vector<int> umax_;         // half-widths of the circular patch's rows (the angle)
  // 512 points, 256 pairs of sample offsets (floats of integers; 16-byte aligned by new), and
  // the farthest row a rotated, rounded point can lie from its centre.
  std::vector<float> pattern_x_, pattern_y_;
  int pattern_reach_ = 0;
  Plan plan_;
  cv::Ptr<cv::ORB> fallback_;     // patch size 31
};

}  // namespace vilivo
