%YAML:1.0
---
camera_matrix: !!opencv-matrix
   rows: 1000000000
   cols: 1
   dt: d
   data: [ 1.0 ]
