// The 8-connected components of the pixels of one value in a mask, found on runs instead of
// pixels: what the noise model and the virtual LiDAR need (per-component sums over a mask, and
// filling components), without a label image.
//
// Each row is cut into maximal runs of the value (16 pixels a compare); a run joins the runs of
// the row above that touch it, diagonals included, in a union-find whose root is a component's
// first run, so components come out numbered in raster order of their first pixel. The partition
// is cv::connectedComponents(image == value, labels, 8)'s (tested against it); only the numbering
// can differ from OpenCV's. On the 384 x 384 bird's-eye masks a mask has a few thousand runs, and
// the labelling costs a fraction of OpenCV's pass over every pixel plus the walk over its label
// image.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace vilivo {

class RunComponents final {
 public:
  // A maximal run [begin, end) of the value in one row, and its component (0 .. count() - 1).
  struct Run {
    int row;
    int begin;
    int end;
    int component;
  };

  // image: CV_8UC1 (VILIVO_CHECK).
  RunComponents(const cv::Mat& image, uint8_t value);

  // Components, numbered in raster order of their first pixel.
  int count() const { return count_; }
  // Every run of the value, in raster order.
  const std::vector<Run>& runs() const { return runs_; }
  // A component's first pixel in raster order, as row * cols + column.
  int64_t firstPixel(int component) const;

  // Sets every pixel of the components with paint[component] != 0 to `fill` (image of the size
  // given to the constructor).
  void fill(const std::vector<uint8_t>& paint, uint8_t fill, cv::Mat* image) const;

 private:
  int rows_ = 0;
  int cols_ = 0;
  int count_ = 0;
  std::vector<Run> runs_;
  std::vector<int> first_run_;  // per component
};

}  // namespace vilivo
