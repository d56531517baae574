# nasmc controller settings: the defaults of nasmc_settings_default(), key
# by key. Every key is optional in a file that overrides these (a scenario's
# `controller:` section, a rosparam namespace). Symbols and equation numbers
# refer to the paper; units in brackets. A scalar given for a two-channel
# key [linear, angular] applies to both channels.

controller: nasmc          # nasmc | smc | pid | kinematic | oracle | adaptive
sample_time: 0.1           # T0 [s], (1)-(2); Pioneer packets come at 10 Hz
design_sample_time: 0.1    # [s]: the sample time that kinematic.gain, .saturation, .design_gain,
                           # sliding.far_g_floor and projection.g_min are for (each a share of an
                           # error or a gap per sample, as g = T0/theta1 is). At another sample_time
                           # the core uses them times sample_time / design_sample_time (the gain at
                           # most 1): the same rates in 1/s and m/s. Set it to sample_time to take
                           # them as written
control_point_offset: 0.2  # a [m], control point ahead of the wheel axle, (1)

kinematic:                 # eq. (3), per-sample law r~ <- r~ - b tanh(k r~/b)
  gain: [0.15, 0.15]       # k_x, k_y [-], in (0, 1]; 0.15 closes 15 % of the error per sample
                           # (chosen on the sweep's tuning seed 1: bench/results/sweep.md)
  saturation: [0.05, 0.05] # b_x, b_y [m]: at most 5 cm of correction per sample (0.5 m/s)
  design_accel: [1.0, 5.0] # [m/s^2, rad/s^2]: the accelerations gain and saturation are for. With a
                           # lower limit in effect (told or observed) both scale by sqrt(min ratio):
                           # at a Pioneer's 0.3 m/s^2 and 1.745 rad/s^2, 0.55 of the values above
  design_gain: 0.2         # [-]: the speed loop's g = T0/theta1 they are for (the NA-SMC's g_hat, the
                           # model g of the others): a slower robot (theta1 > 0.5 s, a heavy load)
                           # scales them by sqrt(g / 0.2) as well (chosen on the sweep's seed 1)
  preview_gain: 0.5        # [-], in [0, 2], 0 = off: where the reference's velocity jumps by more in
                           # one sample than the robot can follow (a corner, a stop), (3) looks
                           # L = round(gain jump / step) samples further on, step = min(limit T0,
                           # g (max_speed - |x|)) (a heavy robot, g small, with its command at max_speed
                           # closes only g of that gap a sample; at most the samples given beyond the
                           # delay), at the pose the robot reaches holding its
                           # predicted speeds: the turn starts before the corner; smooth paths keep L = 0.
                           # Chosen among 0, 0.3, 0.5, 0.7, 1.0 on the sweep's seeds 1, 3, 4: the NA-SMC's
                           # limit cycles fall by 39-44 %, fewest runs above 1.5x (README, "Corner preview")
  swing_backoff: 0.7       # [-], in (0, 1], 1 = off: the swing guard. When x_ref of either channel goes from
                           # one speed limit to the other and back, the return within 3 s of leaving, with
                           # the position error not shrinking (a pose loop faster than the robot: a firmware
                           # limit or a delay it was not told), gain and saturation above are multiplied by
                           # this, and stay so until a reset or new limits. Not in the first 10 s (the approach)
  swing_floor: 0.5         # [-], in (0, 1]: never below this share of their values. Both chosen on the
                           # sweep's tuning seeds and bench/beyond_ranges --seed 1 (README, "Swing guard")

limits:                    # applied to x_ref and to the command u
  max_speed: [0.75, 1.745] # [m/s, rad/s]: 0.75 m/s, 100 deg/s
  max_accel: [1.0, 5.0]    # [m/s^2, rad/s^2]: per-sample rate limit max_accel*T0. The node takes
                           # the tighter of this, the URDF's and the driver's (RosAria trans_accel ...)
  detect: true             # lower the limit in effect when the robot is seen accelerating more
                           # slowly than this (a firmware limit nobody told the controller)
  detect_floor: [0.15, 1.5] # [m/s^2, rad/s^2]: never below this (nor 0.185 max_accel; a lag run
                           # alone not below 0.3 max_accel): a heavily loaded, sluggish robot can
                           # look like a low firmware limit. Pioneer firmware is commonly at
                           # 0.3 m/s^2 and 100 deg/s^2; 0.2 m/s^2 is found

