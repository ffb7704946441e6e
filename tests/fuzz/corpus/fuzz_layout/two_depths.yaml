# A 3D layout with lights at two depths: 4 on the 600 mm rim (z = 0) and 4 on a
# 300 mm circle 400 mm deeper inside the cone (z = +400), interleaved by 45 deg.
name: two-depths
landmarks:
  - id: 0
    position_mm: [600.000000, 0.000000, 0]
  - id: 1
    position_mm: [0.000000, 600.000000, 0]
  - id: 2
    position_mm: [-600.000000, 0.000000, 0]
  - id: 3
    position_mm: [0.000000, -600.000000, 0]
  - id: 4
    position_mm: [212.132034, 212.132034, 400]
  - id: 5
    position_mm: [-212.132034, 212.132034, 400]
  - id: 6
    position_mm: [-212.132034, -212.132034, 400]
  - id: 7
    position_mm: [212.132034, -212.132034, 400]
