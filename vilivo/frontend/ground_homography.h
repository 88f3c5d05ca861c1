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
// first two columns (orthogonal and of equal norm when H comes from a plane seen by that K_u), the
// sign chosen so that the camera centre is above the ground, r3 = r1 x r2, R projected on SO(3) by
// SVD. A real calibration's H is never that clean (norm ratios 0.96-1.015, cosines up to 0.03 on
// the workshop files of issue 22): the decomposition is only the start of a fit, the nearest rigid
// pose by least squares over the homography's ground points (fitExtrinsicsToGroundHomography),
// whose residual on the ground says how far H is from any camera pose. docs/frontend.md has the
// file format.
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
  // Where on the ground the homography was made for (a convex polygon in B, metres; empty: within
  // the fit's range of the camera). A surround-view tool's homography maps into one camera's band
  // of its layout; beyond it, H is an extrapolation that the extrinsics fit should not follow.
  std::vector<Eigen::Vector2d> ground_region_B;
};

struct GroundHomographyCalibration {
  std::string name;
  VehicleParams vehicle;
  std::vector<GroundHomographyCamera> cameras;
};

// H of a camera at T_B_C seen through K_u, normalised so that H(2, 2) = 1 when it is not 0.
Eigen::Matrix3d groundHomography(const Eigen::Matrix3d& K_u, const Eigen::Isometry3d& T_B_C);

// The columns of K_u^-1 H^-1 differ by more than this (norm ratio off 1, or cosine) and H is
// taken as no homography of the ground at all.
inline constexpr double kMaxHomographySkew = 0.2;

// T_B_C from H by decomposition. Throws InputError(where, "cameras[<camera>].H_ground_from_undistorted",
// ...) when H is not finite or singular, when it does not map the ground (columns of K_u^-1 H^-1
// off orthogonal or equal norm by more than kMaxHomographySkew), or when the camera would be below
// the ground or more than 10 m above it.
Eigen::Isometry3d extrinsicsFromGroundHomography(const Eigen::Matrix3d& K_u, const Eigen::Matrix3d& H,
                                                 const std::string& where,
                                                 const std::string& camera);

// The nearest rigid pose to a homography, and how near it is.
struct GroundPoseFit {
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();
  size_t points = 0;           // ground points the fit used
  double ground_rms_m = 0.0;   // the homography's ground point against where the pose's ray meets
  double ground_max_m = 0.0;   //   the ground, over the points
  double image_rms_px = 0.0;   // the same points' reprojection error in the undistorted image
  double norm_ratio = 1.0;     // of the first two columns of K_u^-1 H^-1 (1 and 0 when H is exact)
  double cosine = 0.0;
};
// A fit whose ground residual (RMS) exceeds this is reported as a warning.
inline constexpr double kGroundFitWarnM = 0.05;
// ... and one beyond this is meaningless: an InputError.
inline constexpr double kGroundFitMaxM = 1.0;

// T_B_C fitted to H: the decomposition, then the pose that best reprojects (least squares in the
// undistorted image, cv::solvePnP's Levenberg-Marquardt) the ground points H gives for a grid of
// undistorted pixels that the lens sees and that lie on the ground within max_range_m of the
// camera (and inside ground_region_B, a convex polygon, when it is given). Throws InputError as
// extrinsicsFromGroundHomography, for fewer than 20 such points, and
// for a ground residual beyond kGroundFitMaxM.
GroundPoseFit fitExtrinsicsToGroundHomography(const CameraModel& lens, const Eigen::Matrix3d& K_u,
                                              const Eigen::Matrix3d& H, const std::string& where,
                                              const std::string& camera, double max_range_m = 8.0,
                                              const std::vector<Eigen::Vector2d>& ground_region_B = {});

// The rig of a calibration: the lenses, and T_B_C fitted to each homography (each fit in `fits`
// when given, in camera order; a residual above kGroundFitWarnM is a warning, vilivo/core/warnings.h).
// Throws InputError for a bad homography and for a calibration without front, rear, left and right.
Rig rigFromGroundHomographies(const GroundHomographyCalibration& calib, const std::string& where,
                              std::vector<GroundPoseFit>* fits = nullptr);

// The file format (YAML, docs/frontend.md). parse throws InputError naming the file, line,
// camera and field for missing or unknown keys, non-finite numbers, unknown models.
GroundHomographyCalibration parseGroundHomographyCalibration(const std::string& yaml_text,
                                                             const std::string& where);
std::string formatGroundHomographyCalibration(const GroundHomographyCalibration& calib);

// A calibration file of either form: a rig file (cameras with T_B_C) or a ground-homography
// file (cameras with H_ground_from_undistorted, which must have the four surround cameras).
Rig loadCalibration(const std::string& path);
// The same, and either way it must have the four cameras.
Rig loadSurroundCalibration(const std::string& path);

}  // namespace vilivo
