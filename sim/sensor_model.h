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
  // expose() with the pixel's three draws, written as OpenCV's B, G, R.
  void exposePixel(const Eigen::Vector3f& radiance, float theta, float theta_max,
                   uint64_t noise_prefix, uint64_t pixel, uint8_t bgr[3]) const;

 private:
  // The linear signal after exposure, vignetting and noise, R, G, B (out[3] unused).
  void signal(const Eigen::Vector3f& radiance, float theta, float theta_max,
              const uint64_t noise_draws[3], float out[4]) const;
};

}  // namespace vilivo::sim
