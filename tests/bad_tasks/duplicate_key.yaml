name: a
rules: {max_steps: 10}
name: b
