grid: []
terminals: []
designated: []
start: {robot: 1, human: 2}
