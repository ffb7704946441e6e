camera_name: port
image_width: 640
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [520, 0, 320, 0, 520, 240, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [-0.18, 0.05, 0, 0, 0]}
flat_port: {distance_mm: 40, tilt_x_deg: 2, glass_thickness_mm: 8, glass_index: 1.49, water_index: 1.337}
