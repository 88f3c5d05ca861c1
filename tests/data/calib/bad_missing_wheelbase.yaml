# ViLiVO rig file (docs/rig-format.md): default-640x400.
# Four 190 degree fisheye cameras placed as on a production surround-view car. The lens is
# WoodScape's real front camera (radial_poly, 1280x966 sensor), here on a 1280x800 crop scaled by 0.5.
# Optical axes (yaw, pitch below the horizon): front 0/23 deg (WoodScape's FV: 0.6/22.9),
# rear 180/30, left 90/60, right -90/60 deg. B: rear axle centre on the ground, x forward, y left.
name: default-640x400
vehicle:
  track: 1.6
  length: 4.8
  width: 1.85
  rear_overhang: 1.05
  max_steering_angle_deg: 35.0
cameras:
  - name: front
    model: radial_poly
    resolution: [640, 400]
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
      quaternion_xyzw: [-0.589646319519, 0.589646319519, -0.390278385102, 0.390278385102]
      translation: [3.750, 0.000, 0.660]
  - name: rear
    model: radial_poly
    resolution: [640, 400]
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
      quaternion_xyzw: [-0.612372435696, -0.612372435696, 0.353553390593, 0.353553390593]
      translation: [-1.000, 0.000, 0.950]
  - name: left
    model: radial_poly
    resolution: [640, 400]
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
      quaternion_xyzw: [-0.965925826289, 0.000000000000, -0.000000000000, 0.258819045103]
      translation: [2.000, 0.950, 1.050]
  - name: right
    model: radial_poly
    resolution: [640, 400]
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
      quaternion_xyzw: [-0.000000000000, 0.965925826289, -0.258819045103, 0.000000000000]
      translation: [2.000, -0.950, 1.050]
