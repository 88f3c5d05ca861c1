# Moving actors in the lot (issue 25): through traffic on aisle A, three cars driving west past the
# ego vehicle, which drives east on the aisle's south side, and a pedestrian crossing ahead.
name: lot-traffic
scene: ../outdoor-lot.glb
seed: 41
rig: ../rigs/default-640x400.yaml
rates: {camera_hz: 25, can_hz: 30}
noise:
  wheel_speed: {scale_error: 0.015, stddev: 0.01, resolution: 0.003}
  steering: {bias_deg: 0.3, stddev_deg: 0.1}
  gyro: {bias_deg_s: 0.15, stddev_deg_s: 0.05}
camera: {exposure: 1.6, vignetting: 0.35, full_well: 6000, read_noise: 0.004, noise: true}
segmentation_noise: {preset: fitted}
limits: {max_steering_rate_deg_s: 30, accel: 0.3, decel: 0.4}
speed: {max: 1.2}
waypoints:
  points: [[-25, -1.6], [20, -1.6]]
actors:
  - name: car-1
    kind: vehicle
    start: {x: 33, y: 1.75, yaw_deg: 180}
    speed: {max: 2.0}
    path: [{straight: 64}]
  - name: car-2                    # from the east cross aisle's north end, turning right into A
    kind: vehicle
    start_time_s: 10
    start: {x: 34.5, y: 20, yaw_deg: -90}
    speed: {max: 2.5}
    path: [{straight: 13.25}, {arc: {radius: -5, angle_deg: 90}}, {straight: 58}]
  - name: car-3                    # from its south end, turning left into A
    kind: vehicle
    start_time_s: 22
    start: {x: 34.5, y: -20, yaw_deg: 90}
    speed: {max: 1.8}
    path: [{straight: 16.75}, {arc: {radius: 5, angle_deg: 90}}, {straight: 58}]
  - name: crossing
    kind: pedestrian
    start_time_s: 8
    points: [[2, 3.4], [2, -3.4]]
    walking_speed: 1.3
