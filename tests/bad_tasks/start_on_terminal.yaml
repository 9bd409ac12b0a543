start: {robot: 1, human: 20}
