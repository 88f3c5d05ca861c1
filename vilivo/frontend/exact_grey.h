// cv::cvtColor(bgr, grey, COLOR_BGR2GRAY) on 8 bits to the bit, without OpenCV's dispatch: the
// features' grey bird's-eye view every frame. OpenCV's fixed point: the BT.601 weights in Q15
// (3735 B + 19235 G + 9798 R, summing to 2^15), rounded half up, shifted by 15 (tested against
// cv::cvtColor on all 2^24 colours).
#pragma once

#include <opencv2/core.hpp>

namespace vilivo {

// bgr: CV_8UC3, any size, continuous or not. grey is reused when it has the size and type.
// A vector of pixels a step on every SIMD target (vilivo/core/simd.h), the same values on each.
void bgrToGrey(const cv::Mat& bgr, cv::Mat* grey);

}  // namespace vilivo
