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
    position_mm: [481.80469540576257, -962.06133312687723, 0]
    colour: blue
  - id: 2
    position_mm: [1010.0632667048881, -440.67237754399309, 0]
    colour: blue
  - id: 3
    position_mm: [947.00874090969887, 423.55919031048376, 0]
    colour: blue
  - id: 4
    position_mm: [406.17823700782105, 923.78139347746912, 0]
    colour: blue
  - id: 5
    position_mm: [-439.76793812201123, 976.61910352371774, 0]
    colour: blue
  - id: 6
    position_mm: [-966.04821030945982, 454.66181900976989, 0]
    colour: blue
  - id: 7
    position_mm: [-976.15690596157754, -425.20512297883738, 0]
    colour: blue
  - id: 8
    position_mm: [-463.081885635123, -950.68267267173189, 0]
    colour: blue
