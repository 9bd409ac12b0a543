name: own grid
grid:
  - "1 2 3"
designated: [3]
start: {robot: 1, human: 2}
