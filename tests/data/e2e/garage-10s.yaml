# End-to-end test sequence (tests/e2e_test.cc): about 10 s in the indoor garage, a short straight into a
# left turn, cameras at 10 Hz (rendered at 320x200 by the test) to keep CI short.
name: e2e-garage
scene: ../../../scenes/indoor-garage.glb
seed: 21
rig: ../../../scenes/rigs/default-640x400.yaml
rates: {camera_hz: 10, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 2.5, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}
output: {rgb_format: png, png_compression: 1, depth: false}
limits: {max_steering_rate_deg_s: 30, accel: 0.5, decel: 0.5}
speed: {max: 1.2, mean: 0.9}
waypoints:
  turn_radius: 5.0
  points: [[17, 0], [24.5, 0], [24.5, 5]]
