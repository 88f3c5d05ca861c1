# The paper's Fig. 8 hard case "few features, many scan points": a bare uniform epoxy floor in a
# corridor between a wall and a row of parked cars.
name: fig8-feature-poor
scene: ../fig8-feature-poor.glb
seed: 106
rig: ../rigs/default-640x400.yaml
rates: {camera_hz: 25, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 2.5, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}   # the shipped network's errors (docs/segmenters.md); harsh: the stress preset
output: {rgb_format: png, png_compression: 1, depth: false}
limits: {max_steering_rate_deg_s: 30, accel: 0.3, decel: 0.4, lateral_accel: 0.5}
speed: {max: 0.9}
start: {x: -26.0, y: 0.0, yaw_deg: 0}
path:
  - straight: 15.0
  - arc: {radius: 20.0, angle_deg: 5}
  - arc: {radius: -20.0, angle_deg: 5}
  - straight: 15.0
