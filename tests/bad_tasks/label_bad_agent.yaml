labels:
  - {from: 1, to: 2, agent: operator}
