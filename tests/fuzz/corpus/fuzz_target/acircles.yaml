type: asymmetric_circles
circles: [4, 11]
spacing_mm: 20
