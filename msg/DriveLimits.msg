# Speed and acceleration limits nasmc_node applies, and where each came
# from. Published latched on ~limits at start-up and whenever a source
# changes. [linear, angular]; units m/s, rad/s, m/s^2, rad/s^2.
# Each applied value is the tightest known of: the node's own setting
# (limits.max_speed / limits.max_accel), the URDF's wheel joint limits
# (speed), and the driver (RosAria's dynamic_reconfigure trans_accel,
# trans_decel, rot_accel, rot_decel; p2os's max_* parameters). The core has
# one acceleration limit per channel, so the driver's acceleration and
# deceleration both bound it. 0 = that source does not say.

Header header

float64[2] max_speed
float64[2] max_accel
string[2] max_speed_source    # "own setting", the URDF parameter, or the driver's topic / parameter
string[2] max_accel_source

float64[2] own_max_speed
float64[2] own_max_accel
float64[2] urdf_max_speed
float64[2] driver_max_speed
float64[2] driver_accel
float64[2] driver_decel
string driver                 # rosaria, p2os or none
string driver_namespace       # resolved, e.g. /RosAria
bool driver_heard             # the driver's limits have been read at least once
