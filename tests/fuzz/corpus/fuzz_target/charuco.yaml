type: charuco
squares: [20, 20]
square_mm: 4
marker_mm: 3.2
dictionary: DICT_4X4_1000