delay_steps: auto          # command delay of the robot [samples]: auto (estimated online from the lag
                           # between commands and measured speeds) or a whole number 0..4

governor:                  # reference governor: slows the reference's clock when the robot cannot
                           # keep up (saturated commands, growing error), catches up afterwards.
                           # Off by default: on the sweep (bench/results/sweep.md) the lag it builds
                           # costs more against the time-stamped reference than the corners it eases
  enabled: false
  min_rate: 0.5            # slowest clock rate [-], in [0.05, 1]
  max_rate: 1.25           # catch-up rate [-], in [1, 4]
  max_lag: 2.0             # the clock is never more than this behind time [s]

sliding:                   # surface (6)-(7) and reaching law (11)
  lambda: [1.66, 1.66]     # lambda_i [1/s], integral weight of S; rho = lambda T0 - 1
  alpha: [2.0, 2.0]        # alpha_i [1/s] of A; the code takes alpha T0 <= 1 (the paper's |alpha| <= 1
                           # with T0 = 1); with the robust term S(k+1) ~ (1 - alpha T0 -
                           # kappa sqrt(1 + 2 alpha T0)) S(k) = 0.68 S(k) here: slow enough for a
                           # delay of 3 samples and firmware ramps (chosen on the sweep's seed 1)
  alpha_near_gain: 2.5     # [-], >= 1: alpha near S = 0 is up to this many times alpha (alpha T0 at
                           # most 1; with a delay of d, at most half of 2 sin(pi/(2(2d+1))) per
                           # sample): a load step is met within a few samples, while a corner's
                           # large S keeps alpha. 1 = alpha everywhere (chosen on the sweep's
                           # seeds; README, "Faster near the surface")
  alpha_near_width: [0.03, 0.03] # [m/s, rad/s]: |S| at which half of that extra rate is left
  far_g_floor: [0.3, 0.3]  # [-], >= 0: far from S = 0 the command divides the speed change it asks for
                           # by g_hat raised towards this (a robot closing less than 30 % of its gap
                           # per sample is pushed as if it closed 30 %), so a heavy robot at a corner
                           # is not sent 1/g_hat times the change, into its limits. 0 = off. The
                           # linear floor waits until the limit detector has put the linear limit to
                           # the test (a ramp followed, or the limit lowered or raised): a softer push
                           # hides a firmware limit (chosen on the sweep's seed 1)
  far_g_max_ratio: [3.0, 0.0] # [-], 0 or >= 1: that floor is at most this many times g_hat (0 = no
                           # cap): a loaded robot at g_hat 0.05 pushed as if at 0.3 closes S too
                           # slowly on the linear channel; 3 was chosen among 1.5, 2, 2.5, 3, 4 and
                           # none on the sweep's seeds 1, 3, 4 (the cap on the angular channel lost)
  far_width: [0.1, 0.1]    # [m/s, rad/s]: |S| at which half of that floor is in effect
  eta: [0.01, 0.01]        # eta_i [m/s^2, rad/s^2]: eta T0 sign(S) term
  boundary_layer: [0.0, 0.0] # [m/s, rad/s]; 0 = sign(S) as in the paper, > 0 = S/phi saturated

robust:                    # u_Delta = -Delta sign(S) of (46)
  enabled: true
  alpha0: 0.001            # alpha_0 of (41) [m/s]: bound on the one-step residual of (27)
  gain: 0.1                # kappa_Delta in (0, 1]: Delta of (46) times this. 1 = as printed, which
                           # makes S overshoot zero every sample (S(k+1) ~ -0.38 S(k) at alpha T0 = 0.2):
                           # with a one-sample command delay that oscillates (bench/results/tracking.md)
  max: [0.05, 0.05]        # cap on Delta_i [m/s, rad/s]

