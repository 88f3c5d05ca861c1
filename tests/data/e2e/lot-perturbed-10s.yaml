# lot-10s.yaml with every perturbation at once (tests/perturbation_test.cc's determinism check,
# and a seed of the scenario fuzzer): about 10 s in the outdoor lot, a short straight into a left
# turn, cameras at 10 Hz.
name: e2e-lot-perturbed
scene: ../../../scenes/outdoor-lot.glb
seed: 22
rig: ../../../scenes/rigs/default-640x400.yaml
rates: {camera_hz: 10, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 1.6, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}
output: {rgb_format: png, png_compression: 1, depth: false}
limits: {max_steering_rate_deg_s: 30, accel: 0.5, decel: 0.5}
speed: {max: 1.2, mean: 0.9}
waypoints:
  turn_radius: 6.0
  points: [[27, 0], [34.5, 0], [34.5, 7]]
perturbations:
  seed: 77
  camera_mount:
    left: {pitch_deg: 1, x: 0.02, drift_deg_min: {yaw: 5}}
    front: {yaw_deg: -0.5}
  dropouts: {rate: 0.2, burst_frames: 2}
  exposure_steps: {period_s: 0.5, stops: 1}
  sun_glare: {strength: 1.0, radius_deg: 10}
  can: {time_offset_s: -0.02, jitter_s: 0.001}
  wheel_slip: [{from_s: 2, to_s: 4, slip: 0.1}]
