// Counter-based random numbers.
//
// A draw is a pure function of its key (seed, stream, frame, camera, pixel) and its index within
// that key, never of the order in which threads ask for draws: the same scenario and seed give
// the same noise bit for bit, whatever the thread count. The generator hashes the key with the
// SplitMix64 finaliser (Steele, Lea and Flood 2014) in a Feistel-like chain, which passes
// BigCrush as a counter-based generator; it is fast enough to call once per pixel and channel.
#pragma once

#include <cmath>
#include <cstdint>

namespace vilivo {

// Streams: one per purpose, so that adding draws to one never shifts another.
enum class RandomStream : uint32_t {
  kSensorNoise = 1,
  kCanOdometry = 2,
  kGyro = 3,
  kSegmentationNoise = 4,
  kSceneGeneration = 5,
  kTrajectory = 6,
  kRansac = 7,
  kPerturbation = 8,
};

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class CounterRng final {
 public:
  CounterRng(uint64_t seed, RandomStream stream, uint64_t frame = 0, uint64_t camera = 0,
             uint64_t pixel = 0)
      : key_(splitmix64(prefix(seed, stream, frame, camera) ^ pixel)) {}

  // The part of the key without the pixel, for loops over many pixels of one image:
  // CounterRng::fromPrefix(prefix(seed, stream, frame, camera), pixel) equals
  // CounterRng(seed, stream, frame, camera, pixel).
  static uint64_t prefix(uint64_t seed, RandomStream stream, uint64_t frame, uint64_t camera) {
    uint64_t h = splitmix64(seed);
    h = splitmix64(h ^ static_cast<uint64_t>(stream));
    h = splitmix64(h ^ frame);
    return splitmix64(h ^ (camera << 40));
  }
  static CounterRng fromPrefix(uint64_t prefix, uint64_t pixel) {
    return CounterRng(splitmix64(prefix ^ pixel));
  }

  // The i-th 64-bit draw of this key.
  uint64_t at(uint64_t i) const { return splitmix64(key_ ^ splitmix64(i)); }
  uint64_t next() { return at(counter_++); }

  // Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller; two draws, one value: no hidden state).
  double normal() {
    const double u1 = (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  explicit CounterRng(uint64_t key) : key_(key) {}

  uint64_t key_ = 0;
  uint64_t counter_ = 0;
};

}  // namespace vilivo
