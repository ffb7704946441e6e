# An approach envelope for the bundled layouts (docs/layout.md): 1 to 15 m,
# bearings +-30 deg and elevations +-15 deg about the station axis, the camera
# aimed at the station with 2 deg of jitter, 1 px centroid noise, and three
# water types for the usable range.
distances_m: {min: 1, max: 15, count: 15}
bearings_deg: {min: -30, max: 30, count: 5}
elevations_deg: [-15, 0, 15]
pointing_jitter_deg: 2.0
pixel_sigma_px: 1.0
trials_per_cell: 100
seed: 7
attitude_prior_sigma_deg: 1.0
water:
  - {name: clear, attenuation_per_m: 0.05}
  - {name: coastal, attenuation_per_m: 0.3}
  - {name: turbid, attenuation_per_m: 0.8}
light: {relative_intensity: 1.0, diameter_mm: 30, emission_half_angle_deg: 60}
detection: {threshold: 0.0005, min_blob_px: 2}
requirements:
  - {min_range_m: 3, range_m: 5, max_position_error_mm: 50, max_rotation_error_deg: 3, confidence: 0.95}
  - {min_range_m: 5, range_m: 10, max_position_error_mm: 200, max_rotation_error_deg: 10, confidence: 0.95}
