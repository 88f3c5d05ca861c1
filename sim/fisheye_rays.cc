#include "sim/fisheye_rays.h"

#include <cmath>

namespace vilivo::sim {

CameraRays::CameraRays(const CameraModel& camera)
    : width_(camera.width()), height_(camera.height()) {
  const size_t n = static_cast<size_t>(width_) * height_;
  valid_.assign(n, 0);
  bearing_.assign(n, Eigen::Vector3f::Zero());
  d_dx_.assign(n, Eigen::Vector3f::Zero());
  d_dy_.assign(n, Eigen::Vector3f::Zero());
  theta_.assign(n, 0.0f);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      Eigen::Vector3d b;
      CameraModel::Jacobian32 J;
      if (!camera.unproject(Eigen::Vector2d(x, y), &b, &J)) continue;
      const size_t i = index(x, y);
      valid_[i] = 1;
      ++valid_count_;
      bearing_[i] = b.cast<float>();
      d_dx_[i] = J.col(0).cast<float>();
      d_dy_[i] = J.col(1).cast<float>();
      theta_[i] = static_cast<float>(std::atan2(std::hypot(b.x(), b.y()), b.z()));
    }
  }
}

}  // namespace vilivo::sim
