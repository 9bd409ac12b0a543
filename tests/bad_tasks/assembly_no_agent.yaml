kind: assembly
name: x
operations:
  - {id: a, robot: 2}
  - {id: b, after: [a], rework: 2}
