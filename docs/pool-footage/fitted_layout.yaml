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
    position_mm: [482.58385237466791, -962.13220973326963, 0]
    colour: blue
  - id: 2
    position_mm: [1008.6929063375669, -441.14582183835228, 0]
    colour: blue
  - id: 3
    position_mm: [945.78029077464566, 423.02303903030412, 0]
    colour: blue
  - id: 4
    position_mm: [405.30541478956019, 923.58753501402202, 0]
    colour: blue
  - id: 5
    position_mm: [-438.27005505851895, 977.8768844473235, 0]
    colour: blue
  - id: 6
    position_mm: [-966.96608471640911, 456.58243761879112, 0]
    colour: blue
  - id: 7
    position_mm: [-975.73727712491814, -425.77535395534608, 0]
    colour: blue
  - id: 8
    position_mm: [-461.38904737659442, -952.01651058347318, 0]
    colour: blue
