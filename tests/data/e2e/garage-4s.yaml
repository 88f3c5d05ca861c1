# The aarch64 job's determinism scene (scripts/test-aarch64.sh): garage-10s.yaml cut to its first
# straight, about 4 s, so that it renders and runs under qemu in a few minutes.
name: e2e-garage-4s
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
speed: {max: 1.2}
waypoints:
  turn_radius: 5.0
  points: [[17, 0], [20, 0]]
