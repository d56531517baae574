description: Waypoints with a pause and a sharp turn, corners blended at 0.12 m/s^2.
duration: 60.0
metrics: {settle_time: 20.0}
seed: 3
trajectory:
  type: waypoints
  points:
    - [0.0, 0.0, 0.0]
    - [5.0, 1.5, 0.0]
    - [9.0, 0.3, 0.6]
    - [12.0, 0.3, 0.6]
    - [13.0, 0.6, 0.6]
  corner_accel: 0.12
plant:
  robot: p3dx_without_laser
  max_accel: [0.3, 1.745]
