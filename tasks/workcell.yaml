# The built-in case study: the cobot workcell of the source paper (sections 3.2 and 4).
# This file is compiled into the rarl binary as the default task, and every value here is
# also its key's default, so your own task file needs only the keys that differ.
# Check a task with:  rarl task validate FILE      Draw it with:  rarl task show FILE
name: workcell
description: >-
  Two-agent assembly workcell: the robot (protagonist) should bring the assembly to the correct
  product, state 20, along the red path; the human (adversary) prefers the wrong product 10.

# Row 1 at the top. '#' is an obstacle, a positive integer a state id. Agents move between
# 4-neighbour open cells (up, down, left, right) or wait.
grid:
  - "#  #  #  #  #  #  #"
  - "#  #  #  #  #  #  #"
  - "#  #  9  10 #  #  #"
  - "#  #  8  #  #  #  #"
  - "#  #  7  11 #  #  #"
  - "#  #  6  #  #  #  #"
  - "#  #  5  #  #  #  #"
  - "#  #  4  #  #  #  #"
  - "#  #  3  #  17 #  #"
  - "#  #  1  #  16 #  #"
  - "#  #  2  #  15 #  #"
  - "#  #  12 13 14 #  #"
  - "#  #  #  #  18 #  #"
  - "#  #  #  #  19 #  #"
  - "#  #  #  #  20 #  #"

# Terminal states and the reward each agent gets on its first entry.
terminals:
  - {state: 10, robot: 1, human: 5}
  - {state: 11, robot: 1, human: 1}
  - {state: 17, robot: 1, human: 1}
  - {state: 20, robot: 5, human: 1}

# The terminals that end a multi-agent episode (the correct product).
designated: [20]

start: {robot: 1, human: 2}

# Table 1: the reward of each event of an agent's own action.
rewards:
  illegal:   {robot: -10, human: -10}
  idle:      {robot: -10, human: -10}
  move:      {robot: -1,  human: -1}
  explored:  {robot: 0.5, human: -0.5}
  collision: {robot: 1,   human: -1}

rules:
  turns: alternating                # alternating | simultaneous
  explored_by: self                 # self | any
  collision_reward_to: mover        # mover | both
  episode_ends_when: all_done       # all_done | any_done
  robot_minus_human_fraction: 0.1
  max_steps: 200

# Figure 2's blue labels: which agent should perform each transition (metadata).
labels:
  - {from: 1, to: 2, agent: human}
  - {from: 2, to: 12, agent: robot}
  - {from: 12, to: 13, agent: human}
  - {from: 13, to: 14, agent: robot}
  - {from: 14, to: 18, agent: human}
  - {from: 18, to: 19, agent: robot}
  - {from: 19, to: 20, agent: human}
