kind: assembly
name: x
operations: [{id: a, robot: 2}]
rules: {turns: simultanous}
