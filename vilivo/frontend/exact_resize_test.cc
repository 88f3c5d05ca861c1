#include "vilivo/frontend/exact_resize.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "vilivo/core/simd.h"

namespace vilivo {
namespace {

cv::Mat noise(cv::RNG& rng, cv::Size size, bool binary) {
  cv::Mat m(size, CV_8UC1);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  if (binary) m = m > 128;
  return m;
}

void expectLikeOpenCv(const cv::Mat& src, cv::Size to) {
  cv::Mat want, got(to, CV_8UC1);
  cv::resize(src, want, to, 0, 0, cv::INTER_LINEAR_EXACT);
  const LinearExactResizer resizer(src.size(), to);
  forEachSimdTarget([&](const SimdTarget& t) {
    got.setTo(0);
    resizer.resize(src, got);
    ASSERT_EQ(cv::norm(want, got, cv::NORM_INF), 0)
        << src.cols << "x" << src.rows << " -> " << to.width << "x" << to.height << " on " << t.name;
  });
}

// Down and up, odd and tiny sizes (1 px clamps everything), grey noise and binary masks; the
// shuffling and the gathering code, on every SIMD target.
TEST(ExactResizeTest, EqualsOpenCvInterLinearExact) {
  cv::RNG rng(11);
  for (int i = 0; i < 1500; ++i) {
    const cv::Size from(rng.uniform(1, 70), rng.uniform(1, 70));
    const cv::Size to(rng.uniform(1, 90), rng.uniform(1, 90));
    expectLikeOpenCv(noise(rng, from, i % 3 == 0), to);
  }
}

// The ORB pyramid of the surround view: 384 px down by 1.2 per level, each level from the last.
TEST(ExactResizeTest, ChainsAPyramidLikeOpenCv) {
  cv::RNG rng(3);
  for (bool binary : {false, true}) {
    cv::Mat ours = noise(rng, cv::Size(384, 384), binary), theirs = ours.clone();
    for (int level = 1; level < 8; ++level) {
      const int n = cvRound(384 * (1.0f / static_cast<float>(std::pow(1.2, level))));
      expectLikeOpenCv(ours, cv::Size(n, n));
      const LinearExactResizer resizer(ours.size(), cv::Size(n, n));
      cv::Mat next(n, n, CV_8UC1);
      resizer.resize(ours, next);
      cv::resize(theirs, theirs, cv::Size(n, n), 0, 0, cv::INTER_LINEAR_EXACT);
      ASSERT_EQ(cv::norm(next, theirs, cv::NORM_INF), 0) << "level " << level;
      ours = next;
    }
  }
}

TEST(ExactResizeTest, WritesIntoASubmatrix) {
  cv::RNG rng(5);
  const cv::Mat src = noise(rng, cv::Size(50, 40), false);
  cv::Mat canvas(60, 70, CV_8UC1, cv::Scalar(7));
  cv::Mat inside = canvas(cv::Rect(5, 6, 41, 33));
  LinearExactResizer(src.size(), inside.size()).resize(src, inside);
  cv::Mat want;
  cv::resize(src, want, inside.size(), 0, 0, cv::INTER_LINEAR_EXACT);
  EXPECT_EQ(cv::norm(inside, want, cv::NORM_INF), 0);
  EXPECT_EQ(canvas.at<uint8_t>(5, 5), 7);  // around it untouched
  EXPECT_EQ(canvas.at<uint8_t>(39, 46), 7);
}

TEST(ExactResizeTest, RejectsOtherSizesAndTypes) {
  const LinearExactResizer resizer(cv::Size(40, 30), cv::Size(20, 15));
  cv::Mat dst(15, 20, CV_8UC1);
  EXPECT_THROW(resizer.resize(cv::Mat(31, 40, CV_8UC1, cv::Scalar(0)), dst), std::exception);
  EXPECT_THROW(resizer.resize(cv::Mat(30, 40, CV_8UC3, cv::Scalar(0)), dst), std::exception);
  cv::Mat wrong(16, 20, CV_8UC1);
  EXPECT_THROW(resizer.resize(cv::Mat(30, 40, CV_8UC1, cv::Scalar(0)), wrong), std::exception);
  EXPECT_THROW(LinearExactResizer(cv::Size(0, 3), cv::Size(2, 2)), std::exception);
}

}  // namespace
}  // namespace vilivo
