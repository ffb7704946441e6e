name: pool-rim8-8
landmarks:
  - id: 1
    position_mm: [881.29999999999995, 590.79999999999995, 0]
    colour: blue
  - id: 2
    position_mm: [540, 913.29999999999995, 0]
    colour: blue
  - id: 3
    position_mm: [-586.29999999999995, 884.29999999999995, 0]
    colour: blue
  - id: 4
    position_mm: [-860.10000000000002, 621.29999999999995, 0]
    colour: blue
  - id: 5
    position_mm: [-882.79999999999995, -588.5, 0]
    colour: blue
  - id: 6
    position_mm: [-519.5, -925.10000000000002, 0]
    colour: blue
  - id: 7
    position_mm: [662.79999999999995, -828.5, 0]
    colour: blue
  - id: 8
    position_mm: [936.10000000000002, -499.5, 0]
    colour: blue
