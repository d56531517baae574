description: A square with its corners blended.
trajectory: {type: square, size: 1.5, speed: 0.3, corner_accel: 0.2}
