# nasmc_node's reference for identify.launch: the identification trajectory
# (include/nasmc/trajectory.h). The launch's arguments override each key.
trajectory:
  type: identification
  size: 2.0          # [m] side of the square about `center` the reference stays in
  center: [0.2, 0.0] # [m]: the control point (a = 0.2 m) of a robot at the origin facing +x
  speed: 0.5         # [m/s] peak path speed
  accel: 0.3         # [m/s^2] peak path acceleration
  turn_rate: 1.745   # [rad/s] peak heading rate
  turn_accel: 1.745  # [rad/s^2] peak heading acceleration
