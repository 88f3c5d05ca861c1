#include "vilivo/dataset/png_encoder.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "vilivo/core/counter_rng.h"

namespace vilivo {
namespace {

cv::Mat noisyImage(int type, uint64_t seed) {
  cv::Mat m(37, 53, type);  // odd sizes: no row is a multiple of anything
  CounterRng rng(seed, RandomStream::kSensorNoise);
  const size_t bytes = m.total() * m.elemSize();
  for (size_t i = 0; i < bytes; ++i) m.data[i] = static_cast<uint8_t>(rng.next() >> 56);
  // A flat region, as labels have.
  m(cv::Rect(5, 5, 20, 20)).setTo(cv::Scalar::all(3));
  return m;
}

TEST(PngEncoderTest, DecodesToTheSamePixelsForEveryImageType) {
  for (const int type : {CV_8UC3, CV_8UC1, CV_16UC1}) {
    const cv::Mat image = noisyImage(type, 3 + type);
    for (const int level : {0, 1, 9}) {
      const std::vector<uint8_t> png = encodePng(image, level);
      const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
      ASSERT_EQ(back.type(), type) << "type " << type;
      ASSERT_EQ(back.size(), image.size());
      EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << "type " << type << " level " << level;
    }
  }
}

// The row filters' edge cases: one row (Up against nothing), one column (Sub against nothing),
// one pixel, and an image larger than one deflate block.
TEST(PngEncoderTest, DecodesEveryShapeAtTheFastLevel) {
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 1), cv::Size(1, 7), cv::Size(1280, 300)})
    for (const int type : {CV_8UC3, CV_8UC1}) {
      cv::Mat image(size, type);
      CounterRng rng(size.area() + type, RandomStream::kSensorNoise);
      for (size_t i = 0; i < image.total() * image.elemSize(); ++i) image.data[i] = static_cast<uint8_t>(rng.next() >> 60);
      const cv::Mat back = cv::imdecode(encodePng(image, 1), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(back.size(), size);
      EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << size << " type " << type;
    }
}

TEST(PngEncoderTest, WritesColourAsRgbLikeOpenCv) {
  cv::Mat bgr(4, 4, CV_8UC3, cv::Scalar(10, 20, 200));  // B, G, R
  std::vector<uint8_t> ours = encodePng(bgr), theirs;
  cv::imencode(".png", bgr, theirs);
  const cv::Mat a = cv::imdecode(ours, cv::IMREAD_UNCHANGED), b = cv::imdecode(theirs, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);  // OpenCV writes RGB and reads back BGR
  EXPECT_EQ(a.at<cv::Vec3b>(0, 0)[2], 200);
}

TEST(PngEncoderTest, SameImageSameBytesAndSmallOnFlatImages) {
  const cv::Mat image = noisyImage(CV_8UC3, 9);
  EXPECT_EQ(encodePng(image), encodePng(image.clone()));
  const cv::Mat flat(400, 640, CV_8UC1, cv::Scalar(2));
  EXPECT_LT(encodePng(flat).size(), 2000u);  // 256000 pixels
}

TEST(PngEncoderTest, RejectsTypesItCannotWrite) {
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_32FC1)), std::logic_error);
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_8UC1), 12), std::logic_error);
  EXPECT_THROW(encodePng(cv::Mat()), std::logic_error);
}

}  // namespace
}  // namespace vilivo
