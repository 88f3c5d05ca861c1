#include "vilivo/frontend/run_components.h"

#include <gtest/gtest.h>

#include "vilivo/core/simd.h"
#include <opencv2/imgproc.hpp>

#include <map>

namespace vilivo {
namespace {

// The runs cover exactly the pixels of the value, each maximal, in raster order; the components
// are cv::connectedComponents' (8-connectivity) up to numbering, numbered in raster order of their
// first pixel, and firstPixel() is that pixel.
void expectSameAsOpenCv(const cv::Mat& image, uint8_t value) {
  SCOPED_TRACE(::testing::Message() << image.cols << "x" << image.rows << ", value " << int(value));
  const RunComponents rc(image, value);
  cv::Mat cv_labels;
  const int cv_count = cv::connectedComponents(image == value, cv_labels, 8, CV_32S);
  ASSERT_EQ(rc.count(), cv_count - 1);

  cv::Mat ours(image.size(), CV_32S, cv::Scalar(-1));
  int prev_row = -1, prev_end = -1;
  for (const RunComponents::Run& run : rc.runs()) {
    ASSERT_TRUE(run.row > prev_row || (run.row == prev_row && run.begin > prev_end)) << "raster order";
    ASSERT_LT(run.begin, run.end);
    ASSERT_TRUE(run.begin == 0 || image.at<uint8_t>(run.row, run.begin - 1) != value) << "maximal";
    ASSERT_TRUE(run.end == image.cols || image.at<uint8_t>(run.row, run.end) != value) << "maximal";
    ASSERT_GE(run.component, 0);
    ASSERT_LT(run.component, rc.count());
    for (int u = run.begin; u < run.end; ++u) ours.at<int>(run.row, u) = run.component;
    prev_row = run.row;
    prev_end = run.end;
  }
  std::map<int, int> to_cv, to_ours;
  std::vector<int64_t> first(rc.count(), -1);
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      const int o = ours.at<int>(v, u), c = cv_labels.at<int>(v, u);
      ASSERT_EQ(o >= 0, image.at<uint8_t>(v, u) == value) << "at " << u << "," << v;
      if (o < 0) continue;
      // One-to-one: every component of ours is one of OpenCV's and back.
      ASSERT_EQ(to_cv.emplace(o, c).first->second, c) << "at " << u << "," << v;
      ASSERT_EQ(to_ours.emplace(c, o).first->second, o) << "at " << u << "," << v;
      if (first[o] < 0) first[o] = static_cast<int64_t>(v) * image.cols + u;
    }
  for (int c = 0; c < rc.count(); ++c) {
    EXPECT_EQ(rc.firstPixel(c), first[c]);
    if (c > 0) {
      EXPECT_LT(first[c - 1], first[c]) << "numbered in raster order";
    }
  }
}

TEST(RunComponentsTest, PartitionIsOpenCvsOnRandomMasks) {
  forEachSimdTarget([](const SimdTarget& t) {
    SCOPED_TRACE(t.name);
    cv::RNG rng(12345);
    const cv::Size sizes[] = {{384, 384}, {1, 1}, {1, 70}, {70, 1}, {17, 9}, {64, 5}, {65, 33}, {130, 47}};
    for (const cv::Size size : sizes)
      for (const double density : {0.0, 0.1, 0.45, 0.6, 0.9, 1.0}) {
        cv::Mat noise(size, CV_32F);
        rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
        // Salt and pepper (many small components, diagonal contacts) and, blurred, blobs.
        expectSameAsOpenCv((noise < density) & 255, 255);
        cv::Mat blobs;
        cv::GaussianBlur(noise, blobs, cv::Size(0, 0), 2.0);
        cv::Mat grey;
        blobs.convertTo(grey, CV_8U, 255.0);
        expectSameAsOpenCv(grey, 127);  // a value that is rare: scattered single pixels
        expectSameAsOpenCv((blobs < 0.5) & 255, 0);
      }
  });
}

TEST(RunComponentsTest, DiagonalContactJoinsAndGapsSeparate) {
  cv::Mat m(6, 8, CV_8UC1, cv::Scalar(0));
  m.at<uint8_t>(0, 0) = m.at<uint8_t>(1, 1) = m.at<uint8_t>(2, 2) = 1;  // one diagonal line
  m.at<uint8_t>(0, 7) = 1;                                              // alone
  m.at<uint8_t>(4, 0) = m.at<uint8_t>(4, 1) = m.at<uint8_t>(5, 3) = 1;  // a gap of one column
  const RunComponents rc(m, 1);
  ASSERT_EQ(rc.count(), 4);
  EXPECT_EQ(rc.firstPixel(0), 0);
  EXPECT_EQ(rc.firstPixel(1), 7);
  EXPECT_EQ(rc.firstPixel(2), 4 * 8);
  EXPECT_EQ(rc.firstPixel(3), 5 * 8 + 3);
  // A U shape: the arms meet only at the bottom row, after both were numbered apart.
  cv::Mat u(4, 5, CV_8UC1, cv::Scalar(0));
  u.col(0).setTo(9);
  u.col(4).setTo(9);
  u.row(3).setTo(9);
  EXPECT_EQ(RunComponents(u, 9).count(), 1);
  expectSameAsOpenCv(m, 1);
  expectSameAsOpenCv(u, 9);
}

TEST(RunComponentsTest, FillPaintsChosenComponents) {
  cv::Mat m(5, 40, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(2, 1, 5, 3)).setTo(255);
  m(cv::Rect(20, 0, 10, 5)).setTo(255);
  const RunComponents rc(m, 255);
  ASSERT_EQ(rc.count(), 2);
  ASSERT_EQ(rc.firstPixel(0), 20);  // row 0 comes first: the tall rectangle is component 0
  rc.fill({0, 1}, 7, &m);
  EXPECT_EQ(cv::countNonZero(m == 7), 15);
  EXPECT_EQ(cv::countNonZero(m == 255), 50);
}

}  // namespace
}  // namespace vilivo
