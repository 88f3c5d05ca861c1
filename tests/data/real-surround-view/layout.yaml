# The bird's-eye layout of the surround-view tool that calibrated ../shared/data/real-surround-view
# (its README gives these numbers from the tool's settings): 1 cm a pixel, a 1200 x 1600 px view,
# the car rectangle, and how each camera's projected image is placed (docs/real-data.md).
m_per_px: 0.01
size_px: [1200, 1600]
car_px: {left: 500, right: 700, top: 550, bottom: 1050}
cameras:
  front: {projected_size_px: [1200, 550], placement: as_is, offset_px: [0, 0]}
  rear: {projected_size_px: [1200, 550], placement: rotate_180, offset_px: [0, 1050]}
  left: {projected_size_px: [1600, 500], placement: transpose_flip_rows, offset_px: [0, 0]}
  right: {projected_size_px: [1600, 500], placement: transpose_flip_columns, offset_px: [700, 0]}
# The car's dimensions are not in the README: a mid-size sedan as seen in the images, its
# footprint centred in the car rectangle (2 x 5 m, the tool's gaps to the cloth included).
vehicle:
  wheelbase: 2.7
  track: 1.55
  length: 4.65
  width: 1.85
  rear_overhang: 0.75
  max_steering_angle_deg: 35
