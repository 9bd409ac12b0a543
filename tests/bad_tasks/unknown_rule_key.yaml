rules:
  turns: alternating
  max_step: 50
