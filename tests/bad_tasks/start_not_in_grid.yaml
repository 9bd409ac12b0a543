name: missing start
grid:
  - "1 2 3"
terminals: [{state: 3, robot: 1, human: 1}]
designated: [3]
start: {robot: 1, human: 9}
