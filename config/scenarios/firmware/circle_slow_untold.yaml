description: >
  A slow circle (radius 1.6 m at 0.107 m/s, one lap in 94 s) on the Pioneer
  3DX without laser, firmware limited to 0.5 m/s^2 and 1.745 rad/s^2; the
  controller keeps its defaults (1 m/s^2, 5 rad/s^2) and is not told.
duration: 150.0
sample_time: 0.1
seed: 22
initial_pose: [-0.2, 0.0, 0.0]
trajectory:
  type: circle
  radius: 1.6            # [m], centre (0, 1.6): starts at the origin heading +x
  speed: 0.107           # [m/s]
plant:
  robot: p3dx_without_laser
  a: 0.2
  max_accel: [0.5, 1.745]
metrics: {settle_time: 50.0}
