# A route through the outdoor lot that no test or tuning has seen (issue 21's "scenarios the tests
# never tuned on"): west along the middle aisle, north up the west cross aisle, back east along the
# north aisle, clockwise where outdoor-navi turns left; its own seed.
name: holdout-lot
scene: ../outdoor-lot.glb
seed: 901
rig: ../rigs/default-640x400.yaml
rates: {camera_hz: 25, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 1.6, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}   # the shipped network's errors (docs/segmenters.md); harsh: the stress preset
output: {rgb_format: png, png_compression: 1, depth: false}
limits: {max_steering_rate_deg_s: 30, accel: 0.3, decel: 0.4}
speed: {max: 0.97, mean: 0.68}
waypoints:
  turn_radius: 6.0
  points: [[0, 0], [-34.5, 0], [-34.5, 19], [-15, 19]]
