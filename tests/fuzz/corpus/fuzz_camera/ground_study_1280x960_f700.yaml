# The stated camera of the bundled ground-study fixture. The paper does not
# give its camera; this pinhole (1280 x 960, f = 700 px, close to the
# 699 px of lolo_perception's model of the same station, no distortion) keeps
# all eight of the paper's cases in the image.
camera_name: ground_study_f700
image_width: 1280
image_height: 960
camera_matrix:
  rows: 3
  cols: 3
  data: [700, 0, 640, 0, 700, 480, 0, 0, 1]
distortion_model: none
distortion_coefficients:
  rows: 1
  cols: 0
  data: []