adaptation:                # (17)-(19), (28)-(30)
  f_structure: relative    # relative (default): f_hat = (1 - g_hat) x(k) + Wf^T phi, so g_hat multiplies
                           # v - x: the speed relaxes towards the applied command v, and the fit no longer
                           # trades g_hat for the x-dependence of Wf^T phi. increment: f_hat = x(k) + Wf^T phi;
                           # plain: f_hat = Wf^T phi as printed
  law: rls                 # how Wf and g_hat learn. rls: least squares fit of x(k) on
                           # [phi(x_bar(k-1)), u(k-1)] from the one-step prediction error (not in the
                           # paper; include/nasmc/controller.h step 4). gradient: (28)-(29) as printed.
                           # Wdelta follows (30) under both.
  signal: surface          # what drives the gradient laws: surface: S_i(k) as printed; prediction: x(k) - x_hat(k)
  gamma_f: 0.2             # gamma_1 [-] of (28), law gradient only
  gamma_g: 0.5             # gamma_2 [(m/s)^-2] of (29), law gradient only
  gamma_delta: 0.0001      # gamma_3 [-] of (30). Small: with f and g fitted, little is left for Wdelta
  g_init: [1.0, 1.0]       # g_hat(0) [-]: with f_structure relative, the share of the gap v - x the
                           # speed closes in a sample; 1 (all of it) is above any Pioneer's T0/theta1
                           # (0.19-0.73), so the first commands are gentle and the rollout across the
                           # delay never overshoots the command; the fit brings it down within seconds
  rls_forgetting: 0.99     # mu in [0.5, 1]: weight of a sample 1 s old is mu^10 = 0.90, 10 s old 0.37; a load
                           # step is taken by the change detector below
  rls_initial_covariance: 27.0 # P(0) = p0 I [-]
  rls_max_trace: 1100.0    # cap on trace(P) [-], >= 6 p0: no covariance windup while nothing excites
  rls_change_threshold: [4.0, 4.0] # [-], 0 (off) or >= 1: an a priori error above this many times its
                           # running spread (a load step) widens P along the regressor, so the fit's
                           # prediction error is back at its level 2 s after it, not 24 s (seed 1 case
                           # 234), and puts g_hat's own variance back to at least p0, so the next corners
                           # teach the new g_hat (seed 1 case 56: within 5 % of the robot's 10 s after
                           # the step, 32-58 % without); status model_changed
  rls_change_covariance: 0.3 # q^T P q after that widening [-]: the sample moves the fit 0.3/(mu + 0.3)
                           # of the way
  rls_change_max_delay: 2  # [samples]: no widening while an estimated delay (delay_steps: auto) is longer:
                           # at 3 and 4 the estimate itself is the least sure, and widening there lost on
                           # the sweep. A delay the controller is told is trusted at any length (README,
                           # "A robot that changed")
  leakage: 1.0e-5          # sigma in [0, 0.1]: Wf, Wdelta *= 1 - sigma after each update. The wide
                           # Gaussians are nearly collinear, so noise walks the weights along combinations
                           # that leave f_hat unchanged; this stops the walk (test_soak, 10^7 steps)
  weight_init_std: 0.01    # std of the seeded random initial Wf, Wdelta [m/s]
  seed: 1                  # seed of that initialisation

projection:                # compact set chi_W of Sec. 4.3
  bound_f: 50.0            # sigma_f: ||Wf_i|| <= bound_f [m/s]; the fit of near-collinear features uses
                           # weights up to ~17 of opposite signs (f_hat itself stays small): 5 biased it
  bound_delta: 1.0         # sigma_delta: ||Wdelta_i|| <= bound_delta [m/s]
  g_min: 0.05              # g_hat_i >= g_min > 0 keeps the sign of g and u bounded; below the slowest
                           # robot's T0/theta1 (Pioneer 3DX without laser at 2.5x load: 0.075)
  g_max: 1.0               # g_hat_i <= g_max: a speed that closes more than the whole gap to the command
                           # in one sample would overshoot it; no velocity-controlled robot does

