// Calibration from ground homographies: the form many production surround-view systems are
// calibrated in (a pattern on the floor), and from which the extrinsics T_B_C are recovered.
//
// Per camera: the fisheye lens (a camera model, as in a rig file), an "undistorted" virtual
// pinhole camera K_u with the axes of the camera frame C (x right, y down, z optical axis), and
// the homography H mapping an undistorted pixel (u, v, 1) to the ground point (x_B, y_B, 1) in
// metres in B, up to scale. For the ground plane z_B = 0:
//
//   (u, v, 1)^T ~ K_u [r1 r2 t] (x_B, y_B, 1)^T,   R_C_B = [r1 r2 r3], t = t_C_B,
//
// so H ~ (K_u [r1 r2 t])^-1, and M = K_u^-1 H^-1 = lambda [r1 r2 t]: lambda = the norm of the
// first two columns (which must be orthogonal and of equal norm, or H does not come from a plane
// seen by that K_u), the sign chosen so that the camera centre is above the ground, r3 = r1 x r2,
// R projected on SO(3) by SVD. docs/frontend.md has the file format.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "vilivo/core/rig.h"

namespace vilivo {

struct GroundHomographyCamera {
  std::string name;
  std::shared_ptr<const CameraModel> model;                 // the fisheye lens
  Eigen::Matrix3d K_u = Eigen::Matrix3d::Identity();        // the undistorted pinhole camera
  Eigen::Matrix3d H_ground_from_undistorted = Eigen::Matrix3d::Identity();
};

struct GroundHomographyCalibration {
  std::string name;
  VehicleParams vehicle;
  std::vector<GroundHomographyCamera> cameras;
};

// H of a camera at T_B_C seen through K_u, normalised so that H(2, 2) = 1 when it is not 0.
Eigen::Matrix3d groundHomography(const Eigen::Matrix3d& K_u, const Eigen::Isometry3d& T_B_C);

// T_B_C from H. Throws InputError(where, "cameras[<camera>].H_ground_from_undistorted", ...) when
// H is not finite or singular, when it does not map the ground (columns of K_u^-1 H^-1 not
// orthogonal and of equal norm within 1 %), or when the camera would be below the ground or more
// than 10 m above it.
Eigen::Isometry3d extrinsicsFromGroundHomography(const Eigen::Matrix3d& K_u, const Eigen::Matrix3d& H,
                                                 const std::string& where,
                                                 const std::string& camera);

// The rig of a calibration: the lenses, and T_B_C from each homography. Throws InputError for a
// bad homography and for a calibration without front, rear, left and right.
Rig rigFromGroundHomographies(const GroundHomographyCalibration& calib, const std::string& where);

// The file format (YAML, docs/frontend.md). parse throws InputError naming the file, line,
// camera and field for missing or unknown keys, non-finite numbers, unknown models.
GroundHomographyCalibration parseGroundHomographyCalibration(const std::string& yaml_text,
                                                             const std::string& where);
std::string formatGroundHomographyCalibration(const GroundHomographyCalibration& calib);

// A calibration file of either form: a rig file (cameras with T_B_C) or a ground-homography
// file (cameras with H_ground_from_undistorted). Either way it must have the four cameras.
Rig loadSurroundCalibration(const std::string& path);

}  // namespace vilivo
