kind: assembly
name: x
operations:
  - {id: a, after: [a], robot: 2}
