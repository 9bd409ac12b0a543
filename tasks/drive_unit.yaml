# A drive unit where robot and operator act at the same instant (simultaneous turns): when both
# reach for the same part, the robot's action stands and the operator's becomes a wait.
kind: assembly
name: drive-unit
description: "Base plate, two brackets, motor, gearbox, belt, guard, wiring and a final check."
operations:
  - {id: base,      robot: 2, human: 3}
  - {id: bracket-a, after: [base], robot: 2, human: 2}
  - {id: bracket-b, after: [base], robot: 2, human: 2}
  - {id: motor,     after: [bracket-a], robot: 4, human: 6}
  - {id: gearbox,   after: [bracket-b], robot: 5}
  - {id: belt,      after: [motor, gearbox], human: 3, rework: 2}
  - {id: guard,     after: [belt], robot: 2, human: 2}
  - {id: wiring,    after: [motor], human: 4}
  - {id: check,     after: [guard, wiring], robot: 1, human: 2}
human:
  mistakes: 1
  delay: 2
rules:
  turns: simultaneous
  robot_hold: true
  max_time: 400
