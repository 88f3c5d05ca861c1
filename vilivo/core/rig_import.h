// Importers of other tools' calibration files into RigCamera, and the Kalibr camchain writer.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vilivo/core/rig.h"

namespace vilivo {

// A WoodScape per-camera calibration JSON (`extrinsic` quaternion x y z w + translation, camera to
// vehicle, the vehicle frame at the rear axle on the ground as B; `intrinsic` radial_poly). The
// names FV, RV, MVL, MVR become front, rear, left, right. WoodScape's lenses see 190 degrees.
RigCamera importWoodScapeCamera(const std::string& path, double fov_deg = 190.0);

// A Kalibr camchain YAML: camera_model pinhole with distortion_model equidistant (Kannala-Brandt)
// or none (pinhole), or camera_model ds (Double Sphere) with none. Extrinsics from T_cam_imu when
// present, composed with T_B_I (the IMU in B); otherwise from the T_cn_cnm1 chain, with cam0 at
// T_B_I. Cameras are named by their key (cam0, cam1, ...) unless `names` gives one per camera.
std::vector<RigCamera> importKalibrCamchain(const std::string& path,
                                            const Eigen::Isometry3d& T_B_I,
                                            double fov_deg = 190.0,
                                            const std::vector<std::string>& names = {});

// The rig's cameras as a Kalibr camchain (T_cam_imu relative to the IMU at T_B_I). Throws
// InputError for a radial_poly camera, which Kalibr has no model for.
std::string formatKalibrCamchain(const Rig& rig, const Eigen::Isometry3d& T_B_I);

}  // namespace vilivo
