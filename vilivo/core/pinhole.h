// The pinhole camera, u = fx x / z + cx, v = fy y / z + cy, for z > 0 and a field of view below
// 180 degrees.
#pragma once

#include "vilivo/core/camera_model.h"

namespace vilivo {

class Pinhole final : public CameraModel {
 public:
  struct Intrinsics {
    double fx, fy, cx, cy;
  };

  Pinhole(int width, int height, double fov_deg, const Intrinsics& k)
      : CameraModel(width, height, fov_deg), k_(k) {}

  std::string modelName() const override { return "pinhole"; }
  CameraParams params() const override;
  std::unique_ptr<CameraModel> scaled(double s) const override;
  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
               Jacobian23* J_p = nullptr) const override;
  const Intrinsics& intrinsics() const { return k_; }

 protected:
  bool unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const override;

 private:
  Intrinsics k_;
};

}  // namespace vilivo
