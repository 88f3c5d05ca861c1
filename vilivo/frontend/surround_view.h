// The surround view: the four fisheye images warped onto the ground plane as one bird's-eye image
// (the paper's "undistort all images ... and warp to generate the surround-view image").
//
// A lookup table is built once from the rig. For every bird's-eye pixel (the BevGrid of the rig:
// 384 x 384 px, 15.3 m, centred on the footprint) it holds the ground point z = 0 in B, the
// cameras that see it, the fisheye pixel in each and the blending weights of at most two. A
// ground point reaches a camera through its extrinsics T_B_C, or through the ground homography
// the rig keeps for it (a workshop calibration's own mapping, GroundMapping::kHomography). A
// camera's weight is its ground resolution squared (pixels per metre, from the projection's
// Jacobian) times a feather that falls to zero at the image border and at the edge of the lens's
// field of view. Each pixel takes its colour from the camera of the largest weight; across a seam
// between two cameras' regions the two are cross-faded over a narrow band (seam_band_m, 0.4 m by
// default), so that a line the two cameras place a few centimetres apart is not drawn twice over
// metres of ground (SeamBlend::kResolution is the wide, weight-proportional cross-fade of old).
// The vehicle's footprint is masked. Per frame the table is applied as a fixed-point bilinear
// remap with the weights folded in (one pass, no per-frame trigonometry).
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vilivo/core/bev_grid.h"
#include "vilivo/core/rig.h"
#include "vilivo/frontend/surround_view_walk.h"

namespace vilivo {

// The values of a bird's-eye free-space mask (as the simulator's exact free space).
inline constexpr uint8_t kMaskObstacle = 0;
inline constexpr uint8_t kMaskUnobserved = 128;  // the vehicle's footprint, or seen by no camera
inline constexpr uint8_t kMaskFree = 255;

// The cameras the surround view needs, in this order.
inline const std::array<const char*, 4> kSurroundCameras = {"front", "rear", "left", "right"};

// Throws InputError(where, "cameras", ...) naming the first of front, rear, left and right that
// the rig lacks.
void requireSurroundCameras(const Rig& rig, const std::string& where);
// Throws InputError(where, "cameras[<name>].ground_homography", ...) for the first camera without
// a ground homography (a rig made from a ground-homography calibration keeps them).
void requireGroundHomographies(const Rig& rig, const std::string& where);

// How a ground point finds its fisheye pixel.
enum class GroundMapping {
  kExtrinsics,  // through T_B_C and the lens
  kHomography,  // through the camera's ground homography (RigCamera::ground_homography) and the lens
};

// How neighbouring cameras are blended.
enum class SeamBlend {
  kBand,        // the best camera alone, cross-faded with its neighbour over seam_band_m at a seam
  kResolution,  // the two best cameras wherever both see, in proportion to their weights
};

struct SurroundViewOptions {
  int size = BevGrid::kPaperSize;
  double extent_m = BevGrid::kPaperExtent;
  // Width in fisheye pixels over which a camera's weight falls to zero at the image border and
  // at the edge of the lens's field of view.
  double feather_px = 24.0;
  // Cameras with a normalised weight below this are dropped from a pixel (then renormalised).
  double min_weight = 0.02;
  SeamBlend seam = SeamBlend::kBand;
  // The width of the cross-fade across a seam, metres (0: a hard seam).
  double seam_band_m = 0.4;
  GroundMapping ground_mapping = GroundMapping::kExtrinsics;
  cv::Vec3b footprint_colour{40, 40, 40};   // BGR
  cv::Vec3b unobserved_colour{0, 0, 0};     // BGR, ground that no camera sees
};

class SurroundView final {
 public:
  static constexpr int kMaxCamerasPerPixel = 2;

  // One camera's contribution to a bird's-eye pixel.
  struct Tap {
    int camera = -1;          // index into the rig's cameras
    Eigen::Vector2d px;       // the fisheye pixel of the ground point
    double weight = 0.0;      // blending weight; the taps of a pixel sum to 1
  };

