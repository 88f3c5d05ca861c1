// The camera rig and the vehicle it is mounted on, as a rig file describes them (docs/rig-format.md).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vilivo/core/camera_model.h"

namespace vilivo {

// The vehicle's geometry in the base frame B (origin on the ground below the rear axle centre,
// x forward, y left). The footprint is the rectangle [-rear_overhang, length - rear_overhang] x
// [-width / 2, width / 2].
struct VehicleParams {
  double wheelbase = 0.0;
  double track = 0.0;
  double length = 0.0;
  double width = 0.0;
  double rear_overhang = 0.0;
  double max_steering_angle_deg = 0.0;

  // The centre of the footprint in B: the centre of the bird's-eye view.
  Eigen::Vector2d footprintCentre() const { return {0.5 * length - rear_overhang, 0.0}; }
  double maxSteeringAngle() const;  // radians
};

// A camera image's width and height at most (rig files and --resolution): images are allocated
// from them.
inline constexpr int kMaxImageSide = 8192;
// A rig's cameras at most, and its file's size (parseRig, loadRig: InputError beyond).
inline constexpr size_t kMaxRigCameras = 64;
inline constexpr size_t kMaxRigFileBytes = 1 << 20;

// A workshop calibration's mapping of the ground into one camera (vilivo/frontend/ground_homography.h):
// an undistorted pinhole camera K_u with the axes of C, and the homography H from its pixels
// (u, v, 1) to ground points (x_B, y_B, 1), up to scale. Kept beside the extrinsics fitted to it,
// for a surround view made as the calibration tool makes it (GroundMapping::kHomography).
struct GroundHomography {
  Eigen::Matrix3d K_u = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d H_ground_from_undistorted = Eigen::Matrix3d::Identity();
};

struct RigCamera {
  std::string name;
  std::shared_ptr<const CameraModel> model;
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();
  // Where the camera sees the vehicle's own body (bumper, doors, mirror housing): a polygon in
  // image pixels (x right, y down), empty when it sees none. Pixels inside are not ground: the
  // surround view takes no colour from them, so neither the segmenter nor the features see the
  // body. `vilivo calib mask` makes one from the vehicle's box.
  std::vector<Eigen::Vector2d> body_mask_px;
  // The ground homography of a calibration made on the floor, when the rig came from one. Maps
  // ground points to bearings, so an image scale leaves it as it is.
  std::optional<GroundHomography> ground_homography;

  // True when px lies inside body_mask_px.
  bool inBodyMask(const Eigen::Vector2d& px) const;
  // The camera for images scaled by s (CameraModel::scaled), its body mask with it.
  RigCamera scaled(double s) const;
};

struct Rig {
  std::string name;
  VehicleParams vehicle;
  std::vector<RigCamera> cameras;

  // The camera of that name, or nullptr.
  const RigCamera* find(const std::string& camera_name) const;
  // The same rig with every image scaled by s (e.g. 0.5 for the 640x400 variant).
  Rig scaled(double s) const;
};

// Parses rig YAML. `where` names the source in errors. Throws InputError naming the file, the
// line, the camera and the field for a missing field, an unknown key, a NaN, a quaternion that is
// not unit, a lens mapping that is not monotonic over the declared field of view, an unknown
// model, impossible vehicle dimensions or two cameras with one name.
Rig parseRig(const std::string& yaml_text, const std::string& where);
Rig loadRig(const std::string& path);
// A calibration file's text, refused (InputError) beyond kMaxRigFileBytes before it is read.
std::string readRigFile(const std::string& path);

std::string formatRig(const Rig& rig);
void saveRig(const std::string& path, const Rig& rig);  // atomic

}  // namespace vilivo
