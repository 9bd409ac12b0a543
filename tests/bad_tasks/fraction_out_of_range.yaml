rules:
  robot_minus_human_fraction: 1.5
