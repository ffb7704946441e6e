%YAML:1.0
---
# OpenCV's published samples/data left_intrinsics.yml values for the left01..14
# chessboard views (640 x 480, CALIB_FIX_ASPECT_RATIO), as listed in the
# project's shared data README. Apache-2.0 AND BSD-3-Clause (OpenCV).
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 535.9157, 0., 342.2832, 0., 535.9157, 235.5708, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.26637, -0.03859, 0.00178, -0.00028, 0.23839 ]
avg_reprojection_error: 0.39259
