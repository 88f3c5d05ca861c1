#include "sim/trajectory/can_model.h"

#include <cmath>

#include "vilivo/core/counter_rng.h"

namespace vilivo::sim {

std::vector<CanSample> simulateCan(const AckermannTrajectory& trajectory, const CanNoise& noise,
                                   double rate_hz, uint64_t seed, const Perturbations* perturbations) {
  std::vector<CanSample> out;
  const auto n = static_cast<uint64_t>(std::floor(trajectory.duration() * rate_hz + 1e-9));
  out.reserve(n + 1);
  for (uint64_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    const VehicleState st = trajectory.state(t);
    CounterRng can(seed, RandomStream::kCanOdometry, k);
    CounterRng gyro(seed, RandomStream::kGyro, k);
    CanSample s;
    s.timestamp = perturbations ? perturbations->canStamp(t, k) : t;
    const double slip = perturbations ? perturbations->wheelSpeedFactor(t) : 1.0;
    double v = st.speed * slip * (1.0 + noise.wheel_speed.scale_error) + noise.wheel_speed.stddev * can.normal();
    if (noise.wheel_speed.resolution > 0.0)
      v = std::round(v / noise.wheel_speed.resolution) * noise.wheel_speed.resolution;
    s.wheel_speed = v;
    s.steering_angle = st.steering + noise.steering.bias + noise.steering.stddev * can.normal();
    s.yaw_rate = st.yaw_rate + noise.gyro.bias + noise.gyro.stddev * gyro.normal();
    out.push_back(s);
  }
  return out;
}

std::vector<SE2> integrateCan(const std::vector<CanSample>& samples, const SE2& start) {
  std::vector<SE2> poses;
  poses.reserve(samples.size());
  SE2 pose = start;
  for (size_t k = 0; k < samples.size(); ++k) {
    if (k > 0) {
      const double dt = samples[k].timestamp - samples[k - 1].timestamp;
      const double v = 0.5 * (samples[k].wheel_speed + samples[k - 1].wheel_speed);
      const double w = 0.5 * (samples[k].yaw_rate + samples[k - 1].yaw_rate);
      pose = pose * SE2::exp({v * dt, 0.0, w * dt});
    }
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace vilivo::sim
