description: >
  pentagon_firmware_p3dx.yaml (0.3 m/s^2, 1.745 rad/s^2, two-sample delay)
  with the controller at its defaults: it must find the limits and the
  delay itself.
duration: 150.0
sample_time: 0.1
seed: 21
initial_pose: [-0.2, 0.0, 0.0]
trajectory: {type: pentagon, size: 2.0, speed: 0.2}
plant:
  robot: p3dx_with_laser
  a: 0.2
  max_accel: [0.3, 1.745]      # firmware TransAccel, RotAccel [m/s^2, rad/s^2]
  delay_steps: 2               # [samples] of 0.1 s
  odometry_noise_std: [0.001, 0.002, 0.002]
metrics: {settle_time: 50.0}
