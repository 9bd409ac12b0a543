name: missing terminal
grid:
  - "1 2 3"
terminals: [{state: 7, robot: 1, human: 1}]
designated: [7]
start: {robot: 1, human: 2}
