rules:
  max_steps: 0
