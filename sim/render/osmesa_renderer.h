// The OSMesa backend (frame_renderer.h): an OpenGL rasteriser, independent of the Embree
// reference, that the harness uses to cross-check it.
//
// A 190 degree lens sees more than a hemisphere, which no single perspective projection covers.
// So each camera renders the faces of a cube around its centre (only those its field of view
// reaches, five for a 190 degree lens) into float images: linear radiance, the class id and the
// range. Each fisheye pixel then looks up its bearing, camera.unproject(pixel) as the Embree rays
// use, in the face it points into: radiance bilinearly, the label and range from the nearest
// texel. The sensor model (exposure, vignetting, noise with the same keys) turns radiance into
// bytes exactly as in the reference, so where both see the same radiance they give the same bytes.
//
// Textures are sRGB, mip-mapped in linear light, and filtered in the shader as the
// reference filters them: the level from the minor axis of the footprint, up to four trilinear
// taps along its major axis, the footprint being the face texel's scaled up to the fisheye pixel
// it will be resampled into (a face texel is smaller, and without that the faces would keep
// texture detail that the fisheye pixel averages away). Mesa's own anisotropic filter is not
// used: it made a frame take 90 s instead of 0.3 s. Lighting is the reference's without shadows:
// sun, sky, ambient, and every lamp within its range. Faces have RenderOptions::cube_face_density
// texels per fisheye pixel, with a guard ring so that bilinear lookups never cross a face's edge.
//
// The bird's-eye free space is an orthographic render from the clearance height straight down in
// the vehicle frame, one fragment per cell at the cell's centre: the highest surface below the
// clearance decides, as the reference's vertical rays do.
//
// Software OpenGL through Mesa's llvmpipe (libosmesa6); one GL context per renderer, used by one
// thread at a time (render() takes a lock).
#pragma once

#include <memory>

#include "sim/render/frame_renderer.h"

namespace vilivo::sim {

class OsMesaRenderer final : public FrameRenderer {
 public:
  // Throws if OSMesa cannot give an OpenGL 4.5 core context.
  OsMesaRenderer(const Scene& scene, const Rig& rig, const RenderOptions& options = {});
  ~OsMesaRenderer() override;

  using FrameRenderer::render;
  void updateMovingMeshes() override {}  // it refuses moving meshes (makeRenderer)
  RenderedFrame render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                       const std::vector<CameraConditions>& cameras) const override;
  RendererBackend backend() const override { return RendererBackend::kOsMesa; }

  // Pixels per side of a camera's cube faces, guard ring included.
  int faceSize(size_t camera) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vilivo::sim
