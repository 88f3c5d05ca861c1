// A zlib stream (RFC 1950 around RFC 1951 deflate) for filtered image rows, made for speed: every
// byte is a literal except runs of one repeated byte (matches at distance 1), coded with a
// Huffman table fitted to each block of input. This is what compresses a dataset's images: after
// the PNG row filter a camera image is small noise residues, which LZ77's longer matches do not
// find (zlib at levels 1-9 and libdeflate come out no smaller), and labels are runs. zlib's
// run-length strategy makes files of the same size at half the speed (640x400 RGB frame, 2-core
// VM: 3.0 against 6.6 ms, 388 against 390 KB), spending its time in the general deflate machinery.
// Any inflater reads the stream.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vilivo {

// Appends to *out the zlib stream of data[0, size): header, dynamic-Huffman blocks of about
// `block_bytes` input bytes each (a block's table adapts to its part of the image), Adler-32.
// Deterministic: the same bytes give the same stream.
void appendRunDeflate(const uint8_t* data, size_t size, std::vector<uint8_t>* out,
                      size_t block_bytes = size_t{1} << 18);

}  // namespace vilivo
