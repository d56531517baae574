description: >
  A square of 2 m sides at 0.2 m/s (90 deg corners) on the nominal robot
  with the firmware at 0.3 m/s^2 and 1.745 rad/s^2 and a one-sample command
  delay; the controller is not told.
duration: 150.0
sample_time: 0.1
seed: 23
initial_pose: [-0.2, 0.0, 0.0]
trajectory: {type: square, size: 2.0, speed: 0.2}
plant:
  robot: p2_with_computer
  a: 0.2
  max_accel: [0.3, 1.745]
  delay_steps: 1
metrics: {settle_time: 50.0}
