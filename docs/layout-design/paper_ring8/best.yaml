name: paper-ring8-8
landmarks:
  - id: 1
    position_mm: [421.60000000000002, 426.89999999999998, -150]
    colour: blue
  - id: 2
    position_mm: [372.80000000000001, 470.19999999999999, 0]
    colour: blue
  - id: 3
    position_mm: [-408, 440, 0]
    colour: blue
  - id: 4
    position_mm: [-498, 334.60000000000002, -150]
    colour: blue
  - id: 5
    position_mm: [-436, -412.10000000000002, -150]
    colour: blue
  - id: 6
    position_mm: [-344.19999999999999, -491.39999999999998, 0]
    colour: blue
  - id: 7
    position_mm: [417.69999999999999, -430.69999999999999, -8.8000000000000007]
    colour: blue
  - id: 8
    position_mm: [457, -388.80000000000001, -150]
    colour: blue
