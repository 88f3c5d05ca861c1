// The Embree fisheye renderer, the harness's reference backend (frame_renderer.h): four camera
// images, their labels and the exact bird's-eye free space of one instant.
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

#include "sim/render/frame_renderer.h"

namespace vilivo::sim {

struct RenderStats {
  uint64_t primary_rays = 0;
  uint64_t shadow_rays = 0;     // towards lights, and the mirrors' occlusion rays
  uint64_t footprint_rays = 0;  // up from the drivable ground a camera sees (the labels' footprints)
};

class Renderer final : public FrameRenderer {
 public:
  Renderer(const Scene& scene, const Rig& rig, const RenderOptions& options = {});
  ~Renderer();

  using FrameRenderer::render;
  RenderedFrame render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                       const std::vector<CameraConditions>& cameras) const override;
  // render(), counting the rays traced into *stats.
  RenderedFrame render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index, RenderStats* stats,
                       const std::vector<CameraConditions>& cameras = {}) const;
  RendererBackend backend() const override { return RendererBackend::kEmbree; }
  void updateMovingMeshes() override;
  CameraImages renderCamera(size_t camera, const Eigen::Isometry3d& T_W_B,
                            uint64_t frame_index, RenderStats* stats = nullptr) const;
  // The exact free space around the vehicle, from the scene geometry (not from the cameras).
  cv::Mat freeSpace(const Eigen::Isometry3d& T_W_B) const;

  const RenderOptions& options() const { return options_; }
  double bvhBuildMilliseconds() const;

 private:
  struct Impl;
  struct CameraJob;
  CameraJob cameraJob(size_t camera, const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                      const CameraConditions& conditions, CameraImages* out) const;
  void renderTiles(const CameraJob& job, int first, int last, RenderStats* stats) const;
  cv::Mat newFreeSpace() const;
  void freeSpaceRows(const Eigen::Isometry3d& T_W_B, int first, int last, cv::Mat* free_space) const;
  std::unique_ptr<Impl> impl_;
  const Rig& rig_;
  RenderOptions options_;
};

}  // namespace vilivo::sim
