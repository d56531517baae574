# nasmc_node parameters other than the controller settings (those are in
# config/nasmc.yaml, loaded into the same private namespace). Every key is
# optional; the value shown is the default.

# --- Timing and safety -----------------------------------------------------
odom_timeout: 0.3          # [s] odometry older than this (ROS time - header stamp) is stale:
                           # zero command, adaptation frozen until fresh odometry returns
trigger: timer             # timer: a ros::Timer at T0 (ROS time, so /clock under use_sim_time)
                           #   steps on the freshest odometry; odometry: step when an odometry
                           #   message arrives (at most one step per T0/2), the timer then only
                           #   watches for stale odometry. Lower latency when odometry comes at T0.
autostart: true            # run from start-up; false: zero command until ~start is called
on_odometry_reset: stop    # a pose jump in the odometry (a restarted driver starts over at the
                           #   origin): the new odometry frame is mapped onto the old one either
                           #   way, so the reference keeps its place relative to the robot;
                           #   stop: zero command, ~state FAULT_POSE_JUMP, ERROR, until ~start;
                           #   reanchor: a WARN, and tracking goes on. ~state, the travelled path
                           #   and telemetry are in the old frame from then on
odometry_jump_distance: 0.3 # [m] a jump: consecutive poses farther apart than this plus what the
                           #   last measured speed covers over their gap (at most 1 s)
odometry_jump_angle: 0.5   # [rad] likewise for the heading
report_period: 0.0         # [s] wall period of the timing report (loop period, lateness,
                           #   odometry-to-command latency); 0 = only at shutdown

# --- Tracking supervisor -----------------------------------------------------
# A trip stops the robot: zero command, no step (adaptation frozen), ~state
# MODE_SUPERVISOR_STOP with supervisor_trip and stop_reason, an ERROR, the
# "tracking" diagnostic at ERROR; until ~start. After ~start the robot may
# come back from where it stopped: until it is within max_position_error
# again, the bound is its error at the start plus max_position_error.
max_position_error: 0.5    # [m] control point to reference ...
max_error_duration: 1.0    # [s] ... for longer than this: stop. Also how long a robot sent zero
                           #   may move beyond max_idle_speed
max_idle_speed: [0.05, 0.2] # [m/s, rad/s] measured speed beyond which a robot sent zero is moving
                           #   (pushed, on a slope, a driver ignoring commands)
stop_allowance: 0.5        # [s] a robot sent zero may still move this long (command delay), plus
                           #   the time to brake from its speed at the acceleration limit

# --- Diagnostics (/diagnostics, REP 107; hardware_id = the driver's namespace) ---
diagnostic_period: 1.0     # [s] ROS time between reports (diagnostic_updater)
diagnostics:
  rate_tolerance: 0.2      # "odometry rate": WARN outside 1/T0 (1 +- this), ERROR with none
  rate_window: 5           #   reports the rate is averaged over
                           # "odometry age": ERROR for a stamp older than odom_timeout or more
                           #   than 0.1 s in the future, WARN when none came
  position_error_warn: 0.25 # [m] "tracking": WARN beyond; ERROR when the supervisor stopped
  saturation_window: 10.0  # [s] "command saturation": share of the steps in this window whose
  saturation_warn: 0.5     #   command was clipped to a speed or acceleration limit: WARN at,
  saturation_error: 0.9    #   ERROR at
  delay_warn: 3            # [samples] "command delay": WARN at this delay or more
                           # "limits": WARN when the robot accelerates more slowly than the
                           #   limits in effect (the core's observed limit)
  g_margin_warn: 0.05      # "adaptation": WARN when g_hat is within this share of
                           #   [g_min, g_max] of g_min (collapsed: a robot slower than assumed),
  weight_bound_warn: 0.95  #   a weight row's norm at this share of its projection bound,
  covariance_warn: 1.01    #   or trace(P) at this share of rls_max_trace (the trace sits at the
                           #   cap whenever the path excites little, so 1.01 = only beyond it)
                           # "telemetry": WARN when samples were dropped since the last report,
                           #   ERROR when it cannot send

