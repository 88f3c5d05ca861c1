#include "vilivo/frontend/banded_distance.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>

#include "vilivo/core/counter_rng.h"
#include "vilivo/core/simd.h"

namespace vilivo {
namespace {

// OpenCV's exact transform of both kinds, merged: the reference.
cv::Mat reference(const cv::Mat& binary) {
  const cv::Mat non_zero = binary != 0;
  cv::Mat zero, d_non_zero, d_zero;
  cv::bitwise_not(non_zero, zero);
  cv::distanceTransform(non_zero, d_non_zero, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(zero, d_zero, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat out = d_zero.clone();
  d_non_zero.copyTo(out, non_zero);
  return out;
}

void expectBandedEqualOn(const cv::Mat& binary, int band, const std::string& what);

// Every pixel within the band has OpenCV's value, to the bit; every other one the far value. On
// every SIMD target.
void expectBandedEqual(const cv::Mat& binary, int band, const std::string& what) {
  forEachSimdTarget([&](const SimdTarget& t) { expectBandedEqualOn(binary, band, what + " (" + t.name + ")"); });
}

void expectBandedEqualOn(const cv::Mat& binary, int band, const std::string& what) {
  const cv::Mat got = distanceToOtherKind(binary, band), want = reference(binary);
  ASSERT_EQ(got.type(), CV_32FC1);
  ASSERT_EQ(got.size(), binary.size());
  const float far = std::sqrt(static_cast<float>(band * band + 1));
  int bad = 0;
  for (int v = 0; v < binary.rows; ++v)
    for (int u = 0; u < binary.cols; ++u) {
      const float w = want.at<float>(v, u) <= band ? want.at<float>(v, u) : far;
      const float g = got.at<float>(v, u);
      if (std::memcmp(&w, &g, sizeof w) != 0 && bad++ < 5)
        ADD_FAILURE() << what << " band " << band << " at (" << u << ", " << v << "): " << g
                      << ", OpenCV " << want.at<float>(v, u);
    }
  EXPECT_EQ(bad, 0) << what << " band " << band;
}

cv::Mat randomBlobs(int rows, int cols, uint64_t seed, int blobs) {
  cv::Mat m(rows, cols, CV_8UC1, cv::Scalar(0));
  for (int b = 0; b < blobs; ++b) {
    CounterRng r(seed, RandomStream::kSegmentationNoise, 99, 0, b);
    const cv::Point c(static_cast<int>(r.uniform() * cols), static_cast<int>(r.uniform() * rows));
    const cv::Size axes(1 + static_cast<int>(r.uniform() * 30), 1 + static_cast<int>(r.uniform() * 12));
    cv::ellipse(m, c, axes, 180.0 * r.uniform(), 0, 360, cv::Scalar(255), cv::FILLED);
  }
  return m;
}

TEST(BandedDistanceTest, MatchesOpenCVWithinTheBand) {
  for (int band : {1, 2, 3, 10, 40, 127}) {
    expectBandedEqual(randomBlobs(384, 384, 1, 60), band, "blobs 384x384");
    expectBandedEqual(randomBlobs(53, 37, 2, 6), band, "blobs 53x37");  // no multiple of 8 or 16
  }
  // Salt and pepper: every pixel on a boundary.
  cv::Mat noise(100, 131, CV_8UC1);
  for (int v = 0; v < noise.rows; ++v)
    for (int u = 0; u < noise.cols; ++u)
      noise.at<uint8_t>(v, u) = CounterRng(3, RandomStream::kSegmentationNoise, v, u, 0).uniform() < 0.3 ? 7 : 0;
  for (int band : {1, 5, 127}) expectBandedEqual(noise, band, "salt and pepper");
}

TEST(BandedDistanceTest, WideBandsGoThroughOpenCV) {
  expectBandedEqual(randomBlobs(200, 170, 4, 10), 128, "blobs");
  expectBandedEqual(randomBlobs(200, 170, 4, 10), 400, "blobs");
}

TEST(BandedDistanceTest, OneKindOnlyIsFarEverywhere) {
  for (int value : {0, 255}) {
    const cv::Mat m(40, 70, CV_8UC1, cv::Scalar(value));
    for (int band : {4, 200}) {
      const cv::Mat d = distanceToOtherKind(m, band);
      double lo, hi;
      cv::minMaxLoc(d, &lo, &hi);
      const float far = std::sqrt(static_cast<float>(band * band + 1));
      EXPECT_EQ(lo, far) << value << " band " << band;
      EXPECT_EQ(hi, far) << value << " band " << band;
    }
  }
}

// A single pixel of the other kind: the distances are the exact Euclidean ones up to the band,
// also across the image border (outside pixels are of neither kind).
TEST(BandedDistanceTest, OnePixelGivesEuclideanDistances) {
  cv::Mat m(30, 30, CV_8UC1, cv::Scalar(1));
  m.at<uint8_t>(2, 27) = 0;
  const int band = 6;
  const cv::Mat d = distanceToOtherKind(m, band);
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 30; ++u) {
      const int d2 = (u - 27) * (u - 27) + (v - 2) * (v - 2);
      const float want = d2 == 0 ? 1.0f : d2 <= band * band ? std::sqrt(static_cast<float>(d2))
                                                           : std::sqrt(static_cast<float>(band * band + 1));
      EXPECT_EQ(d.at<float>(v, u), want) << u << ", " << v;
    }
}

// A refresh after a change in a rectangle gives what a fresh transform gives, to the bit: inside,
// near the border, for a rectangle reaching past the image, and on the wide-band path.
TEST(BandedDistanceTest, RefreshAfterAChangeEqualsAFreshTransform) {
  const std::vector<cv::Rect> changes = {cv::Rect(60, 70, 12, 30), cv::Rect(0, 0, 9, 5),
                                         cv::Rect(150, 120, 40, 40), cv::Rect(-5, 100, 20, 3)};
  int k = 0;
  for (int band : {3, 9, 130}) {
    for (const cv::Rect& r : changes) {
      cv::Mat m = randomBlobs(140, 170, 10 + k, 25);
      cv::Mat dist = distanceToOtherKind(m, band);
      const cv::Rect inside = r & cv::Rect(0, 0, m.cols, m.rows);
      for (int v = inside.y; v < inside.y + inside.height; ++v)  // flip every other pixel there
        for (int u = inside.x; u < inside.x + inside.width; ++u)
          if ((u + v + k) % 3 != 0) m.at<uint8_t>(v, u) = m.at<uint8_t>(v, u) ? 0 : 255;
      refreshDistanceToOtherKind(m, band, r, &dist);
      const cv::Mat want = distanceToOtherKind(m, band);
      EXPECT_EQ(cv::countNonZero(dist != want), 0) << "band " << band << " rect " << r;
      ++k;
    }
  }
}

}  // namespace
}  // namespace vilivo
