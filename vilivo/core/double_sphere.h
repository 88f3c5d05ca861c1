// Double Sphere camera model (Usenko, Demmel and Cremers, 3DV 2018): a point is projected onto
// two unit spheres whose centres are xi apart, then onto a pinhole shifted by alpha / (1 - alpha):
//
//   d1 = |p|,  d2 = |(x, y, xi d1 + z)|,  s = alpha d2 + (1 - alpha) (xi d1 + z),
//   u = fx x / s + cx,   v = fy y / s + cy,
//
// defined for z > -w2 d1 (see the paper); Kalibr calls it `ds`. It has a closed-form inverse.
#pragma once

#include "vilivo/core/camera_model.h"

namespace vilivo {

class DoubleSphere final : public CameraModel {
 public:
  struct Intrinsics {
    double fx, fy, cx, cy, xi, alpha;
  };

  DoubleSphere(int width, int height, double fov_deg, const Intrinsics& k)
      : CameraModel(width, height, fov_deg), k_(k) {}

  std::string modelName() const override { return "double_sphere"; }
  CameraParams params() const override;
  std::unique_ptr<CameraModel> scaled(double s) const override;
  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
               Jacobian23* J_p = nullptr) const override;
  const Intrinsics& intrinsics() const { return k_; }

 protected:
  bool unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const override;

 private:
  // Points with z > -w2 |p| project (the paper's w2).
  double projectionDomainW2() const;

  Intrinsics k_;
};

}  // namespace vilivo
