// The run-length deflate encoder; its tokenizer, the one SIMD kernel, once for every SIMD target
// (Highway's foreach_target): the same tokens on each, so the same bytes (they are dataset bytes).
#include "vilivo/dataset/run_deflate.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/dataset/run_deflate.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>

#include "vilivo/core/error.h"

#ifndef VILIVO_DATASET_RUN_DEFLATE_ONCE
#define VILIVO_DATASET_RUN_DEFLATE_ONCE
namespace vilivo::deflate {

constexpr int kLitLenSymbols = 286;  // 0-255 literals, 256 end of block, 257-285 match lengths
constexpr int kEndOfBlock = 256;
constexpr int kMaxCodeBits = 15;      // the longest literal/length code deflate allows
constexpr int kMaxCodeLengthBits = 7;  // the longest code of the code-length alphabet
constexpr size_t kMinRun = 8;         // shorter runs are rare in noise and cost about as much as literals
constexpr size_t kMaxRun = 258;
constexpr size_t kMaxStored = 65535;  // bytes in a stored block

constexpr int kLengthBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                 31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr int kLengthExtraBits[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};

// Match length 3..258 -> its symbol, the base length of that symbol and its count of extra bits.
struct LengthCode {
  uint16_t symbol, base;
  uint8_t extra;
};
const std::array<LengthCode, kMaxRun + 1>& lengthCodes() {
  static const std::array<LengthCode, kMaxRun + 1> table = [] {
    std::array<LengthCode, kMaxRun + 1> t{};
    for (int length = 3, k = 0; length <= static_cast<int>(kMaxRun); ++length) {
      while (k < 28 && kLengthBase[k + 1] <= length) ++k;
      t[length] = {static_cast<uint16_t>(257 + k), static_cast<uint16_t>(kLengthBase[k]),
                   static_cast<uint8_t>(kLengthExtraBits[k])};
    }
    return t;
  }();
  return table;
}

}  // namespace vilivo::deflate
#endif

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace vilivo::deflate;

