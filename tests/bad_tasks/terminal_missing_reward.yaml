terminals:
  - {state: 20, robot: 5}
