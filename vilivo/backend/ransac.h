// RANSAC for a rigid motion of the plane from point pairs: two pairs fix a motion, the one with
// the most pairs within the threshold wins, and a least-squares fit on its inliers refines it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vilivo/core/se2.h"

namespace vilivo {

struct RansacParams {
  double inlier_threshold = 0.08;  // m: |a - T b| below this is an inlier
  int max_iterations = 300;
  double confidence = 0.999;  // stop once this sure that an all-inlier sample was drawn
  uint64_t seed = 0;          // with the frame index, keys the samples (CounterRng)
};

struct RansacResult {
  bool valid = false;
  SE2 T_a_b;                 // a ~ T_a_b * b
  std::vector<int> inliers;  // indices into the pairs, increasing
};

// Least-squares rigid motion T with a_i ~ T b_i over the given indices (all when empty).
bool fitRigid2d(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                const std::vector<int>& indices, SE2* T);

RansacResult ransacRigid2d(const std::vector<Eigen::Vector2d>& a,
                           const std::vector<Eigen::Vector2d>& b, const RansacParams& params,
                           uint64_t frame);

}  // namespace vilivo
