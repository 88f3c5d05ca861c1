// OpenCV's bit-exact bilinear resize (cv::INTER_LINEAR_EXACT) of an 8-bit grey image, to the bit,
// in fewer cycles: the source position of every destination column and row in IEEE double
// arithmetic (as OpenCV computes it, through cv::softdouble), the fraction rounded to 8 bits, a
// horizontal pass into 16-bit fixed point and a vertical pass in 32-bit with one rounding.
// MaskedOrb builds cv::ORB's pyramid with it, where cv::resize took a third of the detector's time.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace vilivo {

// The interpolation weights depend only on the two sizes and cost as much to compute (in software
// floating point) as the resize itself: a LinearExactResizer keeps them for repeated use.
class LinearExactResizer final {
 public:
  LinearExactResizer(cv::Size src, cv::Size dst);
  // src of the constructor's source size, dst allocated at its destination size (CV_8UC1 both;
  // dst may be a submatrix, not src's memory). Gives cv::resize(src, dst, dst.size(), 0, 0,
  // cv::INTER_LINEAR_EXACT).
  void resize(const cv::Mat& src, cv::Mat& dst) const;

  // One axis: destination index i reads source samples offset[i] and offset[i] + 1 with weights
  // w0[i] + w1[i] = 256; indices below `first` take source sample 0, from `last` on the final one.
  struct Axis {
    std::vector<int> offset;
    std::vector<uint16_t> w0, w1;
    int first = 0, last = 0;
  };

 private:
  cv::Size src_, dst_;
  Axis x_, y_;
  std::vector<int> x_group_base_;  // per 8 columns from x_.first: first source byte, or -1
  std::vector<uint8_t> x_shuffle_; // per 8 columns: the byte shuffles to p0 and to p1 lanes
};

}  // namespace vilivo
