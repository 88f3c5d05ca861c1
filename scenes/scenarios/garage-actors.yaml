# Moving actors in the garage (issue 25): a car pulls out of a bay ahead of the ego vehicle and
# drives off in front of it, one pedestrian crosses the aisle, another walks the aisle's north edge
# towards the car. The ego drives aisle A east at the speeds of the demo.
name: garage-actors
scene: ../indoor-garage.glb
seed: 31
rig: ../rigs/default-640x400.yaml
rates: {camera_hz: 25, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 2.5, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}
limits: {max_steering_rate_deg_s: 30, accel: 0.3, decel: 0.4}
speed: {max: 0.9}
waypoints:
  points: [[-14, -1.9], [20, -1.9]]
actors:
  - name: leaving-car
    kind: vehicle
    start_time_s: 6
    start: {x: -1.25, y: 7.0, yaw_deg: -90}
    speed: {max: 1.0}
    limits: {accel: 0.4, decel: 0.5}
    path:
      - straight: 2.3
      - arc: {radius: 4.5, angle_deg: 90}
      - straight: 18
  - name: crossing
    kind: pedestrian
    start_time_s: 4
    points: [[8, 3.3], [8, -3.4]]
    walking_speed: 1.2
  - name: walker
    kind: pedestrian
    points: [[18, 2.9], [-14, 2.9]]
    walking_speed: 1.1
