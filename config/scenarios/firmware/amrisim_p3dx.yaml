description: >
  The Pioneer 3-DX as AMRISim emulates it (bench/amrisim runs it beside the
  real driver): Stage's robot follows the speed the firmware ramps to within
  a packet, so theta1 = theta2 = T0, theta4 = theta6 = 1, theta3 = theta5 = 0;
  firmware limits 0.3 m/s^2 and 100 deg/s^2, the command delay measured
  through RosAria (bench/results/amrisim.md); exact odometry, whose pose
  moves with the speed reported for the same sample (pose_update). The controller
  is told the limits, as nasmc_node is when it reads them from RosAria; the
  delay it estimates.
duration: 100.0
sample_time: 0.1
seed: 31
initial_pose: [0.0, 0.0, 0.0]
trajectory:
  type: pentagon
  size: 2.0
  speed: 0.2
plant:
  theta: [0.1, 0.1, 0.0, 1.0, 0.0, 1.0]
  a: 0.2
  max_accel: [0.3, 1.7453292519943295]
  delay_steps: 2
  pose_update: new_speed  # Stage integrates the pose with the speed it reports for the sample
metrics: {settle_time: 50.0}
controller:
  limits: {max_accel: [0.3, 1.7453292519943295]}
