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

// T_kf_cur in: the starting point (the prediction); out: the solution. Returns false (and leaves
// T_kf_cur) when there is nothing to solve or Ceres fails.
bool solveRelativePose(const std::vector<FeatureMatch>& features,
                       const std::vector<ScanLineMatch>& scan, const PoseSolverParams& params,
                       SE2* T_kf_cur, PoseSolveSummary* summary = nullptr);

}  // namespace vilivo
