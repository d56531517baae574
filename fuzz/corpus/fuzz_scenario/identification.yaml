description: >
  Data for nasmc_identify: the identification trajectory (a Lissajous path
  exciting both speed channels, inside a 2 m square, within 0.5 m/s,
  0.3 m/s^2, 1.745 rad/s and 1.745 rad/s^2) on the Pioneer 2 with on-board
  computer, with light process and odometry noise. Run it with
  `nasmc_sim --scenario FILE --controller nasmc --csv OUT.csv`, then
  `nasmc_identify OUT.csv`.
duration: 300.0
sample_time: 0.1
seed: 3
initial_pose: [0.0, 0.0, 0.0]
trajectory:
  type: identification
  size: 2.0          # side of the square the reference stays in [m]
  center: [0.2, 0.0] # of the square [m]: where the control point starts
  speed: 0.5         # peak path speed [m/s]
  accel: 0.3         # peak path acceleration [m/s^2]
  turn_rate: 1.745   # peak heading rate [rad/s]
  turn_accel: 1.745  # peak heading acceleration [rad/s^2]
plant:
  robot: p2_with_computer
  a: 0.2
  speed_noise_std: [0.0005, 0.001]            # delta_x noise [m/s, rad/s]
  odometry_noise_std: [0.0005, 0.001, 0.0005] # [m, rad, m/s and rad/s]
metrics:
  settle_time: 20.0
