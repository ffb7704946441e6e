# A stated, synthetic camera (not a calibration of real hardware): 1280 x 960,
# f = 1000 px, mild barrel distortion in OpenCV's plumb_bob model. The pose
# fixtures and tests were generated with it.
camera_name: synthetic_1280x960
image_width: 1280
image_height: 960
camera_matrix:
  rows: 3
  cols: 3
  data: [1000, 0, 640, 0, 1000, 480, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.12, 0.03, 0.0005, -0.0003, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [1000, 0, 640, 0, 0, 1000, 480, 0, 0, 0, 1, 0]
