# Fitted by `dockbench layout fit` from 34 frames (194 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 6.362 px on the start, 0.382 px fitted. 1-sigma per light (mm):
#   1: 2.9, 1.0, 0.0
#   2: 4.6, 1.6, 0.0
#   3: 3.3, 2.4, 0.0
#   4: 3.1, 4.0, 0.0
#   5: 2.9, 4.0, 0.0
#   6: 1.4, 2.3, 0.0
#   7: 2.8, 3.1, 0.0
#   8: 3.6, 2.6, 0.0
name: donn-pool-station-drawing
landmarks:
  - id: 1
    position_mm: [482.45887621510929, -962.03010922900944, 0]
    colour: blue
  - id: 2
    position_mm: [1009.1667227655653, -440.98452345929962, 0]
    colour: blue
  - id: 3
    position_mm: [946.26232221030034, 423.25268138457051, 0]
    colour: blue
  - id: 4
    position_mm: [405.39469982166059, 923.54893557576452, 0]
    colour: blue
  - id: 5
    position_mm: [-438.54467005034013, 977.21499757563606, 0]
    colour: blue
  - id: 6
    position_mm: [-966.7921670962844, 456.18640658044035, 0]
    colour: blue
  - id: 7
    position_mm: [-975.99924864603622, -425.51912753570531, 0]
    colour: blue
  - id: 8
    position_mm: [-461.94653521997537, -951.66926089239701, 0]
    colour: blue
