// The primary rays of one camera, made once from its lens model.
//
// One ray per pixel through the pixel centre, along camera.unproject(pixel); pixels outside the
// lens's field of view have none. With each ray go its differentials, the change of the bearing
// per pixel step in x and y (the columns of unproject's Jacobian), from which the renderer finds
// each pixel's footprint on the surface it hits.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "vilivo/core/camera_model.h"

namespace vilivo::sim {

class CameraRays final {
 public:
  explicit CameraRays(const CameraModel& camera);

  int width() const { return width_; }
  int height() const { return height_; }
  size_t validCount() const { return valid_count_; }

  bool valid(int x, int y) const { return valid_[index(x, y)] != 0; }
  const Eigen::Vector3f& bearing(int x, int y) const { return bearing_[index(x, y)]; }
  const Eigen::Vector3f& dBearingDx(int x, int y) const { return d_dx_[index(x, y)]; }
  const Eigen::Vector3f& dBearingDy(int x, int y) const { return d_dy_[index(x, y)]; }
  // The angle of the ray off the optical axis, radians (for vignetting).
  float theta(int x, int y) const { return theta_[index(x, y)]; }

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }

  int width_, height_;
  size_t valid_count_ = 0;
  std::vector<uint8_t> valid_;
  std::vector<Eigen::Vector3f> bearing_, d_dx_, d_dy_;
  std::vector<float> theta_;
};

}  // namespace vilivo::sim
