name: tabs
	grid: x
