# Fitted by `dockbench layout fit` from 103 frames (574 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 15.603 px on the start, 5.756 px fitted. 1-sigma per light (mm):
#   1: 4.2, 2.5, 0.0
#   2: 4.6, 3.1, 0.0
#   3: 2.8, 4.9, 0.0
#   4: 4.5, 3.9, 0.0
#   5: 3.6, 3.1, 0.0
#   6: 2.8, 2.9, 0.0
#   7: 3.9, 3.7, 0.0
#   8: 3.4, 2.7, 0.0
name: donn-pool-station-drawing
landmarks:
  - id: 1
    position_mm: [454.8960783617477, -988.64886071891021, 0]
    colour: blue
  - id: 2
    position_mm: [938.33027345998448, -481.65839103377346, 0]
    colour: blue
  - id: 3
    position_mm: [906.23112397240618, 399.99499312544413, 0]
    colour: blue
  - id: 4
    position_mm: [404.64651839282169, 990.60669626760739, 0]
    colour: blue
  - id: 5
    position_mm: [-442.21013676369398, 1034.9923683508739, 0]
    colour: blue
  - id: 6
    position_mm: [-954.68897602315917, 487.6559479711712, 0]
    colour: blue
  - id: 7
    position_mm: [-911.92730999928858, -459.0147601167364, 0]
    colour: blue
  - id: 8
    position_mm: [-395.27757140081854, -983.92799384567672, 0]
    colour: blue
