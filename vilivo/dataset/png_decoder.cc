// The PNG decoder; the Sub filter of RGB rows, its one SIMD kernel, once for every SIMD target
// (Highway's foreach_target), byte arithmetic that is the same on each.
#include "vilivo/dataset/png_decoder.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/dataset/png_decoder.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <libdeflate.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The Sub filter of an RGB row undone four pixels at a time: a prefix sum over the group (the row
// shifted by one and two pixels, added), plus the previous group's last pixel in every slot.
// Loads read up to 4 bytes past the group, which the caller's buffer holds; stores write only the
// group's 12 bytes. One byte at a time without vectors.
void SubRgb(uint8_t* row, size_t n) {
  size_t i = 0;
#if HWY_TARGET != HWY_SCALAR
  const hn::FixedTag<uint8_t, 16> d;
  alignas(16) static constexpr uint8_t kLowPixel[16] = {0xFF, 0xFF, 0xFF};
  const auto low_pixel = hn::Load(d, kLowPixel);
  auto carry = hn::Zero(d);  // the previous pixel in all four slots
  for (; i + 12 <= n; i += 12) {
    auto x = hn::LoadU(d, row + i);
    x = hn::Add(x, hn::ShiftLeftBytes<3>(d, x));
    x = hn::Add(x, hn::ShiftLeftBytes<6>(d, x));
    x = hn::Add(x, carry);
    uint8_t group[16];
    hn::StoreU(x, d, group);
    std::memcpy(row + i, group, 12);
    const auto last = hn::And(hn::ShiftRightBytes<9>(d, x), low_pixel);
    carry = hn::Or(hn::Or(last, hn::ShiftLeftBytes<3>(d, last)),
                   hn::Or(hn::ShiftLeftBytes<6>(d, last), hn::ShiftLeftBytes<9>(d, last)));
  }
#endif
  for (i = std::max<size_t>(i, 3); i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + row[i - 3]);
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(SubRgb);

namespace {

uint32_t bigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

int paeth(int a, int b, int c) {  // left, up, up-left
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Undoes one row's filter in place; prior is the previous row, unfiltered (zeros for the first).
bool unfilter(uint8_t filter, uint8_t* row, const uint8_t* prior, size_t n, size_t bpp) {
  switch (filter) {
    case 0:
      return true;
    case 1:
      if (bpp == 3) {
        HWY_DYNAMIC_DISPATCH(SubRgb)(row, n);
      } else {
        for (size_t i = bpp; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + row[i - bpp]);
      }
      return true;
    case 2:
      for (size_t i = 0; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + prior[i]);
      return true;
    case 3:
      for (size_t i = 0; i < n; ++i) {
        const int left = i >= bpp ? row[i - bpp] : 0;
        row[i] = static_cast<uint8_t>(row[i] + ((left + prior[i]) >> 1));
      }
      return true;
    case 4:
      for (size_t i = 0; i < n; ++i) {
        const int left = i >= bpp ? row[i - bpp] : 0, up_left = i >= bpp ? prior[i - bpp] : 0;
        row[i] = static_cast<uint8_t>(row[i] + paeth(left, prior[i], up_left));
      }
      return true;
    default:
      return false;
  }
}

struct DecompressorFree {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

}  // namespace

bool decodeSimplePng(const uint8_t* data, size_t size, bool colour, cv::Mat* out) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0) return false;
  size_t pos = 8;
  uint32_t width = 0, height = 0;
  bool have_header = false, have_end = false;
  std::vector<std::pair<const uint8_t*, size_t>> idat;
  size_t idat_bytes = 0;
  while (!have_end) {
    if (size - pos < 12) return false;
    const uint32_t length = bigEndian32(data + pos);
    if (length > size - pos - 12) return false;
    const uint8_t* type = data + pos + 4;
    const uint8_t* body = data + pos + 8;
    if (libdeflate_crc32(0, type, length + 4) != bigEndian32(body + length)) return false;
    if (std::memcmp(type, "IHDR", 4) == 0) {
      // width, height, bit depth 8, colour type 2 (RGB) or 0 (grey), deflate, filters, no interlace
      if (have_header || length != 13) return false;
      width = bigEndian32(body);
      height = bigEndian32(body + 4);
      if (width == 0 || height == 0 || width > (1u << 24) || height > (1u << 24)) return false;
      if (body[8] != 8 || body[9] != (colour ? 2 : 0) || body[10] != 0 || body[11] != 0 || body[12] != 0)
        return false;
      have_header = true;
    } else if (std::memcmp(type, "IDAT", 4) == 0 && have_header) {
      idat.emplace_back(body, length);
      idat_bytes += length;
    } else if (std::memcmp(type, "IEND", 4) == 0 && have_header && !idat.empty()) {
      have_end = true;
    } else {
      return false;  // another chunk, or these out of order: OpenCV's business
    }
    pos += 12 + length;
  }

  const size_t bpp = colour ? 3 : 1, row_bytes = width * bpp, stride = row_bytes + 1;
  // Deflate expands at most 1032:1: a header promising more than the stream can hold (or more
  // than OpenCV's pixel limit) is OpenCV's to reject, before anything is allocated.
  if (static_cast<uint64_t>(width) * height > (uint64_t{1} << 30) ||
      static_cast<uint64_t>(stride) * height > uint64_t{1032} * idat_bytes + 1024)
    return false;
  std::vector<uint8_t> joined;
  const uint8_t* stream = idat.front().first;
  if (idat.size() > 1) {
    joined.reserve(idat_bytes);
    for (const auto& [p, n] : idat) joined.insert(joined.end(), p, p + n);
    stream = joined.data();
  }
  thread_local std::unique_ptr<libdeflate_decompressor, DecompressorFree> inflater(
      libdeflate_alloc_decompressor());
  if (!inflater) return false;
  // The inflated rows, in a buffer kept by the thread (its pages stay mapped from one image to the
  // next), 16 bytes longer than the data for the filters' vector loads.
  const size_t raw_size = stride * height;
  thread_local std::vector<uint8_t> buffer;
  if (buffer.size() < raw_size + 16) buffer.resize(raw_size + 16);
  uint8_t* const raw = buffer.data();
  if (libdeflate_zlib_decompress(inflater.get(), stream, idat_bytes, raw, raw_size, nullptr) !=
      LIBDEFLATE_SUCCESS)
    return false;  // damaged, or not exactly the image's size

  cv::Mat image(static_cast<int>(height), static_cast<int>(width), colour ? CV_8UC3 : CV_8UC1);
  std::vector<uint8_t> zeros(row_bytes, 0);
  const uint8_t* prior = zeros.data();
  for (uint32_t y = 0; y < height; ++y) {
    uint8_t* row = raw + y * stride + 1;
    if (!unfilter(row[-1], row, prior, row_bytes, bpp)) return false;
    prior = row;
    uint8_t* dst = image.ptr<uint8_t>(static_cast<int>(y));
    if (colour) {
      for (uint32_t x = 0; x < width; ++x) {  // RGB -> BGR
        dst[3 * x] = row[3 * x + 2];
        dst[3 * x + 1] = row[3 * x + 1];
        dst[3 * x + 2] = row[3 * x];
      }
    } else {
      std::memcpy(dst, row, row_bytes);
    }
  }
  *out = image;
  return true;
}

}  // namespace vilivo
#endif  // HWY_ONCE
