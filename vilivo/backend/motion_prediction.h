// The motion prediction: the vehicle's relative motion between two instants from CAN wheel speed
// and steering angle through the Ackermann (bicycle) model, curvature = tan(steer) / wheelbase,
// each CAN interval an exact arc. This is also "the odometry" that the odometry check compares
// with and falls back to.
#pragma once

#include <vector>

#include "vilivo/core/se2.h"
#include "vilivo/core/can_sample.h"

namespace vilivo {

class MotionPrediction final {
 public:
  // `can` sorted by time. use_gyro: take the heading rate from the gyro instead of the steering.
  MotionPrediction(std::vector<CanSample> can, double wheelbase, bool use_gyro = false);

  // T_B(t0)_B(t1): the pose at t1 in the frame of the pose at t0 (t1 may be before t0). Each CAN
  // sample holds until the next (zero-order hold); before the first and after the last the
  // nearest sample holds.
  SE2 relative(double t0, double t1) const;
  // The pose at t in the frame of the first CAN sample.
  SE2 poseAt(double t) const;

  bool empty() const { return can_.empty(); }
  double wheelbase() const { return wheelbase_; }

 private:
  SE2 integrate(size_t i, double dt) const;

  std::vector<CanSample> can_;
  std::vector<SE2> pose_;  // at each sample's time
  double wheelbase_;
  bool use_gyro_;
};

}  // namespace vilivo
