labels:
  - {from: 1, to: 20, agent: human}
