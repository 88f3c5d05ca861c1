// The fisheye renderer: four camera images, their labels and the exact bird's-eye free space of
// one instant, from a scene, a rig and the vehicle pose.
//
// Per pixel one primary ray along the lens's unprojection, from the camera pose T_W_B * T_B_C,
// traced by Embree in packets of 16 neighbouring pixels. At the hit, the surface's base colour
// (texture filtered by the pixel footprint, from ray differentials) is lit by
//  - the sun: irradiance times cos(angle of incidence), with a shadow ray (hard shadows),
//  - the sky: a hemisphere term that a surface receives according to how much it faces up,
//  - lamps: intensity / distance^2 times cos(angle of incidence), the strongest few with shadow
//    rays, the others unshadowed, within their range,
//  - the scene's ambient irradiance (indoor bounce light),
// as Lambertian reflection, radiance = albedo / pi * irradiance, plus emission. The sensor model
// turns radiance into 8-bit values. It knows nothing of trajectories: render(T_W_B, frame).
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene.h"
#include "sim/sensor_model.h"
#include "vilivo/core/rig.h"

namespace vilivo::sim {

struct RenderOptions {
  SensorModel sensor;
  uint64_t seed = 0;          // keys the sensor noise (with the frame, camera and pixel)
  bool depth = false;         // also render range images
  bool free_space = true;     // also compute the bird's-eye free-space image
  int shadowed_lamps = 2;     // lamps per pixel that cast shadows (the strongest)
  float lamp_radius = 15.0f;  // lamps without a range light surfaces within this distance
  // A bird's-eye cell is free when its ground is drivable and nothing stands on it below this
  // height (metres above the ground).
  float free_space_clearance = 2.0f;
};

struct CameraImages {
  std::string camera;
  cv::Mat rgb;       // CV_8UC3, in OpenCV's BGR order (cv::imwrite writes it as RGB)
  cv::Mat label;     // CV_8UC1, SemanticClass ids
  cv::Mat range_mm;  // CV_16UC1, distance along the ray in millimetres, 0 without a hit; empty
                     // unless RenderOptions::depth
};

// The bird's-eye free-space image's values.
inline constexpr uint8_t kBevOccupied = 0;
inline constexpr uint8_t kBevEgo = 128;  // the vehicle's own footprint
inline constexpr uint8_t kBevFree = 255;

struct RenderedFrame {
  std::vector<CameraImages> cameras;  // in rig order
  cv::Mat free_space;                 // CV_8UC1, 384 x 384 (BevGrid); empty unless free_space
};

struct RenderStats {
  uint64_t primary_rays = 0;
  uint64_t shadow_rays = 0;
};

class Renderer final {
 public:
  Renderer(const Scene& scene, const Rig& rig, const RenderOptions& options = {});
  ~Renderer();

  RenderedFrame render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index) const;
  CameraImages renderCamera(size_t camera, const Eigen::Isometry3d& T_W_B,
                            uint64_t frame_index, RenderStats* stats = nullptr) const;
  // The exact free space around the vehicle, from the scene geometry (not from the cameras).
  cv::Mat freeSpace(const Eigen::Isometry3d& T_W_B) const;

  const RenderOptions& options() const { return options_; }
  double bvhBuildMilliseconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const Rig& rig_;
  RenderOptions options_;
};

}  // namespace vilivo::sim
