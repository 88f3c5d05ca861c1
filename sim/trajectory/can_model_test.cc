// Tests of the CAN and gyro model: exact without noise, seeded and reproducible, and drifting as
// its scale error and biases say.
#include "sim/trajectory/can_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vilivo::sim {
namespace {

AckermannTrajectory loop() {
  VehicleParams v;
  v.wheelbase = 2.85;
  v.track = 1.6;
  v.length = 4.8;
  v.width = 1.85;
  v.rear_overhang = 1.05;
  v.max_steering_angle_deg = 35;
  auto drive = [](double l, double s) {
    Manoeuvre m;
    m.length = l;
    m.steering = s;
    m.field = "m";
    return m;
  };
  MotionLimits lim;
  lim.lateral_accel = 0.5;
  return AckermannTrajectory(SE2(), {drive(20, 0), drive(15, 0.35), drive(20, 0), drive(15, 0.35), drive(10, 0)}, v, lim,
                             {1.0, 0.0}, "test");
}

TEST(CanModel, NoiseFreeMessagesAreTheTrueStateAndDeadReckoningFollowsIt) {
  const AckermannTrajectory t = loop();
  const auto can = simulateCan(t, CanNoise{}, 30.0, 1);
  ASSERT_EQ(can.size(), static_cast<size_t>(std::floor(t.duration() * 30)) + 1);
  for (size_t k = 0; k < can.size(); k += 97) {
    const VehicleState st = t.state(can[k].timestamp);
    EXPECT_DOUBLE_EQ(can[k].wheel_speed, st.speed);
    EXPECT_DOUBLE_EQ(can[k].steering_angle, st.steering);
    EXPECT_DOUBLE_EQ(can[k].yaw_rate, st.yaw_rate);
  }
  const auto dr = integrateCan(can, SE2());
  const SE2 end = t.state(t.duration()).pose;
  EXPECT_LT((dr.back().translation() - end.translation()).norm(), 0.05);
}

TEST(CanModel, SeededDeterministicAndDrifting) {
  const AckermannTrajectory t = loop();
  CanNoise noise;
  noise.wheel_speed.scale_error = 0.03;
  noise.wheel_speed.stddev = 0.02;
  noise.wheel_speed.resolution = 0.01;
  noise.steering.bias = 0.01;
  noise.steering.stddev = 0.002;
  noise.gyro.bias = 0.005;
  noise.gyro.stddev = 0.002;
  const auto a = simulateCan(t, noise, 30.0, 7), b = simulateCan(t, noise, 30.0, 7), c = simulateCan(t, noise, 30.0, 8);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].wheel_speed, b[k].wheel_speed);
    EXPECT_EQ(a[k].yaw_rate, b[k].yaw_rate);
  }
  int differ = 0;
  for (size_t k = 0; k < a.size(); ++k) differ += a[k].wheel_speed != c[k].wheel_speed;
  EXPECT_GT(differ, static_cast<int>(a.size() / 2));
  // Quantised wheel speed.
  for (const auto& s : a) EXPECT_NEAR(s.wheel_speed / 0.01, std::round(s.wheel_speed / 0.01), 1e-6);
  // Distance reads 3 % long; heading drifts by the gyro bias times the duration.
  double dist = 0.0, heading = 0.0;
  for (size_t k = 1; k < a.size(); ++k) {
    const double dt = a[k].timestamp - a[k - 1].timestamp;
    dist += 0.5 * (a[k].wheel_speed + a[k - 1].wheel_speed) * dt;
    heading += 0.5 * (a[k].yaw_rate + a[k - 1].yaw_rate) * dt;
  }
  EXPECT_NEAR(dist / t.length(), 1.03, 0.003);
  const double true_heading = t.state(t.duration()).pose.theta() + 2 * M_PI * 0;  // two half turns: theta wraps
  (void)true_heading;
  double true_turn = 0.0;
  for (size_t k = 1; k < a.size(); ++k) true_turn += 0.5 * (t.state(a[k].timestamp).yaw_rate + t.state(a[k - 1].timestamp).yaw_rate) * (a[k].timestamp - a[k - 1].timestamp);
  EXPECT_NEAR(heading - true_turn, 0.005 * t.duration(), 0.01);
  const auto dr = integrateCan(a, SE2());
  EXPECT_GT((dr.back().translation() - t.state(t.duration()).pose.translation()).norm(), 0.5) << "the odometry drifts";
}

}  // namespace
}  // namespace vilivo::sim
