// PNG encoding for the dataset writer, through libpng with the filter and zlib strategy chosen
// for the images a dataset holds, instead of OpenCV's encoder, which tries all five row filters
// (the "adaptive" heuristic) and deflates with the default strategy.
//
// A camera image carries sensor noise: neighbouring pixels differ a little, everywhere. The Sub
// filter (each byte minus the one a pixel to the left) turns that into small residues, and
// run-length deflate (Z_RLE: matches of distance one only) codes them almost as well as full
// LZ77 at a fraction of its cost. Label and free-space images are large flat regions: the Up
// filter makes every row inside a region zero, and RLE codes the runs. On a 640x400 garage frame
// (2-core VM): RGB 7.8 ms and 399 KB against OpenCV's 17.4 ms and 440 KB; labels 0.5 ms and
// 3.6 KB against 2.2 ms and 6.3 KB. The images decode with any PNG reader, to the same pixels.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace vilivo {

// PNG bytes of `image`: CV_8UC3 (OpenCV's BGR order, written as RGB), CV_8UC1 or CV_16UC1.
// `compression_level` is zlib's, 0..9. Deterministic: the same image gives the same bytes.
std::vector<uint8_t> encodePng(const cv::Mat& image, int compression_level = 1);

}  // namespace vilivo
