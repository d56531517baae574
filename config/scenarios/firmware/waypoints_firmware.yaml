description: >
  The time-stamped square of square_waypoints.yaml (1.5 m at 0.15 m/s with
  a pause) on the Pioneer 2 without on-board computer with the firmware at
  0.3 m/s^2 and 1.745 rad/s^2 and a one-sample delay; the controller is told.
duration: 80.0
sample_time: 0.1
seed: 25
initial_pose: [-0.2, 0.0, 0.0]
trajectory:
  type: waypoints
  points:
    - [0.0, 0.0, 0.0]
    - [10.0, 1.5, 0.0]
    - [20.0, 1.5, 1.5]
    - [25.0, 1.5, 1.5]
    - [35.0, 0.0, 1.5]
    - [45.0, 0.0, 0.0]
    - [55.0, 1.5, 0.0]
    - [65.0, 1.5, 1.5]
plant:
  robot: p2_without_computer
  a: 0.2
  max_accel: [0.3, 1.745]
  delay_steps: 1
metrics: {settle_time: 20.0}
controller:
  limits: {max_accel: [0.3, 1.745]}
  delay_steps: 1
