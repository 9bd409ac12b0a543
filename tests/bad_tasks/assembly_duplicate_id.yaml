kind: assembly
name: x
operations:
  - {id: a, robot: 2}
  - {id: a, human: 3}
