#include "vilivo/dataset/png_decoder.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <string>
#include <vector>

#include "vilivo/core/counter_rng.h"
#include "vilivo/core/simd.h"
#include "vilivo/dataset/png_encoder.h"

namespace vilivo {
namespace {

cv::Mat randomImage(cv::Size size, int type, uint64_t seed, int shift) {
  cv::Mat m(size, type);
  CounterRng rng(seed, RandomStream::kSensorNoise);
  for (size_t i = 0; i < m.total() * m.elemSize(); ++i) m.data[i] = static_cast<uint8_t>(rng.next() >> shift);
  return m;
}

// The fast decoder takes the file and gives OpenCV's pixels, to the byte.
void expectDecodedLikeOpenCv(const std::vector<uint8_t>& png, bool colour, const std::string& what) {
  cv::Mat fast;
  ASSERT_TRUE(decodeSimplePng(png.data(), png.size(), colour, &fast)) << what;
  const cv::Mat cv = cv::imdecode(png, colour ? cv::IMREAD_COLOR : cv::IMREAD_UNCHANGED);
  ASSERT_EQ(fast.type(), cv.type()) << what;
  ASSERT_EQ(fast.size(), cv.size()) << what;
  EXPECT_EQ(cv::norm(fast, cv, cv::NORM_INF), 0.0) << what;
}

TEST(PngDecoderTest, ReadsTheWritersFilesAndOpenCvsLikeOpenCv) {
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 1), cv::Size(1, 7), cv::Size(53, 37), cv::Size(640, 400)})
    for (const int type : {CV_8UC3, CV_8UC1})
      for (const int shift : {56, 61}) {  // noise, and few values (long runs)
        const cv::Mat image = randomImage(size, type, size.area() + type + shift, shift);
        const bool colour = type == CV_8UC3;
        const std::string what = std::to_string(size.width) + "x" + std::to_string(size.height) +
                                 (colour ? " RGB" : " grey") + " shift " + std::to_string(shift);
        for (const int level : {1, 6}) expectDecodedLikeOpenCv(encodePng(image, level), colour, what + " level " + std::to_string(level));
        std::vector<uint8_t> theirs;  // libpng's adaptive filters, 8 KB IDAT chunks
        cv::imencode(".png", image, theirs);
        expectDecodedLikeOpenCv(theirs, colour, what + " cv::imencode");
      }
}

// A PNG written by hand with one filter type on every row: each of the five filters undone, for
// grey and RGB, against pixels known in advance.
std::vector<uint8_t> handMadePng(const cv::Mat& image_rgb_or_grey, int filter) {
  const int bpp = image_rgb_or_grey.channels();
  const int n = image_rgb_or_grey.cols * bpp;
  std::vector<uint8_t> raw;
  std::vector<int> prior(n, 0);
  for (int y = 0; y < image_rgb_or_grey.rows; ++y) {
    const uint8_t* row = image_rgb_or_grey.ptr<uint8_t>(y);
    raw.push_back(static_cast<uint8_t>(filter));
    for (int i = 0; i < n; ++i) {
      const int a = i >= bpp ? row[i - bpp] : 0, b = prior[i], c = i >= bpp ? prior[i - bpp] : 0;
      int pred = 0;
      if (filter == 1) pred = a;
      if (filter == 2) pred = b;
      if (filter == 3) pred = (a + b) / 2;
      if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      raw.push_back(static_cast<uint8_t>(row[i] - pred));
    }
    for (int i = 0; i < n; ++i) prior[i] = row[i];
  }
  uLongf z_size = compressBound(raw.size());
  std::vector<uint8_t> z(z_size);
  compress2(z.data(), &z_size, raw.data(), raw.size(), 6);
  z.resize(z_size);
  std::vector<uint8_t> png = pngSignatureAndHeader(static_cast<uint32_t>(image_rgb_or_grey.cols),
                                                    static_cast<uint32_t>(image_rgb_or_grey.rows), bpp == 3);
  appendPngChunk("IDAT", z.data(), z.size(), &png);
  appendPngChunk("IEND", nullptr, 0, &png);
  return png;
}

