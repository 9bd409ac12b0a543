kind: assembly
name: x
operations:
  - {id: a, robot: 2}
  - {id: b, after: [a, d], robot: 2}
  - {id: c, after: [b], human: 1}
  - {id: d, after: [c], human: 1}
