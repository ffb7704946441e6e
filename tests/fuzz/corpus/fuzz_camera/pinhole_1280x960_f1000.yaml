# A stated pinhole camera (not real hardware): 1280 x 960, f = 1000 px, no
# distortion; the camera of the layout-validation fixtures and of the pose
# accuracy figures in the issues and docs.
camera_name: pinhole_1280x960_f1000
image_width: 1280
image_height: 960
camera_matrix:
  rows: 3
  cols: 3
  data: [1000, 0, 640, 0, 1000, 480, 0, 0, 1]
distortion_model: none
