domain: x
objects:
	shoe: [shoe]
