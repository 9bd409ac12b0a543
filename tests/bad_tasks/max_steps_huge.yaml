rules:
  max_steps: 2000000
