grid: "1 2 3"
