# The paper's Indoor-park (Table I: 69.90 m, mean 0.52 m/s, max 1.15 m/s): along aisle A of the
# garage, north through the east cross aisle into aisle B, past the free bay, a stop, then
# reversing into it.
name: indoor-park
scene: ../indoor-garage.glb
seed: 103
rig: ../rigs/default-640x400.yaml
rates: {camera_hz: 25, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 2.5, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}   # the shipped network's errors (docs/segmenters.md); harsh: the stress preset
output: {rgb_format: png, png_compression: 1, depth: false}
limits: {max_steering_rate_deg_s: 30, accel: 0.4, decel: 0.5, lateral_accel: 0.5}
speed: {max: 1.15, mean: 0.52}
start: {x: -10.088, y: 0.0, yaw_deg: 0}
path:
  - straight: 29.588
  - arc: {radius: 5.0, angle_deg: 90}
  - straight: 6.5
  - arc: {radius: 5.0, angle_deg: 90}
  - straight: 8.25
  - stop: auto
  - reverse: {radius: 5.0, angle_deg: 90, max_speed: 0.5}
  - reverse: {length: 2.0, max_speed: 0.3}
