#include "vilivo/dataset/png_encoder.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <string>

#include "vilivo/core/error.h"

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

}  // namespace

std::vector<uint8_t> encodePng(const cv::Mat& image, int compression_level) {
  VILIVO_CHECK(image.type() == CV_8UC3 || image.type() == CV_8UC1 || image.type() == CV_16UC1);
  VILIVO_CHECK(!image.empty());
  VILIVO_CHECK(compression_level >= 0 && compression_level <= 9);
  std::vector<uint8_t> out;
  out.reserve(image.total() * image.elemSize() / 2 + 1024);
  Sink sink{&out, {}};
  if (!encodeRows(image, compression_level, &sink))
    throw std::runtime_error("PNG encoding failed: " + sink.error);
  return out;
}

}  // namespace vilivo
