kind: assembly
name: x
operations: [{id: a, robot: 2}]
rules:
  robot_hold: sometimes
