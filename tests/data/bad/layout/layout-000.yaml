m_per_px: 0
size_px:
- 1200
- 1600
car_px:
  left: 500
  right: 700
  top: 550
  bottom: 1050
cameras:
  front:
    projected_size_px:
    - 1200
    - 550
    placement: as_is
    offset_px:
    - 0
    - 0
  rear:
    projected_size_px:
    - 1200
    - 550
    placement: rotate_180
    offset_px:
    - 0
    - 1050
  left:
    projected_size_px:
    - 1600
    - 500
    placement: transpose_flip_rows
    offset_px:
    - 0
    - 0
  right:
    projected_size_px:
    - 1600
    - 500
    placement: transpose_flip_columns
    offset_px:
    - 700
    - 0
vehicle:
  wheelbase: 2.7
  track: 1.55
  length: 4.65
  width: 1.85
  rear_overhang: 0.75
  max_steering_angle_deg: 35
