// One CAN message of the vehicle (30 Hz): measured, noisy and biased, as a real car sends it.
#pragma once

namespace vilivo {

struct CanSample {
  double timestamp = 0.0;
  double wheel_speed = 0.0;     // m/s at the rear axle centre, negative when reversing
  double steering_angle = 0.0;  // rad, the bicycle model's front-wheel angle, positive left
  double yaw_rate = 0.0;        // rad/s, the gyro
};

}  // namespace vilivo
