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
    position_mm: [467.74624090709455, -975.05968366835737, 0]
    colour: blue
  - id: 2
    position_mm: [965.43710960424869, -462.04265897294727, 0]
    colour: blue
  - id: 3
    position_mm: [923.62140400323881, 416.18990405512955, 0]
    colour: blue
  - id: 4
    position_mm: [401.57789155853254, 956.32902713220869, 0]
    colour: blue
  - id: 5
    position_mm: [-426.65762980781199, 1014.6921359342139, 0]
    colour: blue
  - id: 6
    position_mm: [-964.86267480195033, 475.40453481306218, 0]
    colour: blue
  - id: 7
    position_mm: [-940.86252659644288, -450.82094691305383, 0]
    colour: blue
  - id: 8
    position_mm: [-425.99981486690922, -974.69231238025509, 0]
    colour: blue
