kind: assembly
name: x
operations:
  - {id: a, robot: 2, duraton: 3}
