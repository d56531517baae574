# State of nasmc_node after one control period, published on ~state.
# Units: m, rad, m/s, rad/s. Two-element arrays are [linear, angular]
# channels; pose_error is [x, y] of the control point.

Header header

# mode: what the node did this period.
uint8 MODE_IDLE = 0          # stopped (~stop, or not started): zero command
uint8 MODE_RUNNING = 1       # control step taken, command sent
uint8 MODE_ODOMETRY_FAULT = 2 # odometry stale/non-finite/backwards: zero command, adaptation frozen
uint8 MODE_WAITING = 3       # no odometry received yet: zero command
uint8 MODE_SUPERVISOR_STOP = 4 # stopped by the tracking supervisor until ~start: zero command,
                             # adaptation frozen; supervisor_trip and stop_reason say why
uint8 mode

# odometry_fault: why the last period was not a control step (MODE_ODOMETRY_FAULT).
uint8 FAULT_NONE = 0
uint8 FAULT_NO_ODOMETRY = 1
uint8 FAULT_STALE = 2        # newest odometry older than ~odom_timeout
uint8 FAULT_NON_FINITE = 3   # newest message carried NaN or Inf
uint8 FAULT_BACKWARDS = 4    # newest message stamped before the previous one
uint8 FAULT_POSE_JUMP = 5    # stopped: the odometry jumped (driver restart?) until ~start
uint8 odometry_fault

# supervisor_trip: what the tracking supervisor last stopped the robot for
# (cleared by ~start); stop_reason is its message, "" when none.
uint8 SUPERVISOR_NONE = 0
uint8 SUPERVISOR_POSITION_ERROR = 1   # beyond ~max_position_error for ~max_error_duration
uint8 SUPERVISOR_MOVING = 2           # moving while commanded zero
uint8 supervisor_trip
string stop_reason

string controller            # nasmc_controller_type_name of the dynamic controller
uint64 step                  # control steps taken since start or ~reset
float64 trajectory_time      # reference clock tau [s]: r_ref is evaluated there. Advances only
                             # while running, by reference_rate T0 per step
float64 reference_rate       # governor: tau advanced by reference_rate T0 after this step
                             # (1 with the governor off; 0 when no step was taken)
float64 reference_lag        # governor: how far tau is behind time [s], >= 0
float64 odometry_age         # now - stamp of the odometry used [s]

float64[2] reference         # r_ref(k) [m]
float64[2] control_point     # measured r(k) [m]
float64[2] pose_error        # r_ref(k) - r(k) [m]
float64 position_error       # |pose_error| [m]
float64[2] speed             # measured x(k) [m/s, rad/s]
float64[2] x_ref             # kinematic controller's speed reference x_ref(k)
float64[2] e                 # e(k) = x(k) - x_ref(k)
float64[2] s                 # sliding surface S(k)
float64[2] u                 # command sent [m/s, rad/s]
float64[2] f_hat
float64[2] g_hat
float64[2] delta_hat
float64 weight_norm_f        # Frobenius norms of W_f, W_g, W_delta
float64 weight_norm_g
float64 weight_norm_delta
# Network weights after the step, as the LCM telemetry's Wf, Wg, Wdelta:
# W_f^T and W_delta^T row-major, channel-major (index 5 i + j: channel i,
# neuron j; nasmc_node checks that the core has 5 neurons), W_g^T's diagonal.
float64[10] w_f
float64[2] w_g
float64[10] w_delta
# The core's nasmc_f_structure and nasmc_adaptation_law codes
# (telemetry_t's F_STRUCTURE_* and ADAPTATION_LAW_*).
uint8 f_structure
uint8 adaptation_law

# Limits. max_accel is what the node applies (the tighter of its own
# setting, the URDF and the driver: ~limits says which); accel_limit is
# what the core uses, lower where it saw the robot accelerate more slowly.
float64[2] max_speed         # [m/s, rad/s]
float64[2] max_accel         # [m/s^2, rad/s^2]
float64[2] accel_limit       # [m/s^2, rad/s^2]
int32 delay_steps            # command delay in effect [samples], fixed or estimated
float64 kinematic_scale      # swing guard: factor on the kinematic gains (3), 1 until x_ref swung
                             # between its speed limits (STATUS_POSE_LOOP_BACKED_OFF)

# status: NASMC_STATUS_* bits of the core (nasmc/controller.h).
uint32 STATUS_INPUT_REJECTED = 1
uint32 STATUS_SPEED_LIMITED = 2
uint32 STATUS_ACCEL_LIMITED = 4
uint32 STATUS_WEIGHTS_PROJECTED = 8
uint32 STATUS_G_CLAMPED = 16
uint32 STATUS_ADAPTATION_FROZEN = 32
uint32 STATUS_REF_LIMITED = 64
uint32 STATUS_OUTPUT_GUARDED = 128
uint32 STATUS_LIMIT_OBSERVED = 256    # accel_limit lowered below max_accel
uint32 STATUS_GOVERNOR_ACTIVE = 512   # the reference clock runs slow or catches up
uint32 STATUS_MODEL_CHANGED = 1024    # the prediction error jumped: the least squares P was widened
uint32 STATUS_POSE_LOOP_BACKED_OFF = 2048 # the swing guard slowed the pose loop: kinematic_scale < 1
uint32 status
