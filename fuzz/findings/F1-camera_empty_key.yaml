%YAML:1.0
---
image_width: 10
image_height: 10
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   : d
   data: [ 1., 0., 5., 0., 1., 5., 0., 0., 1. ]
distortion_coefficients: []
