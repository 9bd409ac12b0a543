kind: assembly
name: x
operations:
  - {id: a, robot: 2}
  - {id: b, after: [a, a], robot: 2}
