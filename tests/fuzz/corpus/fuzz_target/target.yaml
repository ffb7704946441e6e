# OpenCV's samples/data left01..14 chessboard: 9 x 6 inner corners, 25 mm squares.
type: chessboard
inner_corners: [9, 6]
square_mm: 25
