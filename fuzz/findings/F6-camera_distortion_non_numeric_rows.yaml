%YAML:1.0
---
image_width: 1440
image_height: 1440
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.0282665648543225e+03, 0., 7.1950000000000000e+02, 0.,
       1.0282665648543225e+03, 7.1950000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: x
   cols: 5
   dt: d
   data: [ -5.0000000000000003e-02, 5.0000000000000000e-02, 0., 0., 0. ]
