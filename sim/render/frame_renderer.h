// What every renderer of the harness gives: four camera images, their labels and the exact
// bird's-eye free space of one instant, from a scene, a rig and the vehicle pose.
//
// Two backends implement it:
//  - `embree` (renderer.h), the reference: one ray per pixel along the lens's unprojection, with
//    shadows;
//  - `osmesa` (osmesa_renderer.h), an independent rasteriser: OpenGL cube faces around each
//    camera resampled through the same lens model, without shadows. It exists to cross-check
//    the reference (two renderers that agree are the strongest test of the ground truth).
// Both know nothing of trajectories: render(T_W_B, frame).
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene/scene.h"
#include "sim/render/sensor_model.h"
#include "vilivo/core/rig.h"

namespace vilivo::sim {

enum class RendererBackend : uint8_t { kEmbree, kOsMesa };

// "embree" or "osmesa"; anything else is an InputError naming `where` and the field.
RendererBackend parseRendererBackend(const std::string& name, const std::string& where = "--renderer");
std::string rendererBackendName(RendererBackend backend);

struct RenderOptions {
  RendererBackend backend = RendererBackend::kEmbree;
  SensorModel sensor;
  uint64_t seed = 0;          // keys the sensor noise (with the frame, camera and pixel)
  bool depth = false;         // also render range images
  bool free_space = true;     // also compute the bird's-eye free-space image
  // Off: every surface shows its albedo (radiance = albedo + emission, as if lit by an irradiance
  // of pi from everywhere), the sky its radiance; no lights, no shadows. The backends' lighting
  // differs (osmesa has no shadows), so their cross-check compares images with lighting off.
  bool lighting = true;
  int shadowed_lamps = 2;     // lamps per pixel that cast shadows (the strongest; embree only)
  float lamp_radius = 15.0f;  // lamps without a range light surfaces within this distance
  // osmesa: cube-face texels per fisheye pixel (at the lens's finest angular resolution). Edges
  // are resampled bilinearly from the faces, so denser faces agree better with the reference's
  // one ray per pixel, at a quadratic cost: 2 gives 27-31 dB on the committed scenes at
  // 320x200, 3 gives 28-31 at 320x200 and 30-34 at 640x400 (docs/renderers.md).
  float cube_face_density = 3.0f;
  // A bird's-eye cell is free when its ground is drivable and nothing stands on it below this
  // height (metres above the ground).
  float free_space_clearance = 2.0f;
  // The scene's meshes that move between frames (a scenario's actors, sim/trajectory/actors.h):
  // the scene's owner moves their vertices and calls FrameRenderer::updateMovingMeshes() before
  // the next render. The embree backend only.
  std::vector<size_t> moving_meshes;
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

// How one camera differs, in one frame, from what the rig and the options say: the camera a knock
// moved on its mount, and an exposure its auto-exposure stepped to (a scenario's perturbations,
// sim/perturbation/perturbations.h). The rig stays the calibration the odometry is given.
struct CameraConditions {
  Eigen::Isometry3d T_Ccal_C = Eigen::Isometry3d::Identity();  // the true camera in the calibrated one
  float exposure_gain = 1.0f;                                   // times SensorModel::exposure
};

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // `cameras`: one entry per rig camera, or empty for the rig as it is.
  virtual RenderedFrame render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                               const std::vector<CameraConditions>& cameras) const = 0;
  RenderedFrame render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index) const {
    return render(T_W_B, frame_index, {});
  }
  virtual RendererBackend backend() const = 0;
  // Takes RenderOptions::moving_meshes from the scene again (after its owner moved them).
  virtual void updateMovingMeshes() = 0;
};

// The backend that options.backend names. The scene and rig must outlive the renderer.
std::unique_ptr<FrameRenderer> makeRenderer(const Scene& scene, const Rig& rig,
                                            const RenderOptions& options);

// The rig at the requested resolution (0 x 0: unchanged): every camera scaled by one factor. Throws
// InputError (naming `where` and --resolution) for cameras of different sizes or another aspect.
Rig rigAtResolution(const Rig& rig, int width, int height, const std::string& where);

}  // namespace vilivo::sim
