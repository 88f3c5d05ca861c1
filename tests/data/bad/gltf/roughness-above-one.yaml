name: roughness-above-one
seed: 22
rates:
  camera_hz: 10
  can_hz: 30
noise:
  wheel_speed:
    scale_error: 0.015
    stddev: 0.01
    resolution: 0.003
  steering:
    bias_deg: 0.3
    stddev_deg: 0.1
  gyro:
    bias_deg_s: 0.15
    stddev_deg_s: 0.05
camera:
  exposure: 1.6
  vignetting: 0.35
  full_well: 6000
  read_noise: 0.004
  noise: true
segmentation_noise:
  preset: fitted
output:
  rgb_format: png
  png_compression: 1
  depth: false
limits:
  max_steering_rate_deg_s: 30
  accel: 0.5
  decel: 0.5
speed:
  max: 1.0
rig: ../../../../scenes/rigs/default-640x400.yaml
start:
  x: 0
  y: 0
  yaw_deg: 0
path:
- straight: 3
scene: roughness-above-one.gltf
