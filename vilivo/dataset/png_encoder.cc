#include "vilivo/dataset/png_encoder.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <memory>
#include <string>

#include "vilivo/core/error.h"
#include "vilivo/dataset/run_deflate.h"

namespace vilivo {

namespace {

struct Sink {
  std::vector<uint8_t>* out;
  std::string error;
};

void writeBytes(png_structp png, png_bytep data, png_size_t n) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  sink->out->insert(sink->out->end(), data, data + n);
}

void flushNothing(png_structp) {}

// libpng reports errors by calling this and expects it not to return: it records the message
// and jumps back to encodeRows' setjmp.
[[noreturn]] void onError(png_structp png, png_const_charp message) {
  auto* sink = static_cast<Sink*>(png_get_error_ptr(png));
  sink->error = message ? message : "unknown libpng error";
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

// Everything between png_create_write_struct and its destruction, in a function without C++
// objects of its own, so that a longjmp out of libpng skips no destructor.
bool encodeRows(const cv::Mat& image, int level, Sink* sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, onError, onWarning);
  if (!png) {
    sink->error = "out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (sink->error.empty()) sink->error = "out of memory";
    return false;
  }
  const bool colour = image.channels() == 3;
  const int depth = image.depth() == CV_16U ? 16 : 8;
  png_set_write_fn(png, sink, writeBytes, flushNothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
               depth, colour ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, colour ? PNG_FILTER_SUB : PNG_FILTER_UP);
  png_set_compression_level(png, level);
  png_set_compression_strategy(png, Z_RLE);
  png_write_info(png, info);
  if (colour) png_set_bgr(png);
  if (depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  for (int y = 0; y < image.rows; ++y)
    png_write_row(png, const_cast<png_bytep>(image.ptr<png_byte>(y)));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

void appendBigEndian(uint32_t v, std::vector<uint8_t>* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<uint8_t>(v >> shift));
}

// A PNG chunk: length, type, the bytes `write` appends, CRC of type and bytes.
template <typename Write>
void appendChunk(const char* type, std::vector<uint8_t>* out, Write write) {
  const size_t at = out->size();
  appendBigEndian(0, out);
  out->insert(out->end(), type, type + 4);
  write();
  const uint32_t n = static_cast<uint32_t>(out->size() - at - 8);
  for (int k = 0; k < 4; ++k) (*out)[at + k] = static_cast<uint8_t>(n >> (24 - 8 * k));
  appendBigEndian(static_cast<uint32_t>(crc32_z(0, out->data() + at + 4, n + 4)), out);
}

// The 8-bit images at level 1: the rows filtered as libpng would (Sub, BGR to RGB; Up), then
// appendRunDeflate, which does what zlib's run-length strategy does at twice its speed.
std::vector<uint8_t> encodeRunLength(const cv::Mat& image) {
  const int W = image.cols, H = image.rows, channels = image.channels();
  const size_t row_bytes = static_cast<size_t>(W) * channels + 1;  // the filter type first
  const size_t size = row_bytes * H;
  const std::unique_ptr<uint8_t[]> rows(new uint8_t[size]);
  for (int y = 0; y < H; ++y) {
    uint8_t* d = rows.get() + y * row_bytes;
    const uint8_t* s = image.ptr<uint8_t>(y);
    if (channels == 3) {
      d[0] = 1;  // Sub: each byte minus the same channel's a pixel to the left
      d[1] = s[2], d[2] = s[1], d[3] = s[0];
      for (int x = 1; x < W; ++x) {
        d[1 + 3 * x] = static_cast<uint8_t>(s[3 * x + 2] - s[3 * x - 1]);
        d[2 + 3 * x] = static_cast<uint8_t>(s[3 * x + 1] - s[3 * x - 2]);
        d[3 + 3 * x] = static_cast<uint8_t>(s[3 * x] - s[3 * x - 3]);
      }
    } else {
      d[0] = 2;  // Up: each byte minus the one above
      if (y == 0) {
        std::copy(s, s + W, d + 1);
      } else {
        const uint8_t* up = image.ptr<uint8_t>(y - 1);
        for (int x = 0; x < W; ++x) d[1 + x] = static_cast<uint8_t>(s[x] - up[x]);
      }
    }
  }
  std::vector<uint8_t> out = pngSignatureAndHeader(static_cast<uint32_t>(W), static_cast<uint32_t>(H), channels == 3);
  out.reserve(size + size / 8 + 1024);
  appendChunk("IDAT", &out, [&] { appendRunDeflate(rows.get(), size, &out); });
  appendPngChunk("IEND", nullptr, 0, &out);
  return out;
}

}  // namespace

std::vector<uint8_t> pngSignatureAndHeader(uint32_t width, uint32_t height, bool rgb) {
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  appendChunk("IHDR", &out, [&] {
    appendBigEndian(width, &out);
    appendBigEndian(height, &out);
    const uint8_t rest[5] = {8, static_cast<uint8_t>(rgb ? 2 : 0), 0, 0, 0};  // depth, colour type, deflate, filters, no interlace
    out.insert(out.end(), rest, rest + 5);
  });
  return out;
}

void appendPngChunk(const char* type, const uint8_t* data, size_t size, std::vector<uint8_t>* out) {
  appendChunk(type, out, [&] {
    if (size) out->insert(out->end(), data, data + size);
  });
}

std::vector<uint8_t> encodePng(const cv::Mat& image, int compression_level) {
  VILIVO_CHECK(image.type() == CV_8UC3 || image.type() == CV_8UC1 || image.type() == CV_16UC1);
  VILIVO_CHECK(!image.empty());
  VILIVO_CHECK(compression_level >= 0 && compression_level <= 9);
  if (compression_level == 1 && image.depth() == CV_8U) return encodeRunLength(image);
  std::vector<uint8_t> out;
  out.reserve(image.total() * image.elemSize() / 2 + 1024);
  Sink sink{&out, {}};
  if (!encodeRows(image, compression_level, &sink))
    throw std::runtime_error("PNG encoding failed: " + sink.error);
  return out;
}

}  // namespace vilivo
