// Relative Error (Zhang and Scaramuzza, IROS 2018; rpg_trajectory_evaluation's
// compute_relative_error with its 'initial_pose' method): sub-trajectories of a length L measured
// along the ground-truth path, and the error of the estimated motion over each.
//
// Every matched pose i starts a segment. Its end j >= i is the pose whose distance along the
// (matched) ground-truth path from i is closest to L, if that difference is below 0.2 L. The
// error is E = (G_i^-1 G_j)^-1 (P_i^-1 P_j), with the estimate's relative translation scaled by
// the sim3 scale. Translation error |t_E| in metres and in percent of L, rotation error the angle
// of R_E in degrees and in degrees per metre of L; yaw and gravity (roll-pitch) errors from the
// z-y-x Euler angles of E expressed in the world frame of the aligned estimate.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "eval/statistics.h"

namespace vilivo::eval {

inline constexpr double kMaxLengthDifferenceFraction = 0.2;  // rpg's default: 0.2 L

// Cumulative distance along the positions of `poses`, starting at 0.
std::vector<double> distancesAlongPath(const std::vector<Eigen::Isometry3d>& poses);

// `value` truncated (towards zero, not rounded) to `decimals` decimals, as rpg's truncate().
double truncateDecimals(double value, int decimals);

// rpg's default segment lengths: percent/100 * path_length, each truncated to 2 decimals.
std::vector<double> lengthsFromPercents(double path_length, const std::vector<double>& percents);

// For every start index i, the end index chosen as described above, or -1 when no pose is within
// max_difference of distances[i] + length (ties go to the lower index, as rpg's scan does).
// `distances` must be non-decreasing. O(n log n).
std::vector<long> segmentEnds(const std::vector<double>& distances, double length,
                              double max_difference);

struct RelativeErrorSamples {
  double length = 0.0;                    // the nominal length L, metres
  double max_difference = 0.0;            // the accepted |along-path length - L|, metres
  std::vector<std::size_t> start, end;    // indices into the matched poses
  std::vector<double> trans_m, trans_perc, rot_deg, rot_deg_per_m, yaw_deg, gravity_deg;

  std::size_t size() const { return start.size(); }
};

// The relative errors of matched poses gt[k] / est[k] (unaligned estimate; `R_align` is the
// rotation of the alignment, used only to express E in the ground truth's world for yaw and
// gravity, and `scale` the sim3 scale, 1 otherwise). `distances` = distancesAlongPath(gt).
// Following rpg, a length with fewer than two segments yields no samples.
RelativeErrorSamples relativeError(const std::vector<Eigen::Isometry3d>& gt,
                                   const std::vector<Eigen::Isometry3d>& est,
                                   const std::vector<double>& distances, double length,
                                   double scale, const Eigen::Matrix3d& R_align);

}  // namespace vilivo::eval
