// The vehicle's own odometry: CAN messages (wheel speed, steering angle) and a yaw-rate gyro,
// sampled from the true trajectory with seeded noise, a scale error and biases, so that dead
// reckoning on them drifts.
//
//   wheel_speed  = round_to(resolution, v (1 + scale_error) + N(0, stddev))
//   steering     = delta + bias + N(0, stddev)
//   yaw_rate     = omega + bias + N(0, stddev)
//
// Draws come from CounterRng keyed by (seed, kCanOdometry or kGyro, message index): a message is
// the same whatever else is drawn and whatever the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/perturbation/perturbations.h"
#include "sim/trajectory/ackermann_path.h"
#include "vilivo/dataset/dataset_reader.h"

namespace vilivo::sim {

struct WheelSpeedNoise {
  double scale_error = 0.0;  // relative, e.g. 0.02: the wheel speeds read 2 % high
  double stddev = 0.0;       // m/s
  double resolution = 0.0;   // m/s quantum of the message (0: none)
};
struct SteeringNoise {
  double bias = 0.0;    // rad
  double stddev = 0.0;  // rad
};
struct GyroNoise {
  double bias = 0.0;    // rad/s
  double stddev = 0.0;  // rad/s
};
struct CanNoise {
  WheelSpeedNoise wheel_speed;
  SteeringNoise steering;
  GyroNoise gyro;
};

// One message every 1 / rate_hz seconds from t = 0 to the end of the trajectory. With
// `perturbations`, the wheels read (1 + slip) fast on its slip stretches (before the noise and the
// quantum, as the wheel sensor counts them) and each message is stamped as its CAN timing says.
std::vector<CanSample> simulateCan(const AckermannTrajectory& trajectory, const CanNoise& noise,
                                   double rate_hz, uint64_t seed, const Perturbations* perturbations = nullptr);

// Dead reckoning on the messages (wheel speed and gyro yaw rate, midpoint arcs): the drifting
// "vehicle odometry" that the visual odometry must beat. Poses at the message times.
std::vector<SE2> integrateCan(const std::vector<CanSample>& samples, const SE2& start);

}  // namespace vilivo::sim
