// The Ceres cost of a PosePrior (pose_solver.h): sqrt_information * (x - T) on (tx, ty, theta),
// linear in x but for the angle's wrap.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>

#include "vilivo/backend/pose_solver.h"

namespace vilivo {

class PosePriorCost final : public ceres::SizedCostFunction<3, 3> {
 public:
  explicit PosePriorCost(const PosePrior& prior) : prior_(prior) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const Eigen::Vector3d d(x[0][0] - prior_.T.x(), x[0][1] - prior_.T.y(),
                            wrapAngle(x[0][2] - prior_.T.theta()));
    Eigen::Map<Eigen::Vector3d> residual(r);
    residual = prior_.sqrt_information * d;
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jacobian(J[0]);
      jacobian = prior_.sqrt_information;
    }
    return true;
  }

 private:
  PosePrior prior_;
};

}  // namespace vilivo
