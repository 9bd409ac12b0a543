name: twice
grid:
  - "1 2 3"
  - "# 2 4"
terminals: [{state: 4, robot: 1, human: 1}]
designated: [4]
start: {robot: 1, human: 3}
