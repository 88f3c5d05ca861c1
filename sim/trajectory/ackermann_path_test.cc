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

// Reversing on an arc, against poses derived by hand (not from the trajectory's own sampling): a
// flipped sign of the reversing heading would pass the tests above that only compare the
// trajectory with itself. Forward 5 m from the origin, then, after the wheels turn to delta at
// standstill, backwards on the arc of curvature kappa = tan(delta) / wheelbase. Driving backwards
// with the wheels turned left, the rear axle centre runs the same circle (centre (5, 1 / kappa)) the
// other way: after u metres x = 5 - sin(u kappa) / kappa, y = (1 - cos(u kappa)) / kappa, and the
// heading falls: theta = -u kappa, yaw rate = speed * kappa with a negative speed. Each run is a
// trapezoid (accel = decel = 0.5 m/s^2 to 0.7 m/s), so u(t) is closed form too.
TEST(AckermannTrajectory, ReversingOnAnArcMatchesClosedFormPoses) {
  MotionLimits lim;
  lim.lateral_accel = 1.0;
  lim.max_steering_rate = 0.6;
  const double delta = 0.3, kappa = std::tan(delta) / car().wheelbase, arc = M_PI / 3 / kappa;
  const double v = 0.7, a = 0.5;
  const AckermannTrajectory t(SE2(), {drive(5.0), drive(arc, delta, -1)}, car(), lim, {v, 0.0}, "test");
  // A trapezoid run of length L: the distance driven tau seconds after its start.
  const auto trapezoid = [&](double L, double tau) {
    const double ta = v / a, da = 0.5 * v * ta, tc = (L - 2 * da) / v;
    if (tau <= ta) return 0.5 * a * tau * tau;
    if (tau <= ta + tc) return da + v * (tau - ta);
    const double r = std::max(0.0, 2 * ta + tc - tau);
    return L - 0.5 * a * r * r;
  };
  const double run1 = 2 * v / a + (5.0 - v * v / a) / v;
  const double dwell = delta / lim.max_steering_rate;  // the wheels turn at standstill
  const double run2 = 2 * v / a + (arc - v * v / a) / v;
  EXPECT_NEAR(t.duration(), run1 + dwell + run2, 2e-3);
  int checked = 0;
  for (double time = run1 + dwell + 0.05; time < run1 + dwell + run2 - 0.05; time += 0.173) {
    const VehicleState s = t.state(time);
    const double u = trapezoid(arc, time - run1 - dwell);
    EXPECT_NEAR(s.pose.x(), 5.0 - std::sin(u * kappa) / kappa, 2e-3) << time;
    EXPECT_NEAR(s.pose.y(), (1.0 - std::cos(u * kappa)) / kappa, 2e-3) << time;
    EXPECT_NEAR(s.pose.theta(), -u * kappa, 2e-4) << time;
    EXPECT_LT(s.speed, 0.0) << time;
    EXPECT_NEAR(s.steering, delta, 1e-12) << time;
    EXPECT_NEAR(s.yaw_rate, s.speed * kappa, 1e-9) << time;
    // The heading's change over a short interval has the yaw rate's sign and size.
    const double h = 0.01;
    EXPECT_NEAR((t.state(time + h).pose.theta() - t.state(time - h).pose.theta()) / (2 * h), s.yaw_rate, 1e-3)
        << time;
    ++checked;
  }
  EXPECT_GT(checked, 50);
  const SE2 end = t.state(t.duration()).pose;
  EXPECT_NEAR(end.theta(), -M_PI / 3, 1e-9);
  EXPECT_NEAR(end.x(), 5.0 - std::sin(M_PI / 3) / kappa, 1e-9);
  EXPECT_NEAR(end.y(), (1.0 - std::cos(M_PI / 3)) / kappa, 1e-9);
  // Reversing with the wheels turned right mirrors it: the heading rises.
  const AckermannTrajectory r(SE2(), {drive(arc, -delta, -1)}, car(), lim, {v, 0.0}, "test");
  EXPECT_NEAR(r.state(r.duration()).pose.theta(), M_PI / 3, 1e-9);
  EXPECT_NEAR(r.state(r.duration()).pose.y(), -(1.0 - std::cos(M_PI / 3)) / kappa, 1e-9);
  EXPECT_NEAR(r.state(r.duration()).pose.x(), -std::sin(M_PI / 3) / kappa, 1e-9);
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
