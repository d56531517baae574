description: >
  The figure eight of lemniscate.yaml (half-width 1.5 m, 0.3 m/s mean path
  speed) with the firmware at 0.5 m/s^2 and 1.745 rad/s^2 and a two-sample
  command delay; the controller is told both.
duration: 150.0
sample_time: 0.1
seed: 24
initial_pose: [-0.1414, -0.1414, 0.7854]  # base behind the start, facing the first lobe
trajectory:
  type: lemniscate
  size: 1.5              # half-width [m]
  speed: 0.3             # mean path speed [m/s]; sets the period
plant:
  robot: p3dx_second_id
  a: 0.2
  max_accel: [0.5, 1.745]
  delay_steps: 2
  speed_noise_std: [0.001, 0.003]
metrics: {settle_time: 50.0}
controller:
  limits: {max_accel: [0.5, 1.745]}
  delay_steps: 2
