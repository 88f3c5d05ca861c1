// What one block of measurements (a frame's ground features, or its scan) says about the pose of
// the frame in its keyframe, and how sure it is: the pose that block alone gives, and a 3 x 3
// covariance of (tx, ty, theta), the parameters of every solve in the back end.
//
// The covariance is the Gauss-Newton one, sigma^2 (J^T J)^-1 at the block's solution, with the
// point noise sigma^2 estimated from the block's own residuals; times an inflation factor for
// errors that are not independent from point to point. That factor matters for the scan: a
// segmentation error moves a whole stretch of the free-space contour at once (a boundary displaced
// over a metre, a phantom obstacle), so three hundred scan points carry the information of a few
// dozen, and their residual spread says little about how far the scan's pose is off. The factor
// is measured against the exact poses of rendered sequences (docs/odometry.md, "Fusion").
//
// Blocks are compared by the Mahalanobis distance of their difference (chi-square, 3 degrees of
// freedom); the tracker's consistency gate and odometry check use it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "vilivo/backend/residuals.h"
#include "vilivo/core/se2.h"

namespace vilivo {

struct BlockEstimate {
  bool valid = false;
  SE2 T_kf_frame;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  double point_sigma = 0.0;  // m, the residual spread of one point (per coordinate for features)
  int points = 0;
};

// The features' block: the least-squares rigid motion over the matches (closed form) and its
// covariance. Invalid with fewer than three matches. sigma_floor: the least point noise assumed
// (m), so that a few lucky residuals do not claim millimetre precision.
BlockEstimate featureBlock(const std::vector<FeatureMatch>& matches, double sigma_floor,
                           double inflation);

// The scan's block at the pose `T` (the scan matcher's solution): its point-to-line residuals'
// spread and covariance. Invalid with fewer than four lines or when the lines do not fix the pose.
BlockEstimate scanBlock(const std::vector<ScanLineMatch>& lines, const SE2& T, double sigma_floor,
                        double inflation);

// sum_i J_i^T J_i of the point-to-line residuals at T, J_i = d(n_i . (T p_i - q_i)) / d(tx, ty, theta).
Eigen::Matrix3d pointToLineNormalMatrix(const std::vector<ScanLineMatch>& lines, const SE2& T);

// The difference a - b in the solver's parameters (tx, ty, theta), the angle wrapped.
Eigen::Vector3d poseDifference(const SE2& a, const SE2& b);

// d^T cov^-1 d for d = a - b; +infinity when cov is singular.
double mahalanobis2(const SE2& a, const SE2& b, const Eigen::Matrix3d& cov);

}  // namespace vilivo
