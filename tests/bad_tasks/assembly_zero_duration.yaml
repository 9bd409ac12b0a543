kind: assembly
name: x
operations:
  - {id: a, robot: 0, human: 2}
