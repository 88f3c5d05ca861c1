// Local bundle adjustment, the paper's equation (4): when a keyframe is closed, the poses of all
// frames since it and the keyframe's feature points are optimised together,
//
//   argmin_{T_k in T, p_i in P}  sum_{i,k} w1 rho(|phi(p_ik, T_k)|^2) + sum_{j,k} w2 rho(|psi(q_jk, T_k)|^2)
//
// The scan points only give residuals (their positions are not variables: the paper notes that
// their quality falls as the vehicle moves). The keyframe's own pose is fixed (the identity).
#pragma once

#include <vector>

#include "vilivo/backend/pose_solver.h"
#include "vilivo/backend/residuals.h"
#include "vilivo/core/se2.h"

namespace vilivo {

struct BaObservation {
  int point = -1;           // index into LocalBaProblem::points
  Eigen::Vector2d p_frame;  // where the frame sees it, in its B
};

struct BaFrame {
  SE2 T_kf_frame;  // variable, initialised with the tracking estimate
  std::vector<BaObservation> features;
  std::vector<ScanLineMatch> scan;  // against the keyframe's scan
  // The weight of each scan residual; negative: the solver's w_scan (the paper's w2).
  double scan_weight = -1.0;
  // A prior on the frame's pose (the odometry since the keyframe, as in its own solve), if any.
  bool has_prior = false;
  PosePrior prior;
};

struct LocalBaProblem {
  std::vector<Eigen::Vector2d> points;  // the keyframe's feature points in its B (variables)
  std::vector<BaFrame> frames;
};

struct LocalBaSummary {
  bool usable = false;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int residuals = 0;
};

// Optimises `problem` in place: the frames' poses and the keyframe's points.
LocalBaSummary solveLocalBundleAdjustment(LocalBaProblem* problem, const PoseSolverParams& params);

}  // namespace vilivo
