// Run-based connected components; a row's matching pixels as bits, its SIMD kernel, once for
// every SIMD target (Highway's foreach_target).
#include "vilivo/frontend/run_components.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/run_components.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <algorithm>
#include <cstring>

#include "vilivo/core/error.h"

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// bits (ceil(cols / 64) words) = the columns of row p equal to value, bit u % 64 of word u / 64.
// A vector of columns a step with vectors of 8 lanes or more: its mask's bits stored as bytes,
// which on a little-endian machine are the words' bytes in order.
void MatchBits(const uint8_t* p, int cols, uint8_t value, uint64_t* bits) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the mask bytes are stored into 64-bit words");
  const int words = (cols + 63) / 64;
  std::fill(bits, bits + words, uint64_t{0});
  const hn::ScalableTag<uint8_t> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  int u = 0;
  if (lanes >= 8) {
    uint8_t* bytes = reinterpret_cast<uint8_t*>(bits);
    const auto v = hn::Set(d, value);
    for (; u + lanes <= cols; u += lanes) hn::StoreMaskBits(d, hn::Eq(hn::LoadU(d, p + u), v), bytes + u / 8);
  }
  for (; u < cols; ++u)
    if (p[u] == value) bits[u >> 6] |= uint64_t{1} << (u & 63);
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(MatchBits);

namespace {

// The first column >= u whose bit is `set` (cols when none); bits past cols are clear.
template <bool kSet>
int nextBit(const uint64_t* bits, int words, int u, int cols) {
  int w = u >> 6;
  if (w >= words) return cols;
  uint64_t x = (kSet ? bits[w] : ~bits[w]) & (~uint64_t{0} << (u & 63));
  while (x == 0) {
    if (++w >= words) return cols;
    x = kSet ? bits[w] : ~bits[w];
  }
  return std::min(cols, w * 64 + __builtin_ctzll(x));
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

RunComponents::RunComponents(const cv::Mat& image, uint8_t value) : rows_(image.rows), cols_(image.cols) {
  VILIVO_CHECK(image.type() == CV_8UC1);
  const int cols = image.cols, words = (cols + 63) / 64;
  std::vector<uint64_t> bits(words);
  std::vector<int> parent;
  int prev_begin = 0, prev_end = 0;  // the previous row's runs: [prev_begin, prev_end)
  for (int r = 0; r < image.rows; ++r) {
    const uint8_t* p = image.ptr<uint8_t>(r);
    HWY_DYNAMIC_DISPATCH(MatchBits)(p, cols, value, bits.data());

    const int row_begin = static_cast<int>(runs_.size());
    int j = prev_begin;
    for (int b = nextBit<true>(bits.data(), words, 0, cols); b < cols;) {
      const int e = nextBit<false>(bits.data(), words, b, cols);
      const int i = static_cast<int>(runs_.size());
      runs_.push_back({r, b, e, 0});
      parent.push_back(i);
      // The runs above that touch [b, e) with 8-connectivity: end >= b and begin <= e. Those
      // ending before b touch no later run of this row either.
      while (j < prev_end && runs_[j].end < b) ++j;
      for (int k = j; k < prev_end && runs_[k].begin <= e; ++k) {
        const int ra = findRoot(parent, k), rb = findRoot(parent, i);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);  // the root is the first run
      }
      b = nextBit<true>(bits.data(), words, e, cols);
    }
    prev_begin = row_begin;
    prev_end = static_cast<int>(runs_.size());
  }
  // A run's root precedes it, so the roots are numbered before their runs look them up.
  for (size_t i = 0; i < runs_.size(); ++i) {
    const int root = findRoot(parent, static_cast<int>(i));
    if (root == static_cast<int>(i)) {
      runs_[i].component = count_++;
      first_run_.push_back(root);
    } else {
      runs_[i].component = runs_[root].component;
    }
  }
}

int64_t RunComponents::firstPixel(int component) const {
  VILIVO_CHECK(component >= 0 && component < count_);
  const Run& run = runs_[first_run_[component]];
  return static_cast<int64_t>(run.row) * cols_ + run.begin;
}

void RunComponents::fill(const std::vector<uint8_t>& paint, uint8_t fill, cv::Mat* image) const {
  VILIVO_CHECK(image && image->type() == CV_8UC1 && image->rows == rows_ && image->cols == cols_);
  VILIVO_CHECK(paint.size() == static_cast<size_t>(count_));
  for (const Run& run : runs_)
    if (paint[run.component]) std::memset(image->ptr<uint8_t>(run.row) + run.begin, fill, run.end - run.begin);
}

}  // namespace vilivo
#endif  // HWY_ONCE
