// The camera sensor: from scene radiance to 8-bit pixel values.
//
//   signal = exposure * radiance * vignetting(theta)          (linear, 1 = full scale)
//   signal += N(0, signal / full_well + read_noise^2)           (shot and read noise)
//   value  = round(255 * sRGB(signal))                          (8-bit quantisation)
//
// vignetting(theta) = 1 - vignetting * (theta / theta_max)^2, theta the angle off the optical
// axis. Noise comes from the counter-based generator keyed by (seed, frame, camera, pixel), so an
// image is the same whatever the thread count.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace vilivo::sim {

struct SensorModel {
  float exposure = 1.0f;      // full-scale signal per unit of radiance
  float vignetting = 0.35f;   // light lost at the edge of the field of view (0: none)
  float full_well = 6000.0f;  // electrons at full scale: shot noise
  float read_noise = 0.004f;  // standard deviation, in full-scale units (about 1 DN)
  bool noise = true;

  // The 8-bit RGB of a pixel seeing `radiance` at `theta` (of `theta_max`); `noise_draws` are
  // three 64-bit random draws for the three channels.
  void expose(const Eigen::Vector3f& radiance, float theta, float theta_max,
              const uint64_t noise_draws[3], uint8_t rgb[3]) const;

  // The noise key of one camera image: every renderer draws a pixel's noise from
  // (noisePrefix(seed, frame, camera), pixel index), so that two backends seeing the same
  // radiance give the same bytes.
  static uint64_t noisePrefix(uint64_t seed, uint64_t frame_index, uint64_t camera);
  // The three draws (R, G, B) of a pixel of the image keyed by noise_prefix.
  static void noiseDraws(uint64_t noise_prefix, uint64_t pixel, uint64_t draws[3]);
  // expose() with the pixel's three draws, written as OpenCV's B, G, R.
  void exposePixel(const Eigen::Vector3f& radiance, float theta, float theta_max,
                   uint64_t noise_prefix, uint64_t pixel, uint8_t bgr[3]) const;

  // Up to kMax pixels of one image, for exposePixels().
  // The lanes beyond `count` are zeros (the kernels read whole vectors).
  struct Pixels {
    static constexpr int kMax = 16;
    int count = 0;
    alignas(64) float radiance[3][kMax] = {};  // R, G, B
    alignas(64) float theta[kMax] = {};
    alignas(64) uint64_t index[kMax] = {};  // the pixel's index in the image, its noise key
    uint8_t* bgr[kMax] = {};                // where its B, G, R go
  };
  // exposePixel() on each of `pixels`, the same bytes, the arithmetic a vector of pixels at a time
  // on every SIMD target (vilivo/core/simd.h).
  void exposePixels(float theta_max, uint64_t noise_prefix, Pixels* pixels) const;

 private:
  // round(255 * sRGB(s)) for s in [0, 1], tabulated at 1/kSrgbSteps steps.
  static constexpr int kSrgbSteps = 65536;
  // The sRGB table indices of n pixels' linear signals after exposure, vignetting and noise;
  // `sums` are each channel's Irwin-Hall sums (the bytes of its 64-bit draw), read only when noise
  // is on.
  void srgbIndices(int n, const float radiance[3][Pixels::kMax], const float theta[Pixels::kMax],
                   float theta_max, const int32_t sums[3][Pixels::kMax], int32_t index[3][Pixels::kMax]) const;
};

}  // namespace vilivo::sim
