name: wide
grid:
  - "# # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # # #"
terminals: [{state: 1, robot: 1, human: 1}]
designated: [1]
start: {robot: 2, human: 3}
