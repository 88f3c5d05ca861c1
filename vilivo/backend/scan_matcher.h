// PL-ICP scan matching (Censi, "An ICP variant using a point-to-line metric", ICRA 2008), the
// matcher the paper uses through CSM, with CSM's default parameters.
//
// Each point of the sensor scan, moved by the current estimate, is matched to the segment between
// the two nearest consecutive points of the reference scan; the estimate then minimises the sum
// of squared point-to-line distances, which has a closed-form solution (a constrained quadratic in
// (t, cos theta, sin theta), solved with one Lagrange multiplier). Point-to-line converges in
// far fewer iterations than point-to-point ICP on the piecewise-linear contours of a scan.
//
// Outliers: the worst (1 - outliers_maxPerc) of the correspondences are dropped, and so are those
// farther than outliers_adaptive_mult times the outliers_adaptive_order quantile of the distances;
// of two sensor points matched to one reference point only the nearer is kept ("doubles").
// Restart: when the converged mean squared error is above restart_threshold_mean_error, the
// matcher starts again from the estimate nudged by +-restart_dt and +-restart_dtheta and keeps the
// best answer.
//
// Beyond CSM: the result carries a covariance, sigma^2 (J^T J)^-1 of the point-to-line residuals at
// the solution with sigma^2 their mean square (points taken as independent: a segmented contour's
// errors are not, see block_estimate.h); a match whose correspondences do not fix the pose (a
// corridor: the information along it is nearly zero) is marked degenerate and invalid. The guess
// may join each solve as a Gaussian prior (guess_sigma), so that the match stays near it where the
// geometry is weak.
#pragma once

#include <vector>

#include "vilivo/backend/residuals.h"
#include "vilivo/core/se2.h"
#include "vilivo/frontend/laser_scan.h"

namespace vilivo {

struct ScanMatcherParams {
  int max_iterations = 1000;
  double epsilon_xy = 1e-4;     // m: converged when a step moves less than this...
  double epsilon_theta = 1e-4;  // rad: ...and turns less than this
  double max_correspondence_dist = 2.0;  // m
  double outliers_maxPerc = 0.95;
  double outliers_adaptive_order = 0.7;
  double outliers_adaptive_mult = 2.0;
  bool outliers_remove_doubles = true;
  bool restart = true;
  double restart_threshold_mean_error = 0.01;  // m^2, mean squared point-to-line distance
  double restart_dt = 0.01;                    // m
  double restart_dtheta = 1.5 * M_PI / 180.0;  // rad
  double max_angular_correction_deg = 90.0;    // a result farther from the guess is invalid
  double max_linear_correction = 2.0;          // m
  int min_correspondences = 10;                // fewer: the match is invalid
  // Degenerate: the smallest eigenvalue of the information (J^T J, with the rotation measured as
  // the arc it moves the points by at their RMS range) below this share of the largest.
  double min_information_ratio = 0.01;
  // The guess as a prior: standard deviations of x, y (m) and theta (rad); off when any is <= 0.
  // Weighed against the point-to-line residuals through their expected noise, point_sigma (m).
  Eigen::Vector3d guess_sigma = Eigen::Vector3d::Zero();
  double point_sigma = 0.05;
};

// Sensor point `sens` lies on the reference segment ref1 -> ref2 (consecutive valid rays).
struct ScanCorrespondence {
  int sens = -1;
  int ref1 = -1;
  int ref2 = -1;
  double distance = 0.0;  // point-to-line distance at the solution, m
};

struct ScanMatchResult {
  bool valid = false;
  SE2 T_ref_sens;  // the sensor scan's frame in the reference scan's frame
  int iterations = 0;
  int nvalid = 0;      // correspondences used at the solution
  double error = 0.0;  // sum of squared point-to-line distances, m^2
  // Of (x, y, theta) of T_ref_sens, points taken as independent (zero where there is no solution).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool degenerate = false;    // the correspondences do not fix the pose (then valid is false)
  double information_ratio = 0.0;  // smallest / largest eigenvalue of the scaled information
  std::vector<ScanCorrespondence> correspondences;
  // Each correspondence as the residual of the solves uses it: the sensor point on the reference
  // line through ref1 towards ref2, in the scans' own frames.
  std::vector<ScanLineMatch> lines;
};

class ScanMatcher final {
 public:
  explicit ScanMatcher(const ScanMatcherParams& params = {}) : params_(params) {}

  // Matches `sens` against `ref`, starting from `guess` (the sensor frame in the reference
  // frame, e.g. the odometry's prediction).
  ScanMatchResult match(const LaserScan& ref, const LaserScan& sens, const SE2& guess) const;

  const ScanMatcherParams& params() const { return params_; }

 private:
  ScanMatcherParams params_;
};

// A prior on the point-to-line solve: weight * (x - x0)^2 per coordinate, theta through
// |(cos, sin) - (cos theta0, sin theta0)|^2 (the same to second order).
struct PointToLinePrior {
  SE2 T;
  Eigen::Vector3d weight = Eigen::Vector3d::Zero();
};

// The closed-form point-to-line solve: the pose minimising sum_i (n_i . (T p_i - q_i))^2 (plus the
// prior's terms). Returns false when the correspondences do not fix the pose (fewer than three,
// or degenerate).
bool solvePointToLine(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q,
                      const std::vector<Eigen::Vector2d>& n, SE2* T,
                      const PointToLinePrior* prior = nullptr);

}  // namespace vilivo
