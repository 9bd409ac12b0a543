rewards:
  move: {robot: .nan, human: -1}
