kind: asembly
name: x
operations: [{id: a, robot: 2}]
