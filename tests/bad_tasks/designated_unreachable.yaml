name: walled off
grid:
  - "1 2 # 3"
  - "4 # # 5"
terminals:
  - {state: 4, robot: 1, human: 1}
  - {state: 5, robot: 5, human: 1}
designated: [5]
start: {robot: 1, human: 2}
