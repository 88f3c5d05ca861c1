// Decoding the PNGs a dataset holds, fast: 8-bit RGB (camera images) and 8-bit grey (labels,
// free space), not interlaced, with no chunk but IHDR, IDAT and IEND, as this project's writer
// makes them. The zlib stream is inflated by libdeflate (2.3x zlib's speed on a camera image
// here), the five PNG row filters undone (Sub on RGB rows in SSE2), RGB turned into OpenCV's BGR:
// a 640x400 camera image in about 2.4 ms instead of cv::imread's 5.8 (one core). The pixels are those cv::imdecode gives
// (tested). Anything else (another colour type or depth, interlacing, ancillary chunks, a bad
// checksum, a truncated or damaged stream) is declined, for the caller to hand to OpenCV, which
// reads or rejects it as before.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>

namespace vilivo {

// colour: the file must be RGB and *out becomes CV_8UC3 BGR (as cv::IMREAD_COLOR); otherwise
// grey, CV_8UC1 (as cv::IMREAD_UNCHANGED). Returns false, *out untouched, where declined.
bool decodeSimplePng(const uint8_t* data, size_t size, bool colour, cv::Mat* out);

}  // namespace vilivo
