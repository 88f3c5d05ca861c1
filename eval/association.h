// Association of an estimated trajectory with its ground truth by timestamp, as
// rpg_trajectory_evaluation's associate_timestamps.associate: every pair whose timestamps differ
// by less than `max_difference` (after adding `offset` to the ground-truth stamps) is a candidate;
// candidates are taken closest first (ties: lower estimate index, then lower ground-truth index),
// each pose at most once; the result is sorted by estimate index.
#pragma once

#include <cstddef>
#include <vector>

#include "vilivo/core/tum.h"

namespace vilivo::eval {

struct Match {
  std::size_t est = 0;  // index into the estimate
  std::size_t gt = 0;   // index into the ground truth
};

inline constexpr double kDefaultMaxTimeDifference = 0.02;  // seconds, rpg's default

// Both trajectories must have non-decreasing timestamps (parseTum guarantees it).
// Runs in O((n + m) log(n + m) + k log k) for k candidate pairs.
std::vector<Match> associate(const Trajectory& est, const Trajectory& gt,
                             double max_difference = kDefaultMaxTimeDifference,
                             double offset = 0.0);

}  // namespace vilivo::eval
