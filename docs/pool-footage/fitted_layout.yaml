# Fitted by `dockbench layout fit` from 34 frames (194 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 6.322 px on the start, 0.314 px fitted. 1-sigma per light (mm):
#   1: 2.4, 0.8, 0.0
#   2: 3.8, 1.3, 0.0
#   3: 2.7, 1.9, 0.0
#   4: 2.5, 3.2, 0.0
#   5: 2.4, 3.3, 0.0
#   6: 1.2, 2.0, 0.0
#   7: 2.3, 2.6, 0.0
#   8: 3.0, 2.1, 0.0
name: donn-pool-station-drawing
landmarks:
  - id: 1
    position_mm: [481.80469540576235, -962.06133312687768, 0]
    colour: blue
  - id: 2
    position_mm: [1010.0632667048859, -440.67237754399378, 0]
    colour: blue
  - id: 3
    position_mm: [947.00874090969751, 423.55919031048325, 0]
    colour: blue
  - id: 4
    position_mm: [406.17823700782122, 923.78139347747049, 0]
    colour: blue
  - id: 5
    position_mm: [-439.76793812201026, 976.6191035237199, 0]
    colour: blue
  - id: 6
    position_mm: [-966.04821030946016, 454.66181900977097, 0]
    colour: blue
  - id: 7
    position_mm: [-976.15690596157651, -425.2051229788388, 0]
    colour: blue
  - id: 8
    position_mm: [-463.08188563512124, -950.68267267173337, 0]
    colour: blue
