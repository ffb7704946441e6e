name: pool-rim8-raised-8
landmarks:
  - id: 1
    position_mm: [788.79999999999995, 709.5, -300]
    colour: blue
  - id: 2
    position_mm: [150, 1050.3, 0]
    colour: blue
  - id: 3
    position_mm: [-564.5, 898.39999999999998, -300]
    colour: blue
  - id: 4
    position_mm: [-1060, -45.700000000000003, -300]
    colour: blue
  - id: 5
    position_mm: [-910.5, -544.70000000000005, 0]
    colour: blue
  - id: 6
    position_mm: [-142.5, -1051.4000000000001, -300]
    colour: blue
  - id: 7
    position_mm: [779.20000000000005, -720.20000000000005, 0]
    colour: blue
  - id: 8
    position_mm: [986.39999999999998, -390.80000000000001, -300]
    colour: blue
