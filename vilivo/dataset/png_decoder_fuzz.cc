// libFuzzer target for decodeSimplePng, differential: whatever the fast decoder accepts, OpenCV
// must read to the same pixels. The first input byte picks colour or grey (bit 0) and the mode
// (bit 1): the rest is either a PNG file, whose chunk CRCs are put right first (or random
// mutations would hardly ever get past them), or the inflated image data of a small image
// (its width in the next byte, then filter bytes and rows as they come), which the target
// deflates and frames as a PNG, so that every row filter and size gets exercised. A crash, a
// sanitizer report, or an accepted file that OpenCV reads otherwise or not at all is a finding.
// Built and run by scripts/fuzz.sh; seeds are PNGs the dataset writer and OpenCV make.
#include <zlib.h>

#include <opencv2/imgcodecs.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "vilivo/dataset/png_decoder.h"
#include "vilivo/dataset/png_encoder.h"

namespace {

// Every chunk's CRC recomputed, as far as the chunk structure holds.
void fixCrcs(std::vector<uint8_t>* png) {
  size_t pos = 8;
  while (pos + 12 <= png->size()) {
    const uint8_t* p = png->data() + pos;
    const uint32_t len = (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
    if (len > png->size() - pos - 12) return;
    const uint32_t crc = static_cast<uint32_t>(crc32(0, p + 4, len + 4));
    for (int k = 0; k < 4; ++k) (*png)[pos + 8 + len + k] = static_cast<uint8_t>(crc >> (24 - 8 * k));
    pos += 12 + len;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const bool colour = data[0] & 1, raw_mode = data[0] & 2;
  // Raw mode's image: the width from the second byte, as many whole rows as the rest holds.
  const uint32_t width = 1 + data[1] % 64, stride = 1 + width * (colour ? 3 : 1);
  const uint32_t height = static_cast<uint32_t>((size - 2) / stride);
  std::vector<uint8_t> png;
  if (raw_mode) {
    if (height == 0) return 0;
    png = vilivo::pngSignatureAndHeader(width, height, colour);
    uLongf z_size = compressBound(stride * height);
    std::vector<uint8_t> z(z_size);
    if (compress2(z.data(), &z_size, data + 2, stride * height, 1) != Z_OK) return 0;
    vilivo::appendPngChunk("IDAT", z.data(), z_size, &png);
    vilivo::appendPngChunk("IEND", nullptr, 0, &png);
  } else {
    png.assign(data + 1, data + size);
    fixCrcs(&png);
  }
  cv::Mat fast;
  if (!vilivo::decodeSimplePng(png.data(), png.size(), colour, &fast)) {
    // A file raw mode framed may be declined only for a filter byte above 4.
    if (raw_mode) {
      bool bad_filter = false;
      for (uint32_t row = 0; row < height; ++row) bad_filter |= data[2 + size_t{row} * stride] > 4;
      if (!bad_filter) std::abort();
    }
    return 0;
  }
  const cv::Mat cv = cv::imdecode(png, colour ? cv::IMREAD_COLOR : cv::IMREAD_UNCHANGED);
  if (cv.empty() || cv.type() != fast.type() || cv.size() != fast.size() ||
      cv::norm(cv, fast, cv::NORM_INF) != 0.0)
    std::abort();
  return 0;
}
