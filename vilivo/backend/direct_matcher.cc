#include "vilivo/backend/direct_matcher.h"

#include <opencv2/core.hpp>

#include <climits>
#include <cmath>
#include <unordered_map>

namespace vilivo {

namespace {

int64_t cellKey(int x, int y) {
  return static_cast<int64_t>((static_cast<uint64_t>(static_cast<uint32_t>(x)) << 32) | static_cast<uint32_t>(y));
}

}  // namespace

std::vector<FeatureCorrespondence> DirectMatcher::match(const GroundFeatures& keyframe,
                                                        const GroundFeatures& current,
                                                        const SE2& T_kf_cur) const {
  std::vector<FeatureCorrespondence> out;
  if (keyframe.features.empty() || current.features.empty()) return out;
  const double r = params_.radius, r2 = r * r;
  // Keyframe features on a grid of radius-sized cells.
  std::unordered_map<int64_t, std::vector<int>> grid;
  for (size_t i = 0; i < keyframe.features.size(); ++i) {
    const Eigen::Vector2d& p = keyframe.features[i].p_B;
    grid[cellKey(static_cast<int>(std::floor(p.x() / r)), static_cast<int>(std::floor(p.y() / r)))]
        .push_back(static_cast<int>(i));
  }
  const auto hamming = [&](int kf, int cur) {
    return cv::norm(keyframe.descriptors.row(kf), current.descriptors.row(cur), cv::NORM_HAMMING);
  };
  // For each current feature, its best and second-best keyframe candidates.
  std::vector<FeatureCorrespondence> best_for_cur;
  std::unordered_map<int, std::pair<int, int>> best_for_kf;  // kf -> (distance, cur)
  for (size_t c = 0; c < current.features.size(); ++c) {
    const Eigen::Vector2d p = T_kf_cur * current.features[c].p_B;
    const int cx = static_cast<int>(std::floor(p.x() / r)), cy = static_cast<int>(std::floor(p.y() / r));
    int best = INT_MAX, second = INT_MAX, best_kf = -1;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const auto it = grid.find(cellKey(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (int k : it->second) {
          if ((keyframe.features[k].p_B - p).squaredNorm() > r2) continue;
          const int d = static_cast<int>(hamming(k, static_cast<int>(c)));
          if (d < best || (d == best && k < best_kf)) {
            second = best;
            best = d;
            best_kf = k;
          } else if (d < second) {
            second = d;
          }
        }
      }
    if (best_kf < 0 || best > params_.max_hamming) continue;
    if (second != INT_MAX && best >= params_.ratio * second) continue;
    best_for_cur.push_back({best_kf, static_cast<int>(c), best});
    auto [pos, inserted] = best_for_kf.emplace(best_kf, std::make_pair(best, static_cast<int>(c)));
    if (!inserted && (best < pos->second.first ||
                      (best == pos->second.first && static_cast<int>(c) < pos->second.second)))
      pos->second = {best, static_cast<int>(c)};
  }
  for (const FeatureCorrespondence& m : best_for_cur) {
    if (params_.mutual && best_for_kf.at(m.kf).second != m.cur) continue;
    out.push_back(m);
  }
  return out;
}

}  // namespace vilivo
