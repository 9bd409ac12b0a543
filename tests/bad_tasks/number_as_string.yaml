rewards:
  move: {robot: "-1", human: -1}
