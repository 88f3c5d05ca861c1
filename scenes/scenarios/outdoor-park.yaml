# The paper's Outdoor-park (Table I: 37.12 m, mean 0.30 m/s, max 0.71 m/s): along aisle A of the
# outdoor lot, past the free bay, a stop, then reversing into it (a 90 degree reverse arc of 5 m
# radius and 2.2 m straight back). docs/scenario-format.md.
name: outdoor-park
scene: ../outdoor-lot.glb
seed: 101
rig: ../rigs/default-640x400.yaml
rates: {camera_hz: 25, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 1.6, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}   # the shipped network's errors (docs/segmenters.md); harsh: the stress preset
output: {rgb_format: png, png_compression: 1, depth: false}
limits: {max_steering_rate_deg_s: 30, accel: 0.3, decel: 0.4, lateral_accel: 0.5}
speed: {max: 0.71, mean: 0.30}
start: {x: -25.816, y: 0.0, yaw_deg: 0}
path:
  - straight: 27.066
  - stop: auto
  - reverse: {radius: 5.0, angle_deg: 90, max_speed: 0.4}
  - reverse: {length: 2.2, max_speed: 0.3}
