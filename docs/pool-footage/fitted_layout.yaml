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
    position_mm: [482.50208700977089, -962.1322107270496, 0]
    colour: blue
  - id: 2
    position_mm: [1008.665520060185, -441.14407536813246, 0]
    colour: blue
  - id: 3
    position_mm: [945.81322600874842, 423.06410040855826, 0]
    colour: blue
  - id: 4
    position_mm: [405.33416057604586, 923.72789158532134, 0]
    colour: blue
  - id: 5
    position_mm: [-438.20155107975404, 977.80309904192382, 0]
    colour: blue
  - id: 6
    position_mm: [-966.94847764018914, 456.51219782382873, 0]
    colour: blue
  - id: 7
    position_mm: [-975.72822877451983, -425.81551974081378, 0]
    colour: blue
  - id: 8
    position_mm: [-461.43673616028758, -952.01548302363665, 0]
    colour: blue
