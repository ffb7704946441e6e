name: "café"
landmarks:
  - {id: 0, position_mm: [600, 0, 0], colour: "é"}
  - {id: 1, position_mm: [0, 600, 0], group: "ÿ"}
  - {id: 2, position_mm: [-600, 0, 0]}
  - {id: 3, position_mm: [0, -600, 0]}
