// Rigid motions of the plane, SE(2), on Eigen.
//
// The vehicle moves on the ground plane z = 0, so its pose and every relative motion of the
// odometry is an SE(2) element (x, y, theta). exp/log use the twist (v_x, v_y, omega) over unit
// time, which makes exp exact for driving an arc: a bicycle that covers the distance s at the
// curvature kappa moves by SE2::exp({s, 0, kappa * s}).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace vilivo {

// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

class SE2 final {
 public:
  SE2() = default;
  SE2(double x, double y, double theta) : t_(x, y), theta_(wrapAngle(theta)) {}
  SE2(const Eigen::Vector2d& t, double theta) : t_(t), theta_(wrapAngle(theta)) {}

  double x() const { return t_.x(); }
  double y() const { return t_.y(); }
  double theta() const { return theta_; }
  const Eigen::Vector2d& translation() const { return t_; }
  Eigen::Matrix2d rotation() const { return Eigen::Rotation2Dd(theta_).toRotationMatrix(); }

  SE2 operator*(const SE2& o) const { return SE2(t_ + rotation() * o.t_, theta_ + o.theta_); }
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const { return rotation() * p + t_; }
  SE2 inverse() const {
    const Eigen::Matrix2d Rt = rotation().transpose();
    return SE2(-(Rt * t_), -theta_);
  }

  // exp of the twist xi = (v_x, v_y, omega): the motion after unit time at constant twist.
  static SE2 exp(const Eigen::Vector3d& xi) {
    const double w = xi.z();
    double a, b;  // V = [[a, -b], [b, a]]
    if (std::abs(w) < 1e-9) {
      a = 1.0 - w * w / 6.0;
      b = w / 2.0;
    } else {
      a = std::sin(w) / w;
      b = (1.0 - std::cos(w)) / w;
    }
    const Eigen::Vector2d t(a * xi.x() - b * xi.y(), b * xi.x() + a * xi.y());
    return SE2(t, w);
  }

  // The twist whose exp is this motion (theta in (-pi, pi]).
  Eigen::Vector3d log() const {
    const double w = theta_;
    double a, b;
    if (std::abs(w) < 1e-9) {
      a = 1.0 - w * w / 6.0;
      b = w / 2.0;
    } else {
      a = std::sin(w) / w;
      b = (1.0 - std::cos(w)) / w;
    }
    const double det = a * a + b * b;
    // V^-1 = [[a, b], [-b, a]] / det
    return Eigen::Vector3d((a * t_.x() + b * t_.y()) / det, (-b * t_.x() + a * t_.y()) / det, w);
  }

  // The planar part of a 3D pose: its x, y and its yaw (rotation about z).
  static SE2 fromIsometry(const Eigen::Isometry3d& T) {
    const Eigen::Matrix3d& R = T.linear();
    return SE2(T.translation().x(), T.translation().y(), std::atan2(R(1, 0), R(0, 0)));
  }

  // The 3D pose on the ground plane z = 0.
  Eigen::Isometry3d toIsometry() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(theta_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() << t_.x(), t_.y(), 0.0;
    return T;
  }

 private:
  Eigen::Vector2d t_ = Eigen::Vector2d::Zero();
  double theta_ = 0.0;
};

}  // namespace vilivo
