# Fitted by `dockbench layout fit` from 34 frames (194 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 5.476 px on the start, 0.494 px fitted. 1-sigma per light (mm):
#   1: 2.5, 1.6, 0.0
#   2: 4.0, 2.5, 0.0
#   3: 2.8, 2.9, 0.0
#   4: 2.7, 4.6, 0.0
#   5: 2.7, 3.0, 0.0
#   6: 1.6, 1.9, 0.0
#   7: 3.4, 2.3, 0.0
#   8: 3.3, 1.9, 0.0
name: donn-pool-station-drawing
landmarks:
  - id: 1
    position_mm: [467.74624090709108, -975.05968366836066, 0]
    colour: blue
  - id: 2
    position_mm: [965.43710960424005, -462.0426589729521, 0]
    colour: blue
  - id: 3
    position_mm: [923.62140400323381, 416.18990405512801, 0]
    colour: blue
  - id: 4
    position_mm: [401.57789155853169, 956.32902713221824, 0]
    colour: blue
  - id: 5
    position_mm: [-426.65762980780897, 1014.6921359342199, 0]
    colour: blue
  - id: 6
    position_mm: [-964.86267480194897, 475.40453481306503, 0]
    colour: blue
  - id: 7
    position_mm: [-940.86252659643583, -450.82094691305844, 0]
    colour: blue
  - id: 8
    position_mm: [-425.99981486690245, -974.6923123802593, 0]
    colour: blue
