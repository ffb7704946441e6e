# Fitted by `dockbench layout fit` from 67 frames (385 observations), starting from fixtures/layouts/donn_pool_station_drawing.yaml.
# Reprojection RMS 14.587 px on the start, 4.446 px fitted. 1-sigma per light (mm):
#   1: 4.1, 2.4, 0.0
#   2: 4.7, 3.4, 0.0
#   3: 3.7, 4.9, 0.0
#   4: 4.7, 4.3, 0.0
#   5: 4.4, 4.8, 0.0
#   6: 2.7, 3.5, 0.0
#   7: 4.2, 3.6, 0.0
#   8: 4.4, 2.7, 0.0
name: donn-pool-station-drawing
landmarks:
  - id: 1
    position_mm: [449.32945623989667, -984.72166867667681, 0]
    colour: blue
  - id: 2
    position_mm: [945.51825821608145, -471.20275244033076, 0]
    colour: blue
  - id: 3
    position_mm: [919.11606959517587, 419.50765650540723, 0]
    colour: blue
  - id: 4
    position_mm: [420.87325824802019, 973.6076290781541, 0]
    colour: blue
  - id: 5
    position_mm: [-452.52843869733675, 1018.0725561251915, 0]
    colour: blue
  - id: 6
    position_mm: [-953.12911514066923, 485.01189558277753, 0]
    colour: blue
  - id: 7
    position_mm: [-919.97894442852294, -458.98261266957934, 0]
    colour: blue
  - id: 8
    position_mm: [-409.20054403264589, -981.29270350494346, 0]
    colour: blue
