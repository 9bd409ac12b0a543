name: typo
rewrds:
  idle: {robot: -5, human: -5}
