# Fitted by `dockbench layout fit` from 34 frames (194 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 6.288 px on the start, 0.385 px fitted. 1-sigma per light (mm):
#   1: 3.3, 1.0, 0.0
#   2: 4.9, 1.7, 0.0
#   3: 3.6, 2.5, 0.0
#   4: 3.2, 4.3, 0.0
#   5: 3.3, 4.4, 0.0
#   6: 1.7, 2.6, 0.0
#   7: 3.1, 3.4, 0.0
#   8: 3.9, 2.7, 0.0
name: donn-pool-station-drawing
landmarks:
  - id: 1
    position_mm: [482.50211667184578, -962.1322150384517, 0]
    colour: blue
  - id: 2
    position_mm: [1008.6655150185787, -441.14408865562882, 0]
    colour: blue
  - id: 3
    position_mm: [945.81319112968379, 423.06405425670954, 0]
    colour: blue
  - id: 4
    position_mm: [405.33415536478913, 923.72791088871122, 0]
    colour: blue
  - id: 5
    position_mm: [-438.20156237116925, 977.80312085836329, 0]
    colour: blue
  - id: 6
    position_mm: [-966.94847786567277, 456.5122122736056, 0]
    colour: blue
  - id: 7
    position_mm: [-975.72822614689198, -425.81550823013271, 0]
    colour: blue
  - id: 8
    position_mm: [-461.43671180116377, -952.01548635317681, 0]
    colour: blue
