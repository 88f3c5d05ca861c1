// Workshop calibrations in the form the common open surround-view tools write (issue 22): per
// camera an OpenCV FileStorage YAML with the cv::fisheye intrinsics (`camera_matrix` K,
// `dist_coeffs` k1..k4, `resolution`), the undistorted camera K_u made from K by `scale_xy` and
// `shift_xy` (fx' = fx sx, fy' = fy sy, cx' = cx + shift_x, cy' = cy + shift_y), and
// `project_matrix` P, a homography from the undistorted image to the camera's "projected" image;
// and a bird's-eye layout into which each projected image is placed (rotated or transposed) at
// a stated scale around a car rectangle. The import composes, per camera,
//
//   H_ground_from_undistorted = G * L * P,
//
// L the placement (projected pixel -> layout pixel), G the layout's pixels in metres in B (x
// forward = up the layout, y left = towards smaller columns, the vehicle's footprint centred in
// the car rectangle, B at the rear axle: length / 2 - rear_overhang behind the footprint's centre),
// into the project's ground-homography calibration (ground_homography.h), whose extrinsics are
// fitted by least squares. docs/real-data.md lists every convention with the tools' own names.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vilivo/core/rig.h"
#include "vilivo/frontend/ground_homography.h"

namespace vilivo {

// How a camera's projected image enters the layout (the tools' flip step), for a projected image
// of W x H pixels and pixel (px, py):
//   as_is                   (px, py)              the front camera
//   rotate_180              (W-1-px, H-1-py)      the rear ("back") camera
//   transpose_flip_rows     (py, W-1-px)          the left camera: transposed, then rows reversed
//   transpose_flip_columns  (H-1-py, px)          the right camera: transposed, then columns reversed
// then shifted by the camera's offset in the layout.
enum class LayoutPlacement { kAsIs, kRotate180, kTransposeFlipRows, kTransposeFlipColumns };

struct BirdsEyeLayout {
  double m_per_px = 0.01;
  int width_px = 0, height_px = 0;
  // The car rectangle: columns [car_left, car_right), rows [car_top, car_bottom); front up.
  int car_left = 0, car_right = 0, car_top = 0, car_bottom = 0;
  struct Camera {
    std::string name;
    int width_px = 0, height_px = 0;  // of its projected image
    LayoutPlacement placement = LayoutPlacement::kAsIs;
    Eigen::Vector2d offset_px = Eigen::Vector2d::Zero();
  };
  std::vector<Camera> cameras;
  // The car's dimensions, when the layout gives them (a `vehicle` block as in a rig file).
  std::optional<VehicleParams> vehicle;

  const Camera* find(const std::string& name) const;
};

// The layout YAML (docs/real-data.md): m_per_px, size_px [w, h], car_px {left, right, top,
// bottom}, cameras {name: {projected_size_px [w, h], placement, offset_px [x, y]}}, and
// optionally the vehicle block of a rig file. Throws
// InputError naming the file, line and field.
BirdsEyeLayout parseBirdsEyeLayout(const std::string& yaml_text, const std::string& where);

// Projected pixel -> layout pixel, and layout pixel -> (x_B, y_B) in metres (3 x 3, affine).
Eigen::Matrix3d layoutFromProjected(const BirdsEyeLayout::Camera& camera);
Eigen::Matrix3d groundFromLayout(const BirdsEyeLayout& layout, const VehicleParams& vehicle);

// One camera's OpenCV FileStorage file.
struct OpenCvFisheyeCalibration {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Vector4d D = Eigen::Vector4d::Zero();  // k1..k4
  int width = 0, height = 0;
  Eigen::Matrix3d K_u = Eigen::Matrix3d::Identity();  // K scaled and shifted
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();    // undistorted -> projected image
};
// Throws InputError naming the file and the field (a missing or malformed matrix, a skew, a
// non-positive focal length, a resolution outside 2..kMaxImageSide).
OpenCvFisheyeCalibration readOpenCvFisheyeCalibration(const std::string& path);
// The same from the file's text; `where` names it in errors.
OpenCvFisheyeCalibration parseOpenCvFisheyeCalibration(const std::string& text, const std::string& where);

// The ground-homography calibration of the cameras (name -> file), each placed as the layout
// says; the lenses as kannala_brandt with the requested field of view (clamped with a warning
// where the lens stops being monotonic short of it).
GroundHomographyCalibration importOpenCvFisheyeSurround(const std::vector<std::pair<std::string, std::string>>& files,
                                                       const BirdsEyeLayout& layout, const std::string& layout_where,
                                                       const VehicleParams& vehicle, double fov_deg,
                                                       const std::string& name);

}  // namespace vilivo
