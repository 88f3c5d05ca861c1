%YAML:1.0
---
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 300.0, 0.0, 480.0, 0.0, 320.0, 330.0, 0.0, 0.0, 1.0 ]
dist_coeffs: !!opencv-matrix
   rows: 4
   cols: 1
   dt: d
   data: [ -0.04, 0.02, -0.02, 0.008 ]
resolution: !!opencv-matrix
   rows: 2
   cols: 1
   dt: i
   data: [ 960, 640 ]
project_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ -0.7, -2.5, 700.0, -0.3, -2.5, 640.0, -0.0006, -0.0045, 1.0 ]
scale_xy: !!opencv-matrix
   rows: 2
   cols: 1
   dt: f
   data: [ 0.7, 0.8 ]
shift_xy: !!opencv-matrix
   rows: 1
   cols: 1
   : [ -0.04, 0.02, -0.02, 0.008 0 ]
