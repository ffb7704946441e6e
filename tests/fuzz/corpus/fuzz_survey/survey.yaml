latitude_deg: 36.0612
longitude_deg: 120.3219
depth_m: 12.5
heading_deg: 270
pitch_deg: 1
roll_deg: -2