// Literals, and runs of kMinRun or more copies of the byte before, into `tokens` (a byte, or
// 0x8000 | run length); the symbols counted into freq (literals into four tables in turn: noise
// residues repeat the same few values, and one table would make each count wait for the last).
// With vectors, sixteen bytes at a time where no run starts among them, told from the bytes equal
// to their predecessor. Returns the number of tokens.
size_t TokenizeBlock(const uint8_t* data, size_t size, uint16_t* tokens, uint32_t* freq) {
  uint32_t lit[4][256] = {{0}};
  std::fill(freq, freq + kLitLenSymbols, 0u);
  const auto& lc = lengthCodes();
#if HWY_TARGET != HWY_SCALAR
  const hn::FixedTag<uint8_t, 16> d;
  const hn::FixedTag<uint16_t, 8> d16;
  const hn::FixedTag<uint8_t, 8> d8;
  constexpr bool kVectors = true;
#else
  constexpr bool kVectors = false;
#endif
  size_t n = 0;
  for (size_t i = 0; i < size;) {
    if (kVectors && i > 0 && i + 32 <= size) {
#if HWY_TARGET != HWY_SCALAR
      // Bit j of `same`: byte i + j equals byte i + j - 1; of `run`: so do the seven after it.
      const auto lo = hn::LoadU(d, data + i), hi = hn::LoadU(d, data + i + 16);
      uint8_t bits[4];
      hn::StoreMaskBits(d, hn::Eq(lo, hn::LoadU(d, data + i - 1)), bits);
      hn::StoreMaskBits(d, hn::Eq(hi, hn::LoadU(d, data + i + 15)), bits + 2);
      const uint32_t same = uint32_t{bits[0]} | uint32_t{bits[1]} << 8 | uint32_t{bits[2]} << 16 | uint32_t{bits[3]} << 24;
      uint32_t run = same & (same >> 1);
      run &= run >> 2;
      run &= run >> 4;
      const int literals = (run & 0xffff) ? __builtin_ctz(run) : 16;
      for (int k = 0; k < literals; ++k) ++lit[k & 3][data[i + k]];
      hn::StoreU(hn::PromoteTo(d16, hn::LowerHalf(d8, lo)), d16, tokens + n);
      hn::StoreU(hn::PromoteTo(d16, hn::UpperHalf(d8, lo)), d16, tokens + n + 8);
      n += literals;  // the tokens stored beyond are overwritten next
      i += literals;
      if (literals == 16) continue;
#endif
    } else if (!(i > 0 && i + kMinRun <= size && data[i] == data[i - 1] &&
                 std::memcmp(data + i, data + i - 1, kMinRun) == 0)) {
      ++lit[0][data[i]];
      tokens[n++] = data[i++];
      continue;
    }
    // A run of data[i - 1] starts at i.
    size_t length = kMinRun;
    while (length < kMaxRun && i + length < size && data[i + length] == data[i - 1]) ++length;
    tokens[n++] = static_cast<uint16_t>(0x8000 | length);
    ++freq[lc[length].symbol];
    i += length;
  }
  for (int b = 0; b < 256; ++b) freq[b] = lit[0][b] + lit[1][b] + lit[2][b] + lit[3][b];
  freq[kEndOfBlock] = 1;
  return n;
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(TokenizeBlock);

namespace {

using namespace vilivo::deflate;

// Code lengths of a Huffman code for freq[0, n) no longer than max_bits; unused symbols get 0.
// Huffman's merge (two queues over the symbols sorted by frequency) gives each leaf a depth; the
// leaves deeper than max_bits are lifted to it, and the code made whole again (Kraft's sum back
// to one) by moving, one at a time, a leaf from the deepest level that has room down by one
// level. The lengths then go out shortest first to the most frequent symbols. Ties break by
// symbol number, so the code depends on the frequencies alone.
void limitedLengths(const uint32_t* freq, int n, int max_bits, uint8_t* len) {
  std::fill(len, len + n, uint8_t{0});
  std::array<int, kLitLenSymbols> sym;
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (freq[i]) sym[m++] = i;
  if (m == 0) return;
  if (m == 1) {  // a code of one symbol: one bit, and a second code word for completeness
    len[sym[0]] = 1;
    len[sym[0] == 0 ? 1 : 0] = 1;
    return;
  }
  std::sort(sym.begin(), sym.begin() + m,
            [&](int a, int b) { return freq[a] != freq[b] ? freq[a] < freq[b] : a < b; });
  // Nodes 0..m-1 are the leaves in that order, m.. the merged nodes in the order made; both
  // queues stay sorted by weight.
  std::array<uint64_t, 2 * kLitLenSymbols> weight;
  std::array<int, 2 * kLitLenSymbols> parent;
  for (int i = 0; i < m; ++i) weight[i] = freq[sym[i]];
  int leaf = 0, merged = m, next = m;
  const auto lightest = [&]() {
    if (leaf < m && (merged >= next || weight[leaf] <= weight[merged])) return leaf++;
    return merged++;
  };
  for (; next < 2 * m - 1; ++next) {
    const int a = lightest(), b = lightest();
    weight[next] = weight[a] + weight[b];
    parent[a] = parent[b] = next;
  }
  std::array<int, 2 * kLitLenSymbols> depth;
  depth[2 * m - 2] = 0;  // the root
  std::array<int, 2 * kLitLenSymbols> count{};  // leaves at each depth
  for (int i = 2 * m - 3; i >= 0; --i) {
    depth[i] = depth[parent[i]] + 1;
    if (i < m) ++count[std::min(depth[i], max_bits)];
  }
  // Kraft's sum in units of 2^-max_bits; lifting leaves made it exceed one.
  uint64_t kraft = 0;
  for (int l = 1; l <= max_bits; ++l) kraft += static_cast<uint64_t>(count[l]) << (max_bits - l);
  while (kraft > (uint64_t{1} << max_bits)) {
    --count[max_bits];  // a leaf at the limit moves to below a leaf at level l, which moves down too
    int l = max_bits - 1;
    while (count[l] == 0) --l;
    --count[l];
    count[l + 1] += 2;
    --kraft;
  }
  int s = m - 1;  // the most frequent symbol
  for (int l = 1; l <= max_bits; ++l)
    for (int k = 0; k < count[l]; ++k) len[sym[s--]] = static_cast<uint8_t>(l);
}

// Canonical codes (RFC 1951, 3.2.2), bit-reversed: deflate sends Huffman codes from their most
// significant bit, into a stream it packs from each byte's least significant bit.
void canonicalCodes(const uint8_t* len, int n, uint16_t* code) {
  int count[kMaxCodeBits + 1] = {0}, next[kMaxCodeBits + 1] = {0};
  for (int i = 0; i < n; ++i) ++count[len[i]];
  count[0] = 0;
  for (int l = 1, c = 0; l <= kMaxCodeBits; ++l) next[l] = c = (c + count[l - 1]) << 1;
  for (int i = 0; i < n; ++i) {
    code[i] = 0;
    for (int b = 0, c = len[i] ? next[len[i]]++ : 0; b < len[i]; ++b)
      code[i] |= static_cast<uint16_t>(((c >> b) & 1) << (len[i] - 1 - b));
  }
}

// The length symbols 257..285 (RFC 1951, 3.2.5): the shortest match each codes, and how many
// extra bits follow it.
// Bits into *out, least significant first. Each put stores the eight bytes from the cursor
// (room the caller reserves) and moves the cursor over the whole bytes: no branch, and at most
// seven bits pending between puts.
struct BitSink {
  std::vector<uint8_t>* out;
  uint8_t* p;  // the byte that holds the pending bits
  uint64_t bits = 0;
  int count = 0;

  explicit BitSink(std::vector<uint8_t>* o) : out(o), p(o->data() + o->size()) {}
  size_t pos() const { return static_cast<size_t>(p - out->data()); }
  void reserve(size_t bytes) {
    const size_t at = pos();
    if (out->size() < at + bytes + 8) out->resize(at + bytes + 8);
    p = out->data() + at;
  }
  void put(uint64_t value, int n) {  // n <= 56
    bits |= value << count;
    count += n;
    std::memcpy(p, &bits, 8);
    p += count >> 3;
    bits >>= count & ~7;
    count &= 7;
  }
  // Pads the pending bits to a byte.
  void align() {
    if (count) *p++ = static_cast<uint8_t>(bits);
    bits = 0;
    count = 0;
  }
};

// One block: literals and runs in `tokens` (a byte, or 0x8000 | run length), its code, written.
class BlockCoder {
 public:
  explicit BlockCoder(size_t max_block) : tokens_(max_block + 16) {}

  void code(const uint8_t* data, size_t size, bool last, BitSink* sink) {
    const size_t n_tokens = HWY_DYNAMIC_DISPATCH(TokenizeBlock)(data, size, tokens_.data(), freq_);
    uint8_t len[kLitLenSymbols];
    uint16_t code[kLitLenSymbols];
    limitedLengths(freq_, kLitLenSymbols, kMaxCodeBits, len);
    canonicalCodes(len, kLitLenSymbols, code);
    int n_lit = kLitLenSymbols;
    while (n_lit > 257 && len[n_lit - 1] == 0) --n_lit;

    // The code lengths of both alphabets (the distance alphabet: one code, distance 1, one bit),
    // run-length coded: 16 repeats the previous length 3-6 times, 17 and 18 are 3-10 and 11-138
    // zeros.
    uint8_t lengths[kLitLenSymbols + 1];
    std::copy(len, len + n_lit, lengths);
    lengths[n_lit] = 1;
    const int n_lengths = n_lit + 1;
    struct CodeLength {
      uint8_t symbol, extra;
    };
    CodeLength cl[2 * (kLitLenSymbols + 1)];
    int n_cl = 0;
    uint32_t cl_freq[19] = {0};
    for (int k = 0; k < n_lengths;) {
      int run = 1;
      while (k + run < n_lengths && lengths[k + run] == lengths[k]) ++run;
      if (lengths[k] == 0 && run >= 3) {
        run = std::min(run, 138);
        cl[n_cl++] = run >= 11 ? CodeLength{18, static_cast<uint8_t>(run - 11)} : CodeLength{17, static_cast<uint8_t>(run - 3)};
        k += run;
      } else if (lengths[k] != 0 && run >= 4) {
        const int repeats = std::min(run - 1, 6);
        cl[n_cl++] = {lengths[k], 0};
        cl[n_cl++] = {16, static_cast<uint8_t>(repeats - 3)};
        k += 1 + repeats;
      } else {
        cl[n_cl++] = {lengths[k], 0};
        ++k;
      }
    }
    for (int k = 0; k < n_cl; ++k) ++cl_freq[cl[k].symbol];
    uint8_t cl_len[19];
    uint16_t cl_code[19];
    limitedLengths(cl_freq, 19, kMaxCodeLengthBits, cl_len);
    canonicalCodes(cl_len, 19, cl_code);
    static constexpr int kOrder[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    int n_cl_len = 19;
    while (n_cl_len > 4 && cl_len[kOrder[n_cl_len - 1]] == 0) --n_cl_len;

    // The block's exact size decides between it and stored blocks (noise that does not compress).
    static constexpr int kExtraBits[19] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 3, 7};
    uint64_t bits = 3 + 5 + 5 + 4 + 3 * n_cl_len;
    for (int k = 0; k < n_cl; ++k) bits += cl_len[cl[k].symbol] + kExtraBits[cl[k].symbol];
    const auto& lc = lengthCodes();
    for (int s = 0; s < kLitLenSymbols; ++s) bits += static_cast<uint64_t>(freq_[s]) * len[s];
    for (int s = 257; s < kLitLenSymbols; ++s) bits += static_cast<uint64_t>(freq_[s]) * (1 + kLengthExtraBits[s - 257]);
    const uint64_t stored_bits = 8 * (size + 5 * ((size + kMaxStored - 1) / kMaxStored + 1)) + 7;
    if (bits > stored_bits) {
      writeStored(data, size, last, sink);
      return;
    }
    sink->reserve(bits / 8 + 16);

    sink->put(last ? 1 : 0, 1);
    sink->put(2, 2);  // dynamic Huffman codes
    sink->put(n_lit - 257, 5);
    sink->put(0, 5);  // one distance code
    sink->put(n_cl_len - 4, 4);
    for (int k = 0; k < n_cl_len; ++k) sink->put(cl_len[kOrder[k]], 3);
    for (int k = 0; k < n_cl; ++k) {
      const CodeLength& c = cl[k];
      sink->put(cl_code[c.symbol], cl_len[c.symbol]);
      if (kExtraBits[c.symbol]) sink->put(c.extra, kExtraBits[c.symbol]);
    }
    // The tokens, with the sink's state in locals (stores through a byte pointer would otherwise
    // make the compiler reload it every token).
    uint32_t packed[kLitLenSymbols];  // code | length << 16
    for (int s = 0; s < kLitLenSymbols; ++s) packed[s] = code[s] | static_cast<uint32_t>(len[s]) << 16;
    BitSink s = *sink;
    for (size_t k = 0; k < n_tokens;) {
      const uint16_t t = tokens_[k];
      if (k + 2 < n_tokens && (t | tokens_[k + 1] | tokens_[k + 2]) < 0x8000) {  // three literals, <= 45 bits
        const uint32_t a = packed[t], b = packed[tokens_[k + 1]], c = packed[tokens_[k + 2]];
        const int la = static_cast<int>(a >> 16), lb = static_cast<int>(b >> 16);
        s.put((a & 0xffff) | uint64_t{b & 0xffff} << la | uint64_t{c & 0xffff} << (la + lb),
              la + lb + static_cast<int>(c >> 16));
        k += 3;
      } else if (t < 0x8000) {
        s.put(packed[t] & 0xffff, static_cast<int>(packed[t] >> 16));
        ++k;
      } else {  // the length's code, its extra bits, distance 1 (code 0, one bit)
        const int run = t & 0x7fff;
        const LengthCode& c = lc[run];
        const int n = static_cast<int>(packed[c.symbol] >> 16);
        s.put((packed[c.symbol] & 0xffff) | uint64_t(run - c.base) << n, n + c.extra + 1);
        ++k;
      }
    }
    s.put(packed[kEndOfBlock] & 0xffff, static_cast<int>(packed[kEndOfBlock] >> 16));
    *sink = s;
  }

 private:
  static void writeStored(const uint8_t* data, size_t size, bool last, BitSink* sink) {
    sink->reserve(size + 5 * (size / kMaxStored + 1));
    size_t done = 0;
    do {
      const size_t n = std::min(size - done, kMaxStored);
      sink->put(last && done + n == size ? 1 : 0, 1);
      sink->put(0, 2);  // stored
      sink->align();
      const uint8_t head[4] = {static_cast<uint8_t>(n), static_cast<uint8_t>(n >> 8),
                               static_cast<uint8_t>(~n), static_cast<uint8_t>(~n >> 8)};
      std::memcpy(sink->p, head, 4);
      if (n > 0) std::memcpy(sink->p + 4, data + done, n);  // an empty input may have no buffer
      sink->p += 4 + n;
      done += n;
    } while (done < size);
  }

  std::vector<uint16_t> tokens_;
  uint32_t freq_[kLitLenSymbols];
};

}  // namespace

void appendRunDeflate(const uint8_t* data, size_t size, std::vector<uint8_t>* out, size_t block_bytes) {
  VILIVO_CHECK(block_bytes > 0);
  VILIVO_CHECK(data != nullptr || size == 0);
  out->push_back(0x78);  // deflate, 32 KB window
  out->push_back(0x01);  // fastest; (0x78 * 256 + 0x01) % 31 == 0
  BitSink sink(out);
  BlockCoder coder(std::min(size, block_bytes));
  size_t done = 0;
  do {
    const size_t n = std::min(size - done, block_bytes);
    coder.code(data + done, n, done + n == size, &sink);
    done += n;
  } while (done < size);
  sink.reserve(4);
  sink.align();
  out->resize(sink.pos());
  const uint32_t adler = static_cast<uint32_t>(adler32_z(1, data, size));
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<uint8_t>(adler >> shift));
}

}  // namespace vilivo
#endif  // HWY_ONCE
