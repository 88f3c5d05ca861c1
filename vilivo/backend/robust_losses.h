// The robust losses of equations (1) and (4): w1 * Cauchy for features, w2 * Cauchy for scan
// points. One object of each kind serves every residual block of a problem, which is built with
// loss_function_ownership = DO_NOT_TAKE_OWNERSHIP (problemOptions()), instead of two loss objects
// allocated for every residual: the same numbers, less set-up.
#pragma once

#include <ceres/ceres.h>

#include "vilivo/backend/pose_solver.h"

namespace vilivo {

class RobustLosses final {
 public:
  explicit RobustLosses(const PoseSolverParams& params)
      : feature_(new ceres::CauchyLoss(params.cauchy_feature), params.w_feature, ceres::TAKE_OWNERSHIP),
        scan_(new ceres::CauchyLoss(params.cauchy_scan), params.w_scan, ceres::TAKE_OWNERSHIP) {}
  RobustLosses(const RobustLosses&) = delete;
  RobustLosses& operator=(const RobustLosses&) = delete;

  ceres::LossFunction* feature() { return &feature_; }
  ceres::LossFunction* scan() { return &scan_; }

  // Options for a problem whose losses come from here (they must outlive it).
  static ceres::Problem::Options problemOptions() {
    ceres::Problem::Options o;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

 private:
  ceres::ScaledLoss feature_, scan_;
};

}  // namespace vilivo
