// The relative pose of the current frame to the keyframe, the paper's equation (1):
//
//   argmin_T  sum_i w1 rho(|phi(p_i, T)|^2) + sum_j w2 rho(|psi(q_j, T)|^2)
//
// over the RANSAC-filtered feature matches and scan correspondences, with Ceres.
//
// rho is the Cauchy loss rho(s) = c^2 log(1 + s / c^2): it grows like s for residuals well below
// c and only logarithmically beyond, so that a wrong match that slipped through RANSAC pulls the
// solution with a force that fades instead of growing with its distance. c sets where that
// happens: a few centimetres for features (one or two bird's-eye pixels), more for the noisier
// scan points.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "vilivo/backend/residuals.h"
#include "vilivo/core/se2.h"

namespace vilivo {

struct PoseSolverParams {
  double w_feature = 1.0;  // w1
  double w_scan = 0.1;     // w2
  double cauchy_feature = 0.05;  // m
  double cauchy_scan = 0.10;     // m
  int max_iterations = 25;
};

struct PoseSolveSummary {
  bool converged = false;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;
};

// A Gaussian prior on the pose: the residual sqrt_information * (x - T) in the solver's parameters
// (tx, ty, theta), squared without a robust loss, in the same units as the weighted residuals.
struct PosePrior {
  SE2 T;
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Zero();
};

// T_kf_cur in: the starting point (the prediction); out: the solution. Returns false (and leaves
// T_kf_cur) when there is nothing to solve or Ceres fails. A prior joins the measurements; alone
// it is not something to solve.
bool solveRelativePose(const std::vector<FeatureMatch>& features,
                       const std::vector<ScanLineMatch>& scan, const PoseSolverParams& params,
                       SE2* T_kf_cur, PoseSolveSummary* summary = nullptr,
                       const PosePrior* prior = nullptr);

}  // namespace vilivo
