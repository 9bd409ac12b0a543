kind: assembly
name: x
operations:
  - {id: "left arm", robot: 2}
