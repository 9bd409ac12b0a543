# A centrifugal pump assembled in a cobot cell. The robot alone presses the bearings and
# drives the housing screws (force and torque it can hold); only the operator routes the motor
# cable and runs the leak test. Everything else either can do, at different speeds.
kind: assembly
name: pump
description: >-
  Casing, shaft with two pressed bearings, impeller, seal, housing screwed shut, motor coupled
  and cabled, leak test.
operations:
  - {id: casing,     robot: 3, human: 4}
  - {id: bearing-1,  after: [casing], robot: 2}
  - {id: shaft,      after: [bearing-1], robot: 2, human: 3}
  - {id: bearing-2,  after: [shaft], robot: 2}
  - {id: impeller,   after: [shaft], robot: 4, human: 3}
  - {id: seal,       after: [impeller], robot: 5, human: 2, rework: 3}
  - {id: cover,      after: [seal, bearing-2], robot: 2, human: 3}
  - {id: screws,     after: [cover], robot: 3}
  - {id: motor,      after: [casing], robot: 4, human: 5}
  - {id: coupling,   after: [motor, screws], robot: 3, human: 2}
  - {id: cable,      after: [motor], human: 4}
  - {id: leak-test,  after: [coupling, cable], human: 3, rework: 2}
human:
  mistakes: 1
  delay: 2
rules:
  turns: alternating
  robot_hold: true
  max_time: 400
