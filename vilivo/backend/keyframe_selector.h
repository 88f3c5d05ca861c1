// The keyframe rule of the paper: a new keyframe once the vehicle has moved 1.5 m, turned 0.6 rad
// or 3 s have passed since the current one. Where features or scan points are too few to trust
// the visual estimate, the distance is taken from the odometry.
#pragma once

#include "vilivo/core/se2.h"

namespace vilivo {

struct KeyframeParams {
  double max_translation = 1.5;  // m
  double max_rotation = 0.6;     // rad
  double max_time = 3.0;         // s
  // A frame whose measurement is incomplete (a camera dead: docs/odometry.md#robustness) is made a
  // keyframe only beyond these multiples of the limits, so that a complete frame soon after takes
  // the place.
  double incomplete_slack = 1.5;
};

class KeyframeSelector final {
 public:
  explicit KeyframeSelector(const KeyframeParams& params = {}) : params_(params) {}

  // T_kf_cur: the current frame in the keyframe (visual estimate); T_kf_cur_odometry: the same
  // from the odometry; measurements_ok: enough features or scan points for the visual estimate.
  // complete: the frame's measurement has every camera (false: its keyframe limits are
  // incomplete_slack times larger).
  bool needNewKeyframe(const SE2& T_kf_cur, const SE2& T_kf_cur_odometry, double dt,
                       bool measurements_ok, bool complete = true) const {
    const SE2& T = measurements_ok ? T_kf_cur : T_kf_cur_odometry;
    const double k = complete ? 1.0 : params_.incomplete_slack;
    return T.translation().norm() > k * params_.max_translation ||
           std::abs(T.theta()) > k * params_.max_rotation || dt > k * params_.max_time;
  }

  const KeyframeParams& params() const { return params_; }

 private:
  KeyframeParams params_;
};

}  // namespace vilivo