# RBF layers (14): phi over x_bar = [x(k), x(k-1), x_ref(k+1), u(k-1)],
# psi over S_bar = [S(k), S(k-1), x_ref(k+1), u(k-1)]; inputs are divided
# by `scale`, then compared with 5 centres (rows of 8) of width sigma_j.
rbf_f:
  scale: [0.75, 1.745, 0.75, 1.745, 0.75, 1.745, 22.5, 52.35] # [m/s, rad/s, ...]: speed ranges;
                           # u(k-1) on 30x its range, so phi hardly moves with the command and the fit
                           # gives the response to it to g_hat (with u(k-1) on its range, g_hat and f_hat
                           # trade for each other, and under a command delay g_hat ends 17-26 % low)
  centres:                 # scaled units: rest, then full reverse/forward on the linear inputs and on
                           # the angular ones, so linear and angular motion move phi independently
    - [ 0.0,  0.0,  0.0,  0.0,  0.0,  0.0,  0.0,  0.0]
    - [-1.0,  0.0, -1.0,  0.0, -1.0,  0.0, -1.0,  0.0]
    - [ 1.0,  0.0,  1.0,  0.0,  1.0,  0.0,  1.0,  0.0]
    - [ 0.0, -1.0,  0.0, -1.0,  0.0, -1.0,  0.0, -1.0]
    - [ 0.0,  1.0,  0.0,  1.0,  0.0,  1.0,  0.0,  1.0]
  width: [3.0, 3.0, 3.0, 3.0, 3.0] # sigma_j [scaled]: wide, phi is smooth over the operating range
rbf_delta:
  scale: [0.1, 0.3, 0.1, 0.3, 0.75, 1.745, 0.75, 1.745] # S [m/s, rad/s], then speeds
  centres:
    - [-1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0]
    - [-0.5, -0.5, -0.5, -0.5, -0.5, -0.5, -0.5, -0.5]
    - [ 0.0,  0.0,  0.0,  0.0,  0.0,  0.0,  0.0,  0.0]
    - [ 0.5,  0.5,  0.5,  0.5,  0.5,  0.5,  0.5,  0.5]
    - [ 1.0,  1.0,  1.0,  1.0,  1.0,  1.0,  1.0,  1.0]
  width: [2.0, 2.0, 2.0, 2.0, 2.0]

pid:                       # u = x_ref + kp e_p + ki sum(e_p T0) + kd de_p/T0, e_p = x_ref - x
  # IMC tuning on the nominal linearised robot (Pioneer 2 with on-board
  # computer): channel th_a dx/dt = -th_b x + u, closed-loop time constant
  # tau_c = 0.3 s (3 samples): kp = th_a/tau_c, ki = th_b/tau_c.
  kp: [1.0123333, 0.92266667] # th1/0.3, th2/0.3 [-]
  ki: [3.2783333, 3.575]      # th4/0.3, th6/0.3 [1/s]
  kd: [0.0, 0.0]              # [s]: off, a first-order channel needs no D and it amplifies odometry noise

# Robots by name are the sets identified by De La Cruz and Carelli (2008) and Martins et al.
# (2008); theta: [th1 .. th6] in [s, s, s m/rad^2, -, s/m, -] gives any other.
nominal:                   # the nominal robot: smc's f and g of (2); pid, kinematic and smc predict
  robot: p2_with_computer  # across the command delay with it. Or theta: [th1 .. th6]

oracle:                    # eq. (13) plus (46) with the true f and g (simulation keeps it current)
  robot: p2_with_computer  # or theta: [th1 .. th6]

adaptive:                  # Martins et al. (2008) adaptive dynamic compensation
  robot: p2_with_computer  # theta_hat(0): the nominal robot (this peer needs a prior model)
  k: [4.0, 4.0]            # K [1/s] of sigma = dv_c/dt + K (v_c - v)
  gamma: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0] # Gamma_a diagonal; tuned on the pentagons for this peer's best
  leak: [0.001, 0.001, 0.001, 0.001, 0.001, 0.001] # L diagonal (sigma-modification): more leaves a steady offset
