// Walking a label image (cv::connectedComponents' CV_32S output) in runs of one label along each
// row: what per-component sums and fills do, without a store per pixel that the next pixel's
// update would wait on.
#pragma once

#include <emmintrin.h>
#include <opencv2/core.hpp>

namespace vilivo {

// f(row, begin, end, label) for every maximal run [begin, end) of one label in a row.
template <class F>
void forEachLabelRun(const cv::Mat& labels, F&& f) {
  CV_DbgAssert(labels.type() == CV_32SC1);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    for (int c = 0; c < labels.cols;) {
      const int begin = c, label = l[c];
      // Four labels a compare while the run goes on (runs are mostly long), then one by one.
      const __m128i run = _mm_set1_epi32(label);
      while (c + 4 <= labels.cols &&
             _mm_movemask_epi8(_mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(l + c)), run)) == 0xFFFF)
        c += 4;
      while (c < labels.cols && l[c] == label) ++c;
      f(r, begin, c, label);
    }
  }
}

}  // namespace vilivo
