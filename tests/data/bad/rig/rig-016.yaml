name: default-640x400
vehicle:
  wheelbase: 2.85
  track: 1.6
  length: 4.8
  width: 1.85
  rear_overhang: 1.05
  max_steering_angle_deg: 35.0
cameras: four
