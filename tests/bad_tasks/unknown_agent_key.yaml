rewards:
  idle: {robot: -5, humna: -5}
