rules:
  max_steps: many
