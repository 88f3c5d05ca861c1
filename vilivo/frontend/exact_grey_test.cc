#include "vilivo/frontend/exact_grey.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "vilivo/core/simd.h"

namespace vilivo {
namespace {

// All 2^24 colours, on every SIMD target, against OpenCV.
TEST(ExactGreyTest, IsCvtColorOnEveryColour) {
  cv::Mat bgr(4096, 4096, CV_8UC3);
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      const int i = v * bgr.cols + u;
      bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(i & 255, (i >> 8) & 255, i >> 16);
    }
  cv::Mat want;
  cv::cvtColor(bgr, want, cv::COLOR_BGR2GRAY);
  forEachSimdTarget([&](const SimdTarget& t) {
    cv::Mat got;
    bgrToGrey(bgr, &got);
    ASSERT_EQ(got.type(), CV_8UC1);
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << t.name;
  });
}

// Widths that leave a remainder after the vector steps, and an image that is not continuous.
TEST(ExactGreyTest, OddWidthsAndViews) {
  cv::RNG rng(3);
  for (const int width : {1, 7, 8, 9, 23, 385}) {
    cv::Mat big(5, width + 4, CV_8UC3);
    rng.fill(big, cv::RNG::UNIFORM, 0, 256);
    const cv::Mat view = big.colRange(2, 2 + width);
    cv::Mat want;
    cv::cvtColor(view, want, cv::COLOR_BGR2GRAY);
    forEachSimdTarget([&](const SimdTarget& t) {
      cv::Mat got(1, 1, CV_8UC1);
      bgrToGrey(view, &got);
      EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << width << " " << t.name;
    });
  }
}

}  // namespace
}  // namespace vilivo
