#include "vilivo/backend/motion_prediction.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vilivo {
namespace {

std::vector<CanSample> constant(double v, double steer, double yaw_rate, double t0, double t1) {
  std::vector<CanSample> c;
  for (double t = t0; t <= t1 + 1e-9; t += 1.0 / 30.0) c.push_back({t, v, steer, yaw_rate});
  return c;
}

// A constant speed and steering drive a circle of radius wheelbase / tan(steer).
TEST(MotionPredictionTest, ConstantSteeringDrivesTheAckermannCircle) {
  const double L = 2.85, steer = 0.2, v = 1.5;
  const MotionPrediction m(constant(v, steer, 0.0, 0.0, 10.0), L);
  const double R = L / std::tan(steer);
  for (double t : {0.5, 2.0, 7.3}) {
    const SE2 T = m.relative(0.0, t);
    const double phi = v * t / R;
    EXPECT_NEAR(T.x(), R * std::sin(phi), 1e-9);
    EXPECT_NEAR(T.y(), R * (1.0 - std::cos(phi)), 1e-9);
    EXPECT_NEAR(T.theta(), wrapAngle(phi), 1e-9);
  }
  // Relative motions compose.
  const SE2 a = m.relative(1.0, 3.0) * m.relative(3.0, 4.5), b = m.relative(1.0, 4.5);
  EXPECT_NEAR((a.translation() - b.translation()).norm(), 0.0, 1e-9);
  // Backwards in time is the inverse.
  const SE2 back = m.relative(4.0, 2.0) * m.relative(2.0, 4.0);
  EXPECT_NEAR(back.translation().norm(), 0.0, 1e-9);
}

TEST(MotionPredictionTest, ReversingAndGyro) {
  const MotionPrediction m(constant(-0.8, 0.0, 0.1, 0.0, 5.0), 2.85, /*use_gyro=*/true);
  const SE2 T = m.relative(0.0, 2.0);
  EXPECT_NEAR(T.theta(), 0.2, 1e-9);
  EXPECT_LT(T.x(), -1.5);  // backwards
}

}  // namespace
}  // namespace vilivo
