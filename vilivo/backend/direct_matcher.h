// The direct feature matcher of the paper: the current frame's ground features are moved into the
// keyframe by the predicted relative pose (the Ackermann prediction), and only keyframe features
// within `radius` of where a feature lands are candidates; the smallest Hamming distance between
// ORB descriptors wins, if clearly better than the runner-up (ratio); of several current features
// that choose one keyframe feature, only the nearest in Hamming distance keeps it.
#pragma once

#include <vector>

#include "vilivo/core/se2.h"
#include "vilivo/frontend/ground_features.h"

namespace vilivo {

struct DirectMatcherParams {
  double radius = 0.1;   // m, around the predicted position
  int max_hamming = 64;  // of 256 bits
  double ratio = 0.9;    // best < ratio * second best (when there is a second)
  bool mutual = true;    // of current features choosing one keyframe feature, the nearest keeps it
};

struct FeatureCorrespondence {
  int kf = -1;   // index into the keyframe's features
  int cur = -1;  // index into the current frame's features
  int hamming = 0;
};

class DirectMatcher final {
 public:
  explicit DirectMatcher(const DirectMatcherParams& params = {}) : params_(params) {}

  std::vector<FeatureCorrespondence> match(const GroundFeatures& keyframe,
                                           const GroundFeatures& current,
                                           const SE2& T_kf_cur_predicted) const;

  const DirectMatcherParams& params() const { return params_; }

 private:
  DirectMatcherParams params_;
};

}  // namespace vilivo
