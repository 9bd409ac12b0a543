kind: assembly
name: x
operations: []
