// Absolute Trajectory Error after alignment (rpg's compute_absolute_error): per matched pose,
// the position error |p_gt - p_est_aligned| in metres and the rotation error, the angle of
// R_est_aligned R_gt^T, in degrees.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "eval/alignment.h"

namespace vilivo::eval {

struct AbsoluteErrorSamples {
  std::vector<double> trans_m, rot_deg;
};

// gt[k] and est[k] are matched; `alignment` maps the estimate into the ground truth's world.
AbsoluteErrorSamples absoluteError(const std::vector<Eigen::Isometry3d>& gt,
                                   const std::vector<Eigen::Isometry3d>& est,
                                   const Alignment& alignment);

}  // namespace vilivo::eval