  // Needs front, rear, left and right (VILIVO_CHECK; loaders call requireSurroundCameras()), and
  // with GroundMapping::kHomography a ground homography for every camera (requireGroundHomographies()).
  // Uses every camera of the rig, in rig order.
  explicit SurroundView(const Rig& rig, const SurroundViewOptions& options = {});

  const BevGrid& grid() const { return grid_; }
  int size() const { return grid_.size(); }
  const SurroundViewOptions& options() const { return options_; }
  size_t cameraCount() const { return cameras_.size(); }
  const std::string& cameraName(size_t i) const { return cameras_[i].name; }
  int cameraWidth(size_t i) const { return cameras_[i].width; }
  int cameraHeight(size_t i) const { return cameras_[i].height; }

  // The bird's-eye image of one frame. `images` are CV_8UC3, one per rig camera in rig order, each
  // of its camera's resolution (VILIVO_CHECK; the dataset reader checks files). `out` is reused
  // when it already has the right size and type.
  void render(const std::vector<cv::Mat>& images, cv::Mat* out) const;
  cv::Mat render(const std::vector<cv::Mat>& images) const;

  // Carries per-camera label images (CV_8UC1, one per rig camera) into the bird's-eye view
  // through the same table: per pixel the blend of the cameras' verdicts free_class[label] at the
  // nearest fisheye pixel; free where that blend exceeds 1/2. Returns a mask with kMaskFree,
  // kMaskObstacle, and kMaskUnobserved on the footprint and where no camera sees the ground.
  cv::Mat labelsToMask(const std::vector<cv::Mat>& labels,
                       const std::array<bool, 256>& free_class) const;

  // render() and labelsToMask() in one walk over the table, the same bytes as the two calls (what
  // the odometry does when its segmenter reads labels: the table and the tap walk are shared).
  // Either output may be null; that half is then skipped.
  void render(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& labels,
              const std::array<bool, 256>& free_class, cv::Mat* out, cv::Mat* label_mask) const;

  // CV_8UC1: kMaskUnobserved on the footprint and on ground no camera sees, kMaskFree elsewhere.
  const cv::Mat& observedMask() const { return observed_; }
  // The taps of one bird's-eye pixel (u = column, v = row) that the blend uses, the largest weight
  // first (weights before fixed-point rounding, summing to 1). Empty on the footprint and on
  // unseen ground.
  std::vector<Tap> taps(int u, int v) const;
  // Every camera that sees the pixel's ground point: taps(), then the others with weight 0.
  std::vector<Tap> views(int u, int v) const;
  bool inFootprint(int u, int v) const;

 private:
  struct CameraInfo {
    std::string name;
    int width = 0, height = 0;
  };
  // The table, as vilivo/frontend/surround_view_walk.h describes it.
  using Walk = internal::SurroundWalk;
  static constexpr int kOffsetBits = Walk::kOffsetBits;
  static constexpr int kRankShift = Walk::kRankShift;
  static constexpr int kCornerShift = Walk::kCornerShift;
  static constexpr int kCameraShift = Walk::kCameraShift;
  static constexpr int kCameraBits = Walk::kCameraBits;
  static constexpr int kSlots = Walk::kSlots;
  static constexpr int kQ = Walk::kQ;
  static constexpr uint8_t kFootprint = Walk::kFootprint;

  BevGrid grid_;
  SurroundViewOptions options_;
  VehicleParams vehicle_;
  std::vector<CameraInfo> cameras_;
  std::vector<uint8_t> tap_count_;   // per bird's-eye pixel, row-major
  std::vector<uint32_t> slot_code_;    // kSlots per pixel, row-major
  std::vector<uint16_t> slot_weight_;  // 4 per slot
  std::vector<Tap> taps_;              // views(), in pixel order
  std::vector<uint32_t> first_tap_;  // per pixel, index of its first tap; size + 1 entries
  cv::Mat observed_;
};

}  // namespace vilivo
