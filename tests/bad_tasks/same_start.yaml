start: {robot: 3, human: 3}
