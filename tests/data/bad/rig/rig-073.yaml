name: default-640x400
vehicle:
  wheelbase: 2.85
  track: 1.6
  length: 4.8
  width: 1.85
  rear_overhang: 1.05
  max_steering_angle_deg: 35.0
cameras:
- name: front
  model: radial_poly
  resolution:
  - 640
  - 400
  fov_deg: 190.0
  intrinsics:
    k1: 169.8745
    k2: -15.994
    k3: 24.1375
    k4: -3.6005
    cx_offset: 1.971
    cy_offset: -1.5465
    aspect_ratio: 1.0
  T_B_C:
    quaternion_xyzw:
    - -0.589646319519
    - 0.589646319519
    - -0.390278385102
    - 0.390278385102
    translation:
    - 3.75
    - 0.0
    - 0.66
  ground_homography:
    undistorted:
      fx: 320.0
      fy: 320.0
      cx: 320.0
      cy: 200.0
    H_ground_from_undistorted:
    - - -0.002
      - 0.0003
      - 1.9
    - - 0.0001
      - 0.0046
      - -2.2
    - - 0.0
      - 0.0012
      - 1.0
    scale: 2
- name: rear
  model: radial_poly
  resolution:
  - 640
  - 400
  fov_deg: 190.0
  intrinsics:
    k1: 169.8745
    k2: -15.994
    k3: 24.1375
    k4: -3.6005
    cx_offset: 1.971
    cy_offset: -1.5465
    aspect_ratio: 1.0
  T_B_C:
    quaternion_xyzw:
    - -0.612372435696
    - -0.612372435696
    - 0.353553390593
    - 0.353553390593
    translation:
    - -1.0
    - 0.0
    - 0.95
- name: left
  model: radial_poly
  resolution:
  - 640
  - 400
  fov_deg: 190.0
  intrinsics:
    k1: 169.8745
    k2: -15.994
    k3: 24.1375
    k4: -3.6005
    cx_offset: 1.971
    cy_offset: -1.5465
    aspect_ratio: 1.0
  T_B_C:
    quaternion_xyzw:
    - -0.965925826289
    - 0.0
    - -0.0
    - 0.258819045103
    translation:
    - 2.0
    - 0.95
    - 1.05
- name: right
  model: radial_poly
  resolution:
  - 640
  - 400
  fov_deg: 190.0
  intrinsics:
    k1: 169.8745
    k2: -15.994
    k3: 24.1375
    k4: -3.6005
    cx_offset: 1.971
    cy_offset: -1.5465
    aspect_ratio: 1.0
  T_B_C:
    quaternion_xyzw:
    - -0.0
    - 0.965925826289
    - -0.258819045103
    - 0.0
    translation:
    - 2.0
    - -0.95
    - 1.05
