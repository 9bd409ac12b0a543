name: broken
grid: [
  "1 2"
