// Helpers for 3D rigid motions, SE(3), on Eigen::Isometry3d.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace vilivo {

// T from a rotation quaternion (any norm > 0; normalised here) and a translation.
inline Eigen::Isometry3d makeIsometry(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

// The angle of a rotation, in [0, pi], computed robustly near 0 and pi.
inline double rotationAngle(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return std::abs(aa.angle());
}

// The rotation of R about the world z axis, taken as the heading of its x axis.
inline double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

// Rotation R_B_C of a camera whose optical axis (camera z) points at yaw_rad about B's z axis and
// pitch_down_rad below the horizontal, with image x to the right of the heading and image y down
// (the OpenCV camera convention). roll_rad turns the camera about its own optical axis.
inline Eigen::Matrix3d lookDirection(double yaw_rad, double pitch_down_rad, double roll_rad = 0.0) {
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const double cp = std::cos(pitch_down_rad), sp = std::sin(pitch_down_rad);
  const Eigen::Vector3d z(cp * cy, cp * sy, -sp);
  const Eigen::Vector3d x(sy, -cy, 0.0);
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

inline bool allFinite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

}  // namespace vilivo
