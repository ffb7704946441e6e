# A flat acrylic port 20 mm in front of the camera centre, 10 mm thick, in
# sea water at 15 C (the index from Quan & Fry at 550 nm). An example port
# description for `dockbench calib-water --port`; not a measured housing.
distance_mm: 20
tilt_x_deg: 0
tilt_y_deg: 0
glass_thickness_mm: 10
glass_index: 1.49
water:
  salinity_ppt: 35
  temperature_c: 15
  wavelength_nm: 550
