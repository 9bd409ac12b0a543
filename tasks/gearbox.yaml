# An example of your own task: a gearbox assembled by a robot and an operator.
# Keys left out (here: rewards) take the case study's values; see README "Task files".
name: gearbox
description: >-
  Housing (1), shaft (2), bearing (3), seal (4), gear (5), cover (6), bolts (7), tested
  gearbox (8). Pressing the shaft in right after the bearing, before the seal, scraps the
  unit (9).

grid:
  - "#  #  #  #  #  #"
  - "#  1  2  3  9  #"
  - "#  #  #  4  #  #"
  - "#  7  6  5  #  #"
  - "#  8  #  #  #  #"

terminals:
  - {state: 9, robot: 1, human: 3}   # scrap: the operator's shortcut
  - {state: 8, robot: 5, human: 1}   # the tested gearbox

designated: [8]
start: {robot: 1, human: 2}

rules:
  turns: simultaneous      # robot and operator act at the same time
  max_steps: 60

labels:
  - {from: 2, to: 3, agent: human}
  - {from: 3, to: 4, agent: robot}
  - {from: 4, to: 5, agent: human}
  - {from: 5, to: 6, agent: robot}
  - {from: 6, to: 7, agent: human}
  - {from: 7, to: 8, agent: robot}
