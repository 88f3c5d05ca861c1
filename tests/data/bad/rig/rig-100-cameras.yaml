name: default-640x400
vehicle:
  wheelbase: 2.85
  track: 1.6
  length: 4.8
  width: 1.85
  rear_overhang: 1.05
  max_steering_angle_deg: 35.0
cameras:
- name: cam000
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
- name: cam001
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
- name: cam002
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
- name: cam003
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
- name: cam004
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
- name: cam005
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
- name: cam006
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
- name: cam007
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
- name: cam008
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
- name: cam009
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
- name: cam010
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
- name: cam011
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
- name: cam012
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
- name: cam013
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
- name: cam014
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
- name: cam015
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
- name: cam016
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
- name: cam017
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
- name: cam018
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
- name: cam019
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
- name: cam020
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
- name: cam021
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
- name: cam022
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
- name: cam023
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
- name: cam024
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
- name: cam025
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
- name: cam026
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
- name: cam027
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
- name: cam028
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
- name: cam029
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
- name: cam030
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
- name: cam031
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
- name: cam032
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
- name: cam033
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
- name: cam034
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
- name: cam035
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
- name: cam036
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
- name: cam037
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
- name: cam038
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
- name: cam039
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
- name: cam040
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
- name: cam041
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
- name: cam042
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
- name: cam043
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
- name: cam044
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
- name: cam045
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
- name: cam046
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
- name: cam047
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
- name: cam048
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
- name: cam049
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
- name: cam050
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
- name: cam051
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
- name: cam052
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
- name: cam053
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
- name: cam054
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
- name: cam055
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
- name: cam056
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
- name: cam057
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
- name: cam058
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
- name: cam059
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
- name: cam060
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
- name: cam061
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
- name: cam062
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
- name: cam063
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
- name: cam064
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
- name: cam065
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
- name: cam066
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
- name: cam067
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
- name: cam068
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
- name: cam069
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
- name: cam070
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
- name: cam071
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
- name: cam072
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
- name: cam073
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
- name: cam074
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
- name: cam075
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
- name: cam076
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
- name: cam077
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
- name: cam078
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
- name: cam079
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
- name: cam080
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
- name: cam081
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
- name: cam082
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
- name: cam083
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
- name: cam084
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
- name: cam085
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
- name: cam086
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
- name: cam087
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
- name: cam088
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
- name: cam089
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
- name: cam090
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
- name: cam091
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
- name: cam092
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
- name: cam093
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
- name: cam094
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
- name: cam095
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
- name: cam096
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
- name: cam097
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
- name: cam098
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
- name: cam099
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
