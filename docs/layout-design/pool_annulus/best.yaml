name: pool-annulus-9
landmarks:
  - id: 1
    position_mm: [1041.0999999999999, 204.80000000000001, 0]
    colour: blue
  - id: 2
    position_mm: [255.5, 192.69999999999999, 0]
    colour: blue
  - id: 3
    position_mm: [158.80000000000001, 1049, 0]
    colour: blue
  - id: 4
    position_mm: [-903.60000000000002, 556.10000000000002, 0]
    colour: blue
  - id: 5
    position_mm: [-257.80000000000001, -201.69999999999999, 0]
    colour: blue
  - id: 6
    position_mm: [-776.39999999999998, -723.10000000000002, 0]
    colour: blue
  - id: 7
    position_mm: [-89.900000000000006, -317, 0]
    colour: blue
  - id: 8
    position_mm: [113.7, -311.60000000000002, 0]
    colour: blue
  - id: 9
    position_mm: [489.5, -941.29999999999995, 0]
    colour: blue
