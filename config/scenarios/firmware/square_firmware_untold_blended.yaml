description: >
  square_firmware_untold with its corners blended at 0.12 m/s^2 (0.4 of the
  firmware's linear limit; trajectory.corner_accel): the same robot,
  firmware and delay, the controller not told; the error is measured
  against the sharp square.
duration: 150.0
sample_time: 0.1
seed: 23
initial_pose: [-0.2, 0.0, 0.0]
trajectory: {type: square, size: 2.0, speed: 0.2, corner_accel: 0.12}
plant:
  robot: p2_with_computer
  a: 0.2
  max_accel: [0.3, 1.745]
  delay_steps: 1
metrics: {settle_time: 50.0}
