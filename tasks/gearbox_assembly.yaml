# The shared-state assembly model's own example (docs/assembly-model.md): a small gearbox.
# Durations are whole time units; an agent with no entry cannot do the operation.
kind: assembly
name: gearbox-assembly
description: "A small gearbox: housing, bearing, shaft, gear, cover."
operations:
  - {id: housing, robot: 4, human: 6}
  - {id: bearing, after: [housing], robot: 3, human: 2}
  - {id: shaft,   after: [housing], robot: 5}
  - {id: gear,    after: [bearing, shaft], human: 5}
  - {id: cover,   after: [gear], robot: 2, human: 3, rework: 4}
human:             # the power of the human adversary: the robust design's budget
  mistakes: 1      # K: operations the human may start out of order
  delay: 3         # D: time units the human may wait while correct work is open to it
rules:
  turns: alternating
  robot_hold: true
  max_time: 1000
