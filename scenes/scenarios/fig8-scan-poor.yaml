# The paper's Fig. 8 hard case "few scan points, rich texture": an open plaza of paving stones,
# nothing within 7.6 m of the path for most of it.
name: fig8-scan-poor
scene: ../fig8-scan-poor.glb
seed: 105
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
speed: {max: 1.0, mean: 0.7}
waypoints:
  turn_radius: 10.0
  points: [[-25, 0], [-5, 0], [5, 3], [25, 3]]