TEST(PngDecoderTest, UndoesEveryRowFilterOnEverySimdTarget) {
  forEachSimdTarget([](const SimdTarget& t) {
    SCOPED_TRACE(t.name);
    for (const int type : {CV_8UC3, CV_8UC1})
      for (int filter = 0; filter <= 4; ++filter) {
        const cv::Mat rgb = randomImage(cv::Size(19, 11), type, 40 + filter + type, 56);
        const std::vector<uint8_t> png = handMadePng(rgb, filter);
        cv::Mat got;
        ASSERT_TRUE(decodeSimplePng(png.data(), png.size(), type == CV_8UC3, &got)) << "filter " << filter;
        cv::Mat want = rgb.clone();
        if (type == CV_8UC3) {  // the file holds RGB, the decoder gives BGR
          const int from_to[] = {0, 2, 1, 1, 2, 0};
          cv::mixChannels(&rgb, 1, &want, 1, from_to, 3);
        }
        EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << "filter " << filter << " type " << type;
        expectDecodedLikeOpenCv(png, type == CV_8UC3, "filter " + std::to_string(filter));
      }
  });
}

// What it does not take is left to OpenCV: other pixel types, the wrong kind, damage of any sort.
TEST(PngDecoderTest, DeclinesWhatItDoesNotKnow) {
  const cv::Mat grey = randomImage(cv::Size(30, 20), CV_8UC1, 5, 58);
  const cv::Mat rgb = randomImage(cv::Size(30, 20), CV_8UC3, 6, 58);
  cv::Mat out;
  auto declines = [&](const std::vector<uint8_t>& png, bool colour) {
    return !decodeSimplePng(png.data(), png.size(), colour, &out) && out.empty();
  };
  EXPECT_TRUE(declines(encodePng(grey), true));   // grey where colour is asked for
  EXPECT_TRUE(declines(encodePng(rgb), false));   // and the other way
  EXPECT_TRUE(declines(encodePng(randomImage(cv::Size(30, 20), CV_16UC1, 7, 50)), false));  // 16-bit
  std::vector<uint8_t> rgba;
  cv::imencode(".png", randomImage(cv::Size(30, 20), CV_8UC4, 8, 56), rgba);
  EXPECT_TRUE(declines(rgba, true));
  cv::Mat jpeg_src = rgb.clone();
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", jpeg_src, jpeg);
  EXPECT_TRUE(declines(jpeg, true));
  EXPECT_TRUE(declines({}, true));

  const std::vector<uint8_t> good = encodePng(rgb);
  ASSERT_TRUE(decodeSimplePng(good.data(), good.size(), true, &out));
  out.release();
  for (size_t cut : {size_t{7}, size_t{20}, good.size() / 2, good.size() - 1})  // truncated
    EXPECT_TRUE(declines(std::vector<uint8_t>(good.begin(), good.begin() + static_cast<long>(cut)), true)) << cut;
  for (size_t at : {size_t{3}, size_t{12}, size_t{20}, good.size() / 2, good.size() - 6}) {  // one byte flipped
    std::vector<uint8_t> bad = good;
    bad[at] ^= 0x10;
    EXPECT_TRUE(declines(bad, true)) << at;
  }
  // An ancillary chunk (here after IHDR) goes to OpenCV too.
  std::vector<uint8_t> with_text(good.begin(), good.begin() + 33);
  const std::vector<uint8_t> text = {0, 0, 0, 1, 't', 'E', 'X', 't', 'a', 0x75, 0xf3, 0x8b, 0x29};  // CRC right
  with_text.insert(with_text.end(), text.begin(), text.end());
  with_text.insert(with_text.end(), good.begin() + 33, good.end());
  EXPECT_TRUE(declines(with_text, true));
  EXPECT_FALSE(cv::imdecode(with_text, cv::IMREAD_COLOR).empty());  // a valid file: OpenCV reads it
}

}  // namespace
}  // namespace vilivo
