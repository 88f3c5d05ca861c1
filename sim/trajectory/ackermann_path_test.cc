// Tests of the exact bicycle trajectory: closed-form arcs, reversing, the steering-rate limit, the
// speed profile and its mean-speed solve, and the errors for infeasible input.
#include "sim/trajectory/ackermann_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vilivo/core/error.h"

namespace vilivo::sim {
namespace {

VehicleParams car() {
  VehicleParams v;
  v.wheelbase = 2.85;
  v.track = 1.6;
  v.length = 4.8;
  v.width = 1.85;
  v.rear_overhang = 1.05;
  v.max_steering_angle_deg = 35.0;
  return v;
}

Manoeuvre drive(double length, double steering = 0.0, int direction = +1) {
  Manoeuvre m;
  m.length = length;
  m.steering = steering;
  m.direction = direction;
  m.field = "m";
  return m;
}
Manoeuvre stop(double duration, bool automatic = false) {
  Manoeuvre m;
  m.kind = Manoeuvre::Kind::kStop;
  m.duration = duration;
  m.auto_duration = automatic;
  m.field = "stop";
  return m;
}

TEST(AckermannTrajectory, StraightStartsAndEndsAtRestAndReachesMaxSpeed) {
  MotionLimits lim;
  lim.lateral_accel = 1.0;
  const AckermannTrajectory t(SE2(1, 2, 0.5), {drive(20.0)}, car(), lim, {1.0, 0.0}, "test");
  EXPECT_NEAR(t.length(), 20.0, 1e-12);
  EXPECT_NEAR(t.maxSpeed(), 1.0, 1e-9);
  EXPECT_EQ(t.state(0).speed, 0.0);
  EXPECT_NEAR(t.state(t.duration()).speed, 0.0, 1e-12);
  const SE2 end = t.state(t.duration()).pose;
  EXPECT_NEAR(end.x(), 1 + 20 * std::cos(0.5), 1e-9);
  EXPECT_NEAR(end.y(), 2 + 20 * std::sin(0.5), 1e-9);
  EXPECT_NEAR(end.theta(), 0.5, 1e-12);
  // Trapezoid: accel 0.5 to 1 m/s takes 2 s and 1 m, the same to stop: 18 m cruise.
  EXPECT_NEAR(t.duration(), 2 + 18 + 2, 1e-3);
}

TEST(AckermannTrajectory, ArcIsExactCircleOfBicycleRadius) {
  const double delta = 0.3;
  const double R = car().wheelbase / std::tan(delta);
  MotionLimits lim;
  lim.lateral_accel = 5.0;
  const AckermannTrajectory t(SE2(0, 0, 0), {drive(R * M_PI / 2, delta)}, car(), lim, {0.8, 0.0}, "test");
  for (double time = 0; time <= t.duration(); time += 0.37) {
    const VehicleState s = t.state(time);
    EXPECT_NEAR((s.pose.translation() - Eigen::Vector2d(0, R)).norm(), R, 1e-9);
    EXPECT_NEAR(s.pose.theta(), s.distance / R, 1e-9);
    EXPECT_NEAR(s.yaw_rate, s.speed / R, 1e-9);
  }
  const SE2 end = t.state(t.duration()).pose;
  EXPECT_NEAR(end.x(), R, 1e-9);
  EXPECT_NEAR(end.y(), R, 1e-9);
  EXPECT_NEAR(end.theta(), M_PI / 2, 1e-9);
}

TEST(AckermannTrajectory, ReverseDrivesBackwardsWithNegativeSpeed) {
  MotionLimits lim;
  lim.lateral_accel = 1.0;
  const AckermannTrajectory t(SE2(), {drive(5.0), drive(3.0, 0.0, -1)}, car(), lim, {0.7, 0.0}, "test");
  EXPECT_NEAR(t.length(), 8.0, 1e-12);
  EXPECT_NEAR(t.state(t.duration()).pose.x(), 2.0, 1e-9);
  bool saw_negative = false;
  for (double time = 0; time < t.duration(); time += 0.1) saw_negative |= t.state(time).speed < -0.1;
  EXPECT_TRUE(saw_negative);
}

TEST(AckermannTrajectory, PosesAgreeWithSpeedAndYawRate) {
  MotionLimits lim;
  lim.lateral_accel = 0.5;
  const AckermannTrajectory t(SE2(), {drive(4.0), drive(10.0, 0.25), drive(6.0, -0.2), drive(5.0)}, car(), lim,
                              {1.0, 0.0}, "test");
  const double dt = 1e-4;
  for (double time = 0.5; time < t.duration() - 0.5; time += 0.29) {
    const VehicleState a = t.state(time - dt), b = t.state(time + dt), c = t.state(time);
    const SE2 rel = a.pose.inverse() * b.pose;
    EXPECT_NEAR(rel.x() / (2 * dt), c.speed, 2e-3) << time;
    EXPECT_NEAR(rel.y(), 0.0, 1e-7) << "no side slip at " << time;
    EXPECT_NEAR(rel.theta() / (2 * dt), c.yaw_rate, 2e-3) << time;
  }
}

TEST(AckermannTrajectory, SteeringRateStaysWithinTheLimit) {
  MotionLimits lim;
  lim.max_steering_rate = 0.4;
  lim.lateral_accel = 5.0;
  const AckermannTrajectory t(SE2(), {drive(5.0), drive(8.0, 0.5), drive(8.0, -0.5)}, car(), lim, {1.0, 0.0}, "test");
  const double window = 0.2;
  double worst = 0.0;
  for (double time = 0; time + window <= t.duration(); time += 0.05)
    worst = std::max(worst, std::abs(t.state(time + window).steering - t.state(time).steering) / window);
  EXPECT_LE(worst, 0.4 * 1.1);
  EXPECT_GT(worst, 0.2);  // it does turn the wheels
  // A transition longer than the manoeuvre is refused.
  EXPECT_THROW(AckermannTrajectory(SE2(), {drive(5.0), drive(0.5, 0.5)}, car(), lim, {1.0, 0.0}, "test"), InputError);
  // ... unless the car stops and steers at standstill.
  const AckermannTrajectory s(SE2(), {drive(5.0), stop(0.0), drive(0.5, 0.5)}, car(), lim, {1.0, 0.0}, "test");
  EXPECT_NEAR(s.length(), 5.5, 1e-12);
}

TEST(AckermannTrajectory, TransitionsKeepTheHeadingChangeAndLength) {
  MotionLimits lim;
  lim.lateral_accel = 0.5;
  const double delta = 0.4, R = car().wheelbase / std::tan(delta);
  const AckermannTrajectory t(SE2(), {drive(6.0), drive(R * M_PI / 2, delta), drive(6.0)}, car(), lim, {1.0, 0.0}, "test");
  const SE2 end = t.state(t.duration()).pose;
  EXPECT_NEAR(t.length(), 12.0 + R * M_PI / 2, 1e-9);
  EXPECT_NEAR(end.theta(), M_PI / 2, 1e-9);
  // The clothoids move the corner inwards by only millimetres.
  EXPECT_NEAR(end.x(), 6.0 + R, 0.02);
  EXPECT_NEAR(end.y(), R + 6.0, 0.02);
}

TEST(AckermannTrajectory, MeanSpeedFromAutoStopsOrLateralAcceleration) {
  MotionLimits lim;
  lim.lateral_accel = 1.0;
  const AckermannTrajectory a(SE2(), {drive(15.0), stop(0, true), drive(5.0, 0.0, -1)}, car(), lim, {0.7, 0.3}, "test");
  EXPECT_NEAR(a.meanSpeed(), 0.3, 1e-9);
  EXPECT_NEAR(a.maxSpeed(), 0.7, 1e-9);
  MotionLimits solve;
  const AckermannTrajectory b(SE2(), {drive(20.0), drive(30.0, 0.3), drive(20.0), drive(30.0, -0.3), drive(20.0)}, car(), solve,
                              {1.0, 0.7}, "test");
  EXPECT_NEAR(b.meanSpeed(), 0.7, 1e-6);
  EXPECT_NEAR(b.maxSpeed(), 1.0, 1e-9);
  EXPECT_GT(b.lateralAccel(), 0.0);
}

TEST(AckermannTrajectory, InfeasibleProfilesAreErrors) {
  MotionLimits lim;
  lim.lateral_accel = 1.0;
  try {
    AckermannTrajectory(SE2(), {drive(10.0), stop(0, true), drive(5.0)}, car(), lim, {0.7, 0.69}, "f.yaml:3");
    FAIL() << "mean speed above what the accel limits allow";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "speed.mean");
    EXPECT_EQ(e.file(), "f.yaml:3");
  }
  try {
    AckermannTrajectory(SE2(), {drive(0.5)}, car(), lim, {2.0, 0.0}, "f.yaml");
    FAIL() << "2 m/s cannot be reached in 0.5 m";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "speed.max");
  }
  try {
    AckermannTrajectory(SE2(), {drive(5.0, 0.8)}, car(), lim, {1.0, 0.0}, "f.yaml");
    FAIL() << "steering beyond 35 degrees";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "m.steering");
  }
}

TEST(AckermannTrajectory, SamplesAlongPathAreOrderedAndSpaced) {
  MotionLimits lim;
  lim.lateral_accel = 1.0;
  const AckermannTrajectory t(SE2(), {drive(6.0), stop(2.0), drive(4.0, 0.3, -1)}, car(), lim, {0.8, 0.0}, "test");
  const auto s = t.samplesAlongPath(0.05);
  ASSERT_GT(s.size(), 190u);
  for (size_t i = 1; i < s.size(); ++i) {
    EXPECT_GE(s[i].t, s[i - 1].t);
    EXPECT_LE(s[i].distance - s[i - 1].distance, 0.05 + 1e-9);
    const VehicleState at = t.state(s[i].t);
    EXPECT_NEAR((at.pose.translation() - s[i].pose.translation()).norm(), 0.0, 1e-6);
  }
  EXPECT_EQ(t.manoeuvreAt(t.duration() - 0.01), "m");
}

}  // namespace
}  // namespace vilivo::sim