# --- Reference -------------------------------------------------------------
trajectory:                # same keys as a scenario's `trajectory:` (config/scenarios/*.yaml)
  type: pentagon           # pentagon | circle | square | lemniscate | waypoints | identification
                           # (identification: also accel, turn_rate, turn_accel, center; config/identify.yaml)
  size: 2.0                # polygon side / lemniscate half-width [m]
  speed: 0.2               # path speed [m/s]
  start: [0.0, 0.0]        # polygon start [m]
  heading: 0.0             # polygon first side [rad]
  corner_accel: 0.0        # [m/s^2] polygons, waypoints (and reference paths): each corner is
                           #   blended by a ramp of the path's velocity at this acceleration of
                           #   the control point, rejoining the sharp path on time; 0 = sharp.
                           #   About 0.4 of the firmware's TransAccel (README, "Corner blending")
# A nav_msgs/Path on `reference_trajectory` replaces it at run time; its pose
# stamps are the time law (relative to the first pose), at most 256 poses.
reference_path_duration: 100.0 # [s] of the generator drawn on ~reference_path for RViz
travelled_path_stride: 5   # [steps] one pose of ~travelled_path every this many steps
travelled_path_max: 2000   # [poses] oldest dropped beyond this (1000 s at the stride of 5 steps);
                           #   allocated at start, and each publish serializes all of them

# --- Weights -----------------------------------------------------------------
weights_file: ""           # target of ~save_weights; "" = $ROS_HOME/nasmc_weights.txt
                           #   (~/.ros/nasmc_weights.txt)
initial_weights_file: ""   # loaded at start-up and on ~reset; "" = the seeded initial weights.
                           #   A missing or damaged file stops the node with an error.

# --- Robot geometry ------------------------------------------------------------
use_robot_description: true        # read the URDF; false: the values below
robot_description_param: robot_description # [name] relative to the node's namespace
base_frame: base_link              # URDF link odometry refers to
left_wheel_joint: left_wheel_joint # URDF drive wheel joints
right_wheel_joint: right_wheel_joint
# Used only without a URDF (a warning says so):
wheel_radius: 0.0825       # [m] Pioneer 2DX
track_width: 0.33          # [m]
wheel_max_speed: 0.0       # [rad/s] 0 = no limit from the wheels
axle_offset_x: 0.0         # [m] axle midpoint in base_frame
axle_offset_y: 0.0         # [m]

# --- Driver --------------------------------------------------------------------
enable_motors_service: ""  # e.g. RosAria/enable_motors (std_srvs/Empty), called once at start
enable_motors_wait: 5.0    # [s] wait for that service before giving up with a warning
# The limits applied are, per channel, the tightest of limits.max_speed / limits.max_accel
# (the "own" ones, also what dynamic_reconfigure edits), the URDF's wheel limits and the
# driver's; an acceleration limit takes the driver's acceleration and deceleration both.
# Published latched on ~limits (nasmc/DriveLimits) with the source of each.
driver: rosaria            # whose limits to read, asynchronously: rosaria (dynamic_reconfigure
                           #   <driver_namespace>/parameter_descriptions dflt and parameter_updates:
                           #   trans_accel, trans_decel, rot_accel, rot_decel; 0 = the robot's own),
                           #   p2os (parameters max_xspeed, max_yawspeed, max_xaccel, max_yawaccel,
                           #   max_xdecel, max_yawdecel under <driver_namespace>; 0 = unknown) or none
driver_namespace: ""       # the driver node's namespace, relative to this node's namespace;
                           #   "" = RosAria (rosaria) or p2os (p2os)
driver_limits_wait: 5.0    # [s] wall; if the driver has given no limits by then, an INFO says the
                           #   own ones stay (they are still taken whenever they come)

# --- Telemetry (built when the nasmc_telemetry library is) ----------------------
telemetry: false           # publish every step on LCM
lcm_url: "udpm://239.255.76.67:7667?ttl=0"
# lcm_channel: NASMC_TELEMETRY_<NAMESPACE> by default (NASMC_TELEMETRY without one)
