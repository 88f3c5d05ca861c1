m_per_px: 0.01
size_px:
- 1200
- 1600
car_px:
  left: 500
  right: 700
  top: 550
  bottom: 1050
cameras: {}
vehicle:
  wheelbase: 2.7
  track: 1.55
  length: 4.65
  width: 1.85
  rear_overhang: 0.75
  max_steering_angle_deg: 35
