#include "vilivo/backend/motion_prediction.h"

#include <algorithm>
#include <cmath>

#include "vilivo/core/error.h"

namespace vilivo {

MotionPrediction::MotionPrediction(std::vector<CanSample> can, double wheelbase, bool use_gyro)
    : can_(std::move(can)), wheelbase_(wheelbase), use_gyro_(use_gyro) {
  VILIVO_CHECK(wheelbase > 0.0);
  for (size_t i = 1; i < can_.size(); ++i) VILIVO_CHECK(can_[i].timestamp >= can_[i - 1].timestamp);
  pose_.resize(can_.size());
  for (size_t i = 1; i < can_.size(); ++i)
    pose_[i] = pose_[i - 1] * integrate(i - 1, can_[i].timestamp - can_[i - 1].timestamp);
}

// The arc driven from sample i's time for dt seconds at its speed and curvature.
SE2 MotionPrediction::integrate(size_t i, double dt) const {
  const CanSample& c = can_[i];
  const double s = c.wheel_speed * dt;
  const double dtheta = use_gyro_ ? c.yaw_rate * dt : std::tan(c.steering_angle) / wheelbase_ * s;
  return SE2::exp({s, 0.0, dtheta});
}

SE2 MotionPrediction::poseAt(double t) const {
  if (can_.empty()) return SE2();
  if (t <= can_.front().timestamp) return integrate(0, t - can_.front().timestamp);
  const auto it = std::upper_bound(can_.begin(), can_.end(), t,
                                   [](double v, const CanSample& c) { return v < c.timestamp; });
  const size_t i = static_cast<size_t>(it - can_.begin()) - 1;
  return pose_[i] * integrate(i, t - can_[i].timestamp);
}

SE2 MotionPrediction::relative(double t0, double t1) const {
  return poseAt(t0).inverse() * poseAt(t1);
}

}  // namespace vilivo
