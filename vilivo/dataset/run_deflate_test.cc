#include "vilivo/dataset/run_deflate.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>

#include "vilivo/core/counter_rng.h"
#include "vilivo/core/simd.h"

namespace vilivo {
namespace {

std::vector<uint8_t> deflated(const std::vector<uint8_t>& data, size_t block_bytes = size_t{1} << 18) {
  std::vector<uint8_t> out;
  appendRunDeflate(data.data(), data.size(), &out, block_bytes);
  return out;
}

// zlib's inflater, which checks the codes, the block structure and the Adler-32.
std::vector<uint8_t> inflated(const std::vector<uint8_t>& stream, size_t size) {
  std::vector<uint8_t> out(size + 1);
  uLongf n = out.size();
  const int rc = uncompress(out.data(), &n, stream.data(), stream.size());
  EXPECT_EQ(rc, Z_OK) << "zlib could not inflate the stream";
  out.resize(rc == Z_OK ? n : 0);
  return out;
}

// zlib's own run-length strategy at level 1, for comparison.
size_t zlibRleSize(const std::vector<uint8_t>& data) {
  z_stream z{};
  deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_RLE);
  std::vector<uint8_t> out(deflateBound(&z, data.size()));
  z.next_in = const_cast<Bytef*>(data.data());
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  const size_t n = z.total_out;
  deflateEnd(&z);
  return n;
}

// What a filtered camera row looks like: small residues around zero, some flat stretches.
std::vector<uint8_t> residues(size_t n, uint64_t seed) {
  CounterRng rng(seed, RandomStream::kSensorNoise);
  std::vector<uint8_t> d(n);
  for (size_t i = 0; i < n; ++i) {
    const double u = (rng.next() >> 11) * 0x1.0p-53;
    d[i] = static_cast<uint8_t>(static_cast<int>(std::lround(6.0 * std::tan(3.0 * (u - 0.5)))));
  }
  for (size_t at = n / 7; at + 300 < n; at += n / 5) std::fill(d.begin() + at, d.begin() + at + 300, 0);
  return d;
}

TEST(RunDeflateTest, InflatesToTheInputWhateverItHolds) {
  std::vector<std::vector<uint8_t>> inputs = {{}, {7}, {1, 1}, std::vector<uint8_t>(100000, 42)};
  CounterRng rng(5, RandomStream::kSensorNoise);
  std::vector<uint8_t> random(70000);  // incompressible: stored blocks, more than one
  for (uint8_t& b : random) b = static_cast<uint8_t>(rng.next() >> 56);
  inputs.push_back(random);
  inputs.push_back(residues(300001, 1));
  std::vector<uint8_t> runs;  // runs of every length around the limits of a match
  for (int length = 1; length < 600; ++length) runs.insert(runs.end(), length, static_cast<uint8_t>(length % 3));
  inputs.push_back(runs);
  for (const auto& in : inputs) {
    EXPECT_EQ(inflated(deflated(in), in.size()), in) << in.size() << " bytes";
    EXPECT_EQ(inflated(deflated(in, 1000), in.size()), in) << in.size() << " bytes in blocks of 1000";
  }
  EXPECT_LE(deflated(random).size(), random.size() + 16);  // stored, not expanded by a code
  EXPECT_LT(deflated(std::vector<uint8_t>(100000, 42)).size(), 1000u);
}

// Doubling frequencies make Huffman's tree as deep as the alphabet is long: 19 levels for 20
// symbols, beyond deflate's 15. The code must be limited and still whole.
TEST(RunDeflateTest, LimitsCodesToFifteenBits) {
  std::vector<uint8_t> data;
  for (int s = 0; s < 20; ++s) data.insert(data.end(), size_t{1} << s, static_cast<uint8_t>(s * 10));
  CounterRng rng(2, RandomStream::kSensorNoise);  // shuffled, so that few runs form
  for (size_t i = data.size() - 1; i > 0; --i) std::swap(data[i], data[rng.next() % (i + 1)]);
  const std::vector<uint8_t> stream = deflated(data);
  EXPECT_EQ(inflated(stream, data.size()), data);
  EXPECT_LT(stream.size(), data.size() / 3);  // about 2 bits a byte
}

TEST(RunDeflateTest, DeterministicAndAsSmallAsZlibsRunLengthStrategy) {
  const std::vector<uint8_t> d = residues(768000, 3);
  const std::vector<uint8_t> s = deflated(d);
  EXPECT_EQ(s, deflated(std::vector<uint8_t>(d)));
  EXPECT_LT(static_cast<double>(s.size()), 1.01 * zlibRleSize(d));
}

// The stream's bytes are dataset bytes: every SIMD target writes the scalar one's, on noise, on
// runs of every length and on blocks of every remainder.
TEST(RunDeflateTest, EverySimdTargetWritesTheScalarBytes) {
  std::vector<uint8_t> runs;
  for (int length = 1; length < 600; ++length) runs.insert(runs.end(), length, static_cast<uint8_t>(length % 3));
  const std::vector<std::vector<uint8_t>> inputs = {residues(300001, 1), runs, std::vector<uint8_t>(100000, 42)};
  std::vector<std::vector<uint8_t>> want;
  {
    const ScopedSimdTarget scalar(supportedSimdTargets().back());
    for (const auto& in : inputs) want.push_back(deflated(in, 1000 + in.size() % 7));
  }
  forEachSimdTarget([&](const SimdTarget& t) {
    for (size_t i = 0; i < inputs.size(); ++i)
      EXPECT_EQ(deflated(inputs[i], 1000 + inputs[i].size() % 7), want[i]) << t.name << " input " << i;
  });
}

}  // namespace
}  // namespace vilivo
