description: >
  The pentagon on the nominal robot with the firmware at 0.3 m/s^2 and
  1.745 rad/s^2, and twice the inertia terms (theta1, theta2) from 75 s, a
  heavy load put on halfway; the controller is not told the limits.
duration: 150.0
sample_time: 0.1
seed: 26
initial_pose: [-0.2, 0.0, 0.0]
trajectory: {type: pentagon, size: 2.0, speed: 0.2}
plant:
  robot: p2_with_computer
  a: 0.2
  max_accel: [0.3, 1.745]
  load_changes:
    - {time: 75.0, theta_scale: [2.0, 2.0, 1.0, 1.0, 1.0, 1.0]}
metrics: {settle_time: 50.0}
