kind: assembly
name: x
operations: [{id: a, robot: 2}]
start: {robot: 1, human: 2}
