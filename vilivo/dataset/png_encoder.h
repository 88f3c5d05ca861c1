// PNG encoding for the dataset writer, with the row filter and the deflate strategy chosen for
// the images a dataset holds, instead of OpenCV's encoder, which tries all five row filters (the
// "adaptive" heuristic) and deflates with zlib's default strategy.
//
// A camera image carries sensor noise: neighbouring pixels differ a little, everywhere. The Sub
// filter (each byte minus the one a pixel to the left) turns that into small residues, which a
// Huffman code fitted to them compresses; LZ77's longer matches find next to nothing. Label and
// free-space images are large flat regions: the Up filter makes every row inside a region zero,
// and runs code them. At level 1 (the default) 8-bit images take the project's own deflater for
// exactly that, literals and runs (vilivo/dataset/run_deflate.h); the other levels, and 16-bit
// images, go through libpng with zlib's run-length strategy at that level. On a 640x400 garage
// frame (2-core VM, one core): RGB 3.0 ms and 388 KB at level 1, 6.6 ms and 390 KB through
// libpng, 17.4 ms and 440 KB through OpenCV; labels 0.37 ms and 3.2 KB, 0.48 ms and 3.2 KB, 2.2 ms
// and 6.3 KB. The images decode with any PNG reader, to the same pixels.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace vilivo {

// PNG bytes of `image`: CV_8UC3 (OpenCV's BGR order, written as RGB), CV_8UC1 or CV_16UC1.
// `compression_level`: 1 the fast path above, 0 stored, 2..9 zlib's level through libpng.
// Deterministic: the same image gives the same bytes.
std::vector<uint8_t> encodePng(const cv::Mat& image, int compression_level = 1);

// The framing of an 8-bit PNG around rows filtered and deflated elsewhere (the fast level above;
// the decoder's tests and fuzz target): the signature and the IHDR chunk (8-bit, colour type 2 for
// RGB or 0 for grey, deflate, no interlace), then appendPngChunk for the IDAT and IEND chunks.
std::vector<uint8_t> pngSignatureAndHeader(uint32_t width, uint32_t height, bool rgb);
// Appends one chunk: its length, type, data[0, size) and the CRC-32 of type and data.
void appendPngChunk(const char* type, const uint8_t* data, size_t size, std::vector<uint8_t>* out);

}  // namespace vilivo
