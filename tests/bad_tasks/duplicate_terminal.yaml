terminals:
  - {state: 10, robot: 1, human: 5}
  - {state: 10, robot: 2, human: 2}
