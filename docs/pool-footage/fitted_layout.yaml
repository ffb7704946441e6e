# Fitted by `dockbench layout fit` from 103 frames (574 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 15.604 px on the start, 5.756 px fitted. 1-sigma per light (mm):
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
    position_mm: [454.89607836174787, -988.6488607189101, 0]
    colour: blue
  - id: 2
    position_mm: [938.33027345998539, -481.65839103377317, 0]
    colour: blue
  - id: 3
    position_mm: [906.23112397240743, 399.99499312544469, 0]
    colour: blue
  - id: 4
    position_mm: [404.64651839282146, 990.60669626760637, 0]
    colour: blue
  - id: 5
    position_mm: [-442.21013676369472, 1034.992368350873, 0]
    colour: blue
  - id: 6
    position_mm: [-954.68897602315928, 487.65594797117143, 0]
    colour: blue
  - id: 7
    position_mm: [-911.92730999928926, -459.01476011673594, 0]
    colour: blue
  - id: 8
    position_mm: [-395.27757140081923, -983.9279938456765, 0]
    colour: blue
