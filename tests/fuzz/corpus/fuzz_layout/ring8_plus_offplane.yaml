# The paper's ring plus one light set out of the ring's plane: 750 mm above the
# centre (station -y) and 250 mm towards the vehicle (station -z), on a mast.
name: ring8-plus-offplane
landmarks:
  - id: 0
    position_mm: [600, 0, 0]
    colour: blue
  - id: 1
    position_mm: [424.264068712, 424.264068712, 0]
    colour: blue
  - id: 2
    position_mm: [3.67394039744e-14, 600, 0]
    colour: blue
  - id: 3
    position_mm: [-424.264068712, 424.264068712, 0]
    colour: blue
  - id: 4
    position_mm: [-600, 7.34788079488e-14, 0]
    colour: blue
  - id: 5
    position_mm: [-424.264068712, -424.264068712, 0]
    colour: blue
  - id: 6
    position_mm: [-1.10218211923e-13, -600, 0]
    colour: blue
  - id: 7
    position_mm: [424.264068712, -424.264068712, 0]
    colour: blue
  - id: 8
    position_mm: [0, -750, -250]
    colour: blue
