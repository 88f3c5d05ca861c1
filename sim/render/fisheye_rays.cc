#include "sim/render/fisheye_rays.h"

#include <cmath>

namespace vilivo::sim {

CameraRays::CameraRays(const CameraModel& camera)
    : width_(camera.width()), height_(camera.height()), blocks_x_((width_ + 3) / 4) {
  blocks_.assign(static_cast<size_t>(blocks_x_) * ((height_ + 3) / 4), Block{});
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      Eigen::Vector3d b;
      CameraModel::Jacobian32 J;
      if (!camera.unproject(Eigen::Vector2d(x, y), &b, &J)) continue;
      Block& B = blocks_[static_cast<size_t>(y / 4) * blocks_x_ + x / 4];
      const int i = lane(x, y);
      B.valid[i] = true;
      ++valid_count_;
      for (int c = 0; c < 3; ++c) {
        B.bearing[c][i] = static_cast<float>(b[c]);
        B.d_dx[c][i] = static_cast<float>(J(c, 0));
        B.d_dy[c][i] = static_cast<float>(J(c, 1));
      }
      B.theta[i] = static_cast<float>(std::atan2(std::hypot(b.x(), b.y()), b.z()));
    }
  }
}

}  // namespace vilivo::sim
