# Fitted by `dockbench layout fit` from 34 frames (194 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 6.310 px on the start, 0.385 px fitted. 1-sigma per light (mm):
#   1: 3.2, 1.0, 0.0
#   2: 4.9, 1.7, 0.0
#   3: 3.5, 2.5, 0.0
#   4: 3.2, 4.2, 0.0
#   5: 3.3, 4.3, 0.0
#   6: 1.7, 2.5, 0.0
#   7: 3.1, 3.3, 0.0
#   8: 3.8, 2.7, 0.0
name: donn-pool-station-drawing
landmarks:
  - id: 1
    position_mm: [482.5838523746682, -962.13220973326929, 0]
    colour: blue
  - id: 2
    position_mm: [1008.6929063375688, -441.14582183835159, 0]
    colour: blue
  - id: 3
    position_mm: [945.78029077464714, 423.02303903030474, 0]
    colour: blue
  - id: 4
    position_mm: [405.30541478955956, 923.58753501402055, 0]
    colour: blue
  - id: 5
    position_mm: [-438.27005505851957, 977.87688444732157, 0]
    colour: blue
  - id: 6
    position_mm: [-966.96608471640855, 456.58243761879021, 0]
    colour: blue
  - id: 7
    position_mm: [-975.73727712491916, -425.77535395534488, 0]
    colour: blue
  - id: 8
    position_mm: [-461.38904737659607, -952.01651058347193, 0]
    colour: blue
