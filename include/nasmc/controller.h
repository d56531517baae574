/*
 * nasmc/controller.h - the cascade controller: kinematic controller (3)
 * followed by a dynamic controller chosen by nasmc_settings.type:
 *
 *   NASMC_NASMC     neuro-adaptive sliding mode control, eqs. (6)-(19),
 *                   (28)-(30), (46): the paper's controller
 *   NASMC_SMC       the same law without learning, with the nominal
 *                   robot's f and g (nominal_theta)
 *   NASMC_PID       a discrete PID on each speed channel
 *   NASMC_KINEMATIC x_ref sent to the robot as it is
 *   NASMC_ORACLE    eq. (13) with the true plant's f and g, plus the robust
 *                   term (46) when enabled: it differs from the NA-SMC only
 *                   in knowing f and g (and assuming delta = 0)
 *   NASMC_ADAPTIVE  adaptive dynamic compensation (Martins et al. 2008)
 *
 * Legend: code name -> paper symbol (equation), unit.
 *   t0                       T0, sample time (1)-(2) [s]
 *   a                        a, control point offset (1) [m]
 *   kinematic.gain           k_x, k_y (3) [-]
 *   kinematic.saturation     b_x, b_y (3) [m]
 *   out.x_ref                x_ref(k) = (x1ref^k, x2ref^k) (3),(5) [m/s, rad/s]
 *   out.x_ref_next           x_ref(k+1), from the pose predicted by (1)
 *   out.e                    e(k) = x(k) - x_ref(k) (5)
 *   lambda                   lambda_i (6); rho = diag(lambda_i T0 - 1) (7)
 *   out.s                    S(k) = e(k) + lambda sum_{i<k} e(i) T0 (6)
 *   alpha                    alpha_i, diagonal of A (11), 0 < alpha_i T0 <= 1
 *   eta                      eta_i (11) [m/s^2, rad/s^2]: eta T0 sign(S)
 *   rbf                      phi(x_bar), psi(S_bar) (14), m = 5 neurons
 *   state.w_f                W_f^T (17), 2 x m
 *   state.w_g                diag of W_g^T = g_hat (18); off-diagonals of
 *                            g are zero in (4), so only the diagonal is kept
 *   state.w_delta            W_delta^T (19), 2 x m
 *   gamma_f/g/delta          gamma_1, gamma_2, gamma_3 (28)-(30)
 *   bound_f, bound_delta     sigma_f, sigma_delta: ||W_fi||, ||W_deltai||
 *                            bounds of the compact set chi_W (Sec. 4.3)
 *   g_min, g_max             g_hat_i in [g_min, g_max]: sigma_g, sign kept
 *   robust_alpha0            alpha_0 of (41) [m/s]: designer's bound on the
 *                            one-step residual of (27)
 *   robust_gain              kappa_Delta: u_Delta = -kappa_Delta Delta sign(S),
 *                            Delta of (46); 1 = as printed
 *   rls_forgetting           mu, forgetting factor of the least squares
 *                            law (not in the paper; see step 4)
 *   rls_initial_covariance,  P_i(0) = p0 I and the cap on trace(P_i)
 *   rls_max_trace
 *   leakage                  sigma of the sigma-modification (not in the
 *                            paper): W_f, W_delta shrink by 1 - sigma per
 *                            update, so directions nothing excites do not
 *                            drift
 *   out.u_delta              u_Delta = -Delta sign(S) (16),(46)
 *   out.u                    u(k) (16), the speed command [m/s, rad/s]
 *   out.f_hat, g_hat,        f_hat (17), g_hat (18), delta_hat (19)
 *   delta_hat
 *
 * Causal order of one NA-SMC step k (all inside nasmc_controller_step):
 *  0. The firmware model (see "What the robot applied" below) takes x(k):
 *     the limit detector and the delay estimate update, and the sample is
 *     judged fit to teach each channel or not.
 *  1-2. With a command delay d, u(k) meets the robot at k+d: the speeds
 *     x_hat(k+1..k+d) are rolled out from the measured x(k) with the
 *     controller's own model and the commands in flight v(k..k+d-1), the
 *     pose with (1) (no slip); x_ref(k+d) from (3) at the predicted pose
 *     with r_ref(k+d), r_ref(k+d+1), and x_ref(k+d+1) one sample on
 *     (nasmc_input.ref carries r_ref up to k+d+2; beyond ref_count it is
 *     extrapolated). With d = 0 this is (3) at the measured pose and at the
 *     pose (1) predicts. out.x_ref and out.e are those of k+d; out.pose_error
 *     is the measured r~(k).
 *  3. e = x_hat(k+d) - x_ref(k+d) (5) and S (6) from the integral of e.
 *  4. Adaptation in practical form: the first measurement that shows the
 *     effect of v(k-1), the command the firmware applied in k-1 -> k, is
 *     x(k), so every update uses the regressors of step k-1 (measured, not
 *     predicted). The error signal s_i(k) is S_i(k) as printed, or with
 *     adaptation_signal = NASMC_ADAPT_PREDICTION the one-step prediction
 *     error r_i(k) = x_i(k) - x_hat_i(k), x_hat(k) = f_hat + g_hat v(k-1) +
 *     delta_hat of step k-1: by (27) r is the approximation error alone,
 *     without the designed decay of S and the jumps of x_ref at corners.
 *     adaptation_law = NASMC_LAW_GRADIENT, (28)-(30):
 *       W_fi     += gamma_1 s_i(k) phi(x_bar(k-1))
 *       g_hat_i  += gamma_2 s_i(k) q_g
 *       W_deltai += gamma_3 s_i(k) psi(S_bar(k-1))
 *     adaptation_law = NASMC_LAW_RLS (default): [W_fi, g_hat_i] is the
 *     exponentially weighted least squares fit of x_i(k) on the regressor
 *     q = [phi(x_bar(k-1)), q_g], updated from r_i(k):
 *       K = P q / (mu + q^T P q),  [W_fi, g_hat_i] += K r_i(k),
 *       P = (P - K q^T P) / mu,    trace(P) capped at rls_max_trace,
 *     and W_deltai by (30) as above. q_g = v_i(k-1), or v_i(k-1) - x_i(k-1)
 *     with f_structure = NASMC_F_RELATIVE (default). The gradient law
 *     moves the weights along one regressor at a time, so with the strongly
 *     correlated Gaussian features it learns f and g slowly and trades one
 *     for the other; least squares decorrelates them and needs no step
 *     size. The Lyapunov argument (31)-(48) covers the gradient law only.
 *     Then W_fi, W_deltai *= 1 - leakage, and projection onto chi_W.
 *     The five wide Gaussians are nearly collinear over the operating
 *     range, so the fit needs large weights of opposite signs, and noise
 *     walks the weights along the combinations that leave f_hat unchanged;
 *     the leakage stops that walk (10^7-step soak).
 *  5. Regressors of step k+d: x_bar = [x_hat(k+d), x_hat(k+d-1),
 *     x_ref(k+d+1), v(k+d-1)], S_bar = [S, S(-1), x_ref(k+d+1), v(k+d-1)]
 *     (the applied command of the previous sample in place of the printed
 *     u(k), which does not exist yet).
 *  6. Control law (16) with (17)-(19) and u_Delta of (46) times
 *     kappa_Delta: at kappa_Delta = 1, Delta ~ |S| sqrt(1 + 2 alpha T0)
 *     makes S overshoot zero every sample (S(k+1) ~ -0.38 S(k) at
 *     alpha T0 = 0.2), which a command delay or the rate limit turns into
 *     an oscillation.
 *  7. Limits: rate from v(k+d-1), the command the firmware will be at when
 *     u(k) arrives, at the limit in effect; rate from u(k-1) as sent at the
 *     configured max_accel (a hard bound on the commands themselves; after
 *     a stop, from zero); magnitude (max_speed). A clipped channel does not
 *     integrate e (anti-windup), nor does one whose robot lags the model.
 *  8. Reference governor (governor_enabled): when commands are clipped
 *     while the pose error grows (and exceeds 3 cm) for 3 samples, the rate
 *     of the reference clock drops by 0.1 a sample towards governor_min_rate;
 *     afterwards it rises to governor_max_rate until the lag is made up. The
 *     lag stays in [0, governor_max_lag]; the caller evaluates r_ref at
 *     t - out.reference_lag, spaced out.reference_rate T0.
 *
 * What the robot applied (the firmware model, firmware.c). The firmware
 * applies v(k) = u(k-d), rate limited from v(k-1) at the acceleration
 * limit in effect and clipped to max_speed; the core keeps the commands in
 * flight and v, and uses v wherever the paper has u: in the regressors,
 * the one-step prediction, both laws and the rollout across the delay.
 * Samples that teach nothing (learn = 0 for the channel):
 *  - the first NASMC_DETECT_WINDOW + 1 after reset, before the limit
 *    detector can judge a sample;
 *  - two after the model's firmware clamped a command (v != u(k-d): the
 *    model's limit may be the wrong one);
 *  - d + 2 after a rejected input (its zero goes to the firmware like any
 *    command, which ramps down to it at its limit) and 11 after
 *    nasmc_controller_notify_stopped (the robot was sent zero for an
 *    unknown time: the model restarts from the measured speed);
 *  - d + 2 after the delay estimate changed;
 *  - those in which the robot lags the model: the model's applied command
 *    ramps at half the limit or more over NASMC_DETECT_WINDOW samples while
 *    the measured speed moves 1.6 times slower with a flat acceleration (a
 *    firmware ramp; a first-order lag's acceleration grows towards the
 *    command's), or moves the other way.
 * Such samples do not wind up S either (anti-windup, step 7).
 * Limits it was not told (detect_limits): five lagging samples in a row
 * lower the limit in effect to 1.15 times the fastest acceleration seen in
 * them (never below detect_floor nor 0.3 max_accel), set
 * NASMC_STATUS_LIMIT_OBSERVED and
 * restart the model's applied command from the measured speed; five
 * samples in which the robot follows a ramp at the limit in effect (0.9 of
 * it or more) raise it by 10 %, up to max_accel.
 * Delay (delay_steps = NASMC_DELAY_AUTO): every candidate j = 0..4 keeps
 * its own firmware model v_j and fits dx = b_j (v_j(k-1) - x(k-1)) by
 * scalar least squares (forgetting 0.99); the candidate with the smallest
 * a priori errors, 1.5 times smaller than the current one's for 30 samples
 * in a row (samples in which the robot lags do not count), moves the
 * estimate one sample towards it. It starts at 1 (a Pioneer's command
 * takes effect one or two packets later).
 * Kinematic gains: with a limit in effect below kinematic_design_accel,
 * or a robot slower than kinematic_design_gain (the controller's g_hat or
 * model g per channel), gain and saturation of (3) scale by sqrt(smallest
 * ratio).
 *
 * Baseline details. Every controller gets the same firmware model, delay
 * predictor (its own model: the nominal robot for smc, pid and kinematic,
 * theta_hat for adaptive, the true one for the oracle), limits and
 * anti-windup. SMC: (16) with the nominal robot's f and g of (2), no
 * learning. PID: integral over i < k with the same anti-windup,
 * derivative 0 on the first step. ADAPTIVE: dv_c/dt is the forward
 * difference (x_ref(k+1) - x_ref(k))/T0; theta_hat is updated after the
 * command, skipped when a channel was clipped, a sample may not teach
 * (the firmware model, above) or adaptation is frozen,
 * and th1, th2 are floored at 0.01 s. out.s is 0 for PID, KINEMATIC and
 * ADAPTIVE; NASMC_STATUS_ADAPTATION_FROZEN is set on every step without a
 * weight update (every step of a non-learning controller).
 *
 * f_structure: NASMC_F_INCREMENT (default) uses f_hat = x(k) + W_f^T phi,
 * so the network learns only the increment f(x) - x, which is small at
 * T0 = 0.1 s; NASMC_F_PLAIN is (17) as printed, f_hat = W_f^T phi. No robot
 * parameter enters either form.
 *
 * Real-time contract: no allocation, no I/O, no clock, no blocking; T0 and
 * every input come in through settings and nasmc_input.
 */
#ifndef NASMC_CONTROLLER_H
#define NASMC_CONTROLLER_H

#include <stddef.h>
#include <stdint.h>

#include "nasmc/kinematic.h"
#include "nasmc/model.h"
#include "nasmc/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NASMC_NEURONS 5   /* m of (17)-(19) */
#define NASMC_RBF_INPUTS 8 /* dimension of x_bar and S_bar (14) */
#define NASMC_ERROR_MESSAGE_LEN 192
/* Input plausibility: |speed_i| beyond this many max_speed_i, or a pose or
 * reference coordinate beyond NASMC_MAX_COORDINATE [m, rad], is rejected
 * like a non-finite sample. */
#define NASMC_SPEED_PLAUSIBILITY 10.0
#define NASMC_MAX_COORDINATE 1.0e6
/* Command delay the core can model, in samples (delay_steps). */
#define NASMC_MAX_DELAY_STEPS 4
#define NASMC_DELAY_AUTO (-1) /* delay_steps: estimate it online */
/* Reference samples an input can carry: r_ref(k) .. r_ref(k+d+2). */
#define NASMC_REF_SAMPLES (NASMC_MAX_DELAY_STEPS + 3)

typedef enum {
    NASMC_NASMC = 0,
    NASMC_SMC,
    NASMC_PID,
    NASMC_KINEMATIC,
    NASMC_ORACLE,
    NASMC_ADAPTIVE,
    NASMC_CONTROLLER_TYPE_COUNT
} nasmc_controller_type;

typedef enum {
    NASMC_F_INCREMENT = 0, /* f_hat = x(k) + W_f^T phi */
    NASMC_F_PLAIN,         /* f_hat = W_f^T phi, (17) as printed */
    NASMC_F_RELATIVE       /* f_hat = (1 - g_hat) x(k) + W_f^T phi: the speed
                              relaxes towards the applied command */
} nasmc_f_structure;

typedef enum {
    NASMC_ADAPT_SURFACE = 0, /* (28)-(30) as printed: driven by S_i(k) */
    NASMC_ADAPT_PREDICTION   /* driven by the one-step speed prediction
                                error x(k) - x_hat(k), see below */
} nasmc_adaptation_signal;

/* How W_f and g_hat learn; W_delta always follows (30). */
typedef enum {
    NASMC_LAW_GRADIENT = 0, /* (28)-(29) as printed, driven by the signal */
    NASMC_LAW_RLS           /* recursive least squares on the one-step
                               prediction error, see below */
} nasmc_adaptation_law;

/* Parameters one channel's least squares estimates: [W_fi, g_hat_i]. */
#define NASMC_RLS_PARAMS (NASMC_NEURONS + 1)

typedef enum {
    NASMC_OK = 0,
    NASMC_ERR_NULL,          /* a NULL pointer argument */
    NASMC_ERR_INVALID_SETTING /* a setting out of range; message names it */
} nasmc_error;

/* Status bits of nasmc_output.status: outcomes, not errors. */
enum {
    NASMC_STATUS_INPUT_REJECTED = 1u << 0, /* non-finite or implausible
                                              input: u = 0 */
    NASMC_STATUS_SPEED_LIMITED = 1u << 1,  /* |u| clipped to max_speed */
    NASMC_STATUS_ACCEL_LIMITED = 1u << 2,  /* du clipped to max_accel T0 */
    NASMC_STATUS_WEIGHTS_PROJECTED = 1u << 3, /* a weight hit chi_W */
    NASMC_STATUS_G_CLAMPED = 1u << 4,      /* g_hat held in [g_min, g_max] */
    NASMC_STATUS_ADAPTATION_FROZEN = 1u << 5, /* no weight update this step */
    NASMC_STATUS_REF_LIMITED = 1u << 6,    /* x_ref clipped to max_speed */
    NASMC_STATUS_OUTPUT_GUARDED = 1u << 7, /* the law gave a non-finite
                                              command: a stop was sent */
    NASMC_STATUS_LIMIT_OBSERVED = 1u << 8, /* the robot accelerates more
                                              slowly than max_accel: the
                                              limit in effect was lowered */
    NASMC_STATUS_GOVERNOR_ACTIVE = 1u << 9 /* the reference clock runs
                                              slow or catches up */
};
#define NASMC_STATUS_BIT_COUNT 10

/* RBF layer (14): phi_j(z) = exp(-||z - c_j||^2 / sigma_j^2) on scaled
 * inputs z_i = x_bar_i / scale_i. */
typedef struct {
    double scale[NASMC_RBF_INPUTS];                 /* input ranges, > 0 */
    double centre[NASMC_NEURONS][NASMC_RBF_INPUTS]; /* c_j, scaled units */
    double width[NASMC_NEURONS];                    /* sigma_j, > 0 */
} nasmc_rbf;

typedef struct {
    nasmc_controller_type type;
    double t0; /* T0 [s] */
    double a;  /* control point offset [m] */
    nasmc_kinematic_params kinematic; /* t0 and a are copied in by init */
    /* Accelerations the kinematic gains are meant for: below them (the
     * limit in effect is lower), gain and saturation scale down with the
     * square root of the smallest ratio, so the pose loop stays slower
     * than what the robot can deliver. */
    double kinematic_design_accel[2]; /* [m/s^2, rad/s^2] */
    /* ... and the speed loop's g = T0/theta1 they are meant for (the
     * model's g_hat, or its g): a slower robot scales them the same way */
    double kinematic_design_gain;

    /* Limits of the robot, applied to x_ref and to u. */
    double max_speed[2]; /* [m/s, rad/s] */
    double max_accel[2]; /* [m/s^2, rad/s^2] */
    /* Command delay of the robot in samples: 0..NASMC_MAX_DELAY_STEPS, or
     * NASMC_DELAY_AUTO to estimate it from the lag between commands and
     * measured speeds. */
    int delay_steps;
    int detect_limits;   /* nonzero: lower max_accel in effect when the
                            robot is seen accelerating more slowly */
    double detect_floor[2]; /* the detector never lowers the limit in
                               effect below this [m/s^2, rad/s^2] (nor
                               below 0.3 max_accel) */

    /* Reference governor: the caller advances the reference's clock by
     * out.reference_rate T0 per sample. */
    int governor_enabled;
    double governor_min_rate;  /* slowest clock rate, (0, 1] */
    double governor_max_rate;  /* catch-up rate, >= 1 */
    double governor_max_lag;   /* bound on the clock's lag [s], > 0 */

    /* Sliding surface and reaching law, (6)-(16). */
    double lambda[2];
    double alpha[2];
    double eta[2];
    double boundary_layer[2]; /* 0: sign(S) as in the paper; > 0: S/phi
                                 saturated at 1 inside |S| < phi */

    /* Robust term (46). */
    int robust_enabled;
    double robust_alpha0;  /* alpha_0 [m/s or rad/s], >= 0 */
    double robust_gain;    /* kappa_Delta in (0, 1]: Delta_i scaled by it;
                              1 = (46) as printed */
    double robust_max[2];  /* cap on Delta_i, > 0 */

    /* Neural approximators (14)-(19) and adaptation (28)-(30). */
    nasmc_f_structure f_structure;
    nasmc_adaptation_signal adaptation_signal;
    nasmc_adaptation_law adaptation_law;
    nasmc_rbf rbf_f;     /* phi over x_bar */
    nasmc_rbf rbf_delta; /* psi over S_bar */
    double gamma_f, gamma_g, gamma_delta; /* >= 0 */
    double bound_f, bound_delta;          /* sigma_f, sigma_delta, > 0 */
    double g_min, g_max;                  /* 0 < g_min < g_max */
    double g_init[2];                     /* g_hat(0), in [g_min, g_max] */
    double rls_forgetting;         /* forgetting factor mu, in [0.5, 1] */
    double rls_initial_covariance; /* P_i(0) = p0 I, > 0 */
    double rls_max_trace;          /* trace(P_i) capped here, > 0 */
    double leakage;                /* sigma in [0, 0.1]: W_f, W_delta *= 1 - sigma
                                      after each update */
    double weight_init_std;               /* random W_f, W_delta at start */
    uint64_t seed;                        /* seed of that initialisation:
                                             rng = seed, then w_f[0][0..m-1],
                                             w_f[1][..], w_delta[0][..],
                                             w_delta[1][..] each =
                                             weight_init_std *
                                             nasmc_rng_normal(&rng) */

    /* PID baseline: u = x_ref + kp e_p + ki sum e_p T0 + kd de_p/T0,
     * e_p = x_ref - x. */
    double pid_kp[2], pid_ki[2], pid_kd[2];

    /* The nominal robot: the model smc uses for f and g, and that pid,
     * kinematic and smc use to predict across the command delay. */
    nasmc_theta nominal_theta;

    /* Oracle: the true robot (the simulator keeps it current). */
    nasmc_theta oracle_theta;

    /* Adaptive compensator (Martins et al. 2008). */
    nasmc_theta adaptive_theta_init;
    double adaptive_k[2];       /* K of sigma = dv_c/dt + K (v_c - v) */
    double adaptive_gamma[6];   /* Gamma_a diagonal */
    double adaptive_leak[6];    /* L diagonal (sigma-modification) */
} nasmc_settings;

/* Samples over which the limit detector averages accelerations. */
#define NASMC_DETECT_WINDOW 5

/* The core's model of the robot's firmware between the command it sends
 * and the speed the wheels are driven to, and what it has learned of it:
 * the acceleration limit in effect and the command delay d. v(k) is the
 * command applied in the period k -> k+1: u(k-d), rate limited from
 * v(k-1) at the limit in effect and clipped to max_speed. */
typedef struct {
    double sent[NASMC_MAX_DELAY_STEPS + 1][2]; /* u(k-1-j) as sent */
    double applied[2];     /* v(k-1) */
    double accel_limit[2]; /* limit in effect [m/s^2, rad/s^2] */
    int delay;             /* d in effect */
    int quiet[2];          /* samples before a channel may learn again */
    int resync;            /* next step: v(k-1) := measured speed */
    /* limit detector */
    double x_hist[NASMC_DETECT_WINDOW + 2][2]; /* x(k-j) */
    double v_hist[NASMC_DETECT_WINDOW + 1][2]; /* v(k-1-j) */
    int hist_count;
    int mismatch_run[2];   /* samples the robot lagged the model in a row */
    int lagging_now[2];    /* it lags in this sample: learn nothing from it */
    int keepup_run[2];     /* samples the robot kept up at the limit */
    double run_peak[2];    /* fastest averaged acceleration in the run */
    /* delay estimator: for each candidate delay j, the firmware model's
     * v(k-1) under j and a one-parameter lag model dx = b (v - x) */
    double cand_applied[NASMC_MAX_DELAY_STEPS + 1][2];
    double cand_gain[NASMC_MAX_DELAY_STEPS + 1][2];  /* b */
    double cand_cov[NASMC_MAX_DELAY_STEPS + 1][2];   /* its variance */
    double cand_residual[NASMC_MAX_DELAY_STEPS + 1]; /* a priori errors^2 */
    int delay_candidate, candidate_count;
} nasmc_firmware_state;

/* Learning state and memory between steps. Everything reset() clears. */
typedef struct {
    double w_f[2][NASMC_NEURONS];
    double w_g[2];
    double w_delta[2][NASMC_NEURONS];
    double e_sum[2];   /* sum_{i<k} e(i) T0 of (6); PID: of e_p = -e */
    double x_prev[2];  /* x(k-1) */
    double u_prev[2];  /* u(k-1), as sent */
    double s_prev[2];  /* S(k-1) */
    double x_pred[2];  /* x_hat(k) predicted at k-1 with the applied v(k-1) */
    double x_ref_next_prev[2]; /* x_ref(k+1) of step k-1: RBF input of
                                  the rollout across the delay */
    double phi_prev[NASMC_NEURONS];   /* phi(x_bar(k-1)) */
    double psi_prev[NASMC_NEURONS];   /* psi(S_bar(k-1)) */
    double e_p_prev[2];               /* PID: previous speed error */
    double theta_hat[6];              /* adaptive: theta estimate */
    /* RLS covariance P_i of [W_fi, g_hat_i], symmetric */
    double rls_cov[2][NASMC_RLS_PARAMS][NASMC_RLS_PARAMS];
    int clipped_prev[2]; /* u(k-1) was clipped on that channel */
    int have_prev;       /* step k-1 was a valid step */
    uint64_t steps;      /* valid steps taken */
    nasmc_firmware_state fw;
    /* reference governor */
    double reference_rate, reference_lag;
    double governor_error_prev;
    int governor_count;
} nasmc_state;

/* Constants init() derives from the settings, so that step() divides by
 * nothing it could have divided by once. */
typedef struct {
    double rho[2]; /* lambda T0 - 1 (7) */
    double inv_forgetting; /* 1 / rls_forgetting */
    double inv_scale[2][NASMC_RBF_INPUTS]; /* 1/scale of phi, psi */
    double inv_width2[2][NASMC_NEURONS];   /* 1/sigma^2 of phi, psi */
} nasmc_cache;

typedef struct {
    nasmc_settings settings;
    nasmc_state state;
    nasmc_cache cache;
} nasmc_controller;

typedef struct {
    double pose[3];      /* base (axle midpoint) [x, y, psi] from odometry */
    double speed[2];     /* measured x(k) [m/s, rad/s] */
    /* control point reference r_ref(k), r_ref(k+1), ...: ref_count samples
     * (3 when 0); with a delay of d the step reads up to r_ref(k+d+2) and
     * extrapolates along the last given segment beyond ref_count */
    double ref[NASMC_REF_SAMPLES][2];
    int ref_count;
    int freeze_adaptation; /* nonzero: take no weight update this step */
} nasmc_input;

typedef struct {
    double u[2];           /* command to send [m/s, rad/s] */
    double x_ref[2];       /* x_ref(k) */
    double x_ref_next[2];  /* x_ref(k+1) */
    double e[2];           /* e(k) = x - x_ref */
    double s[2];           /* S(k) */
    double pose_error[2];  /* r~(k) = r_ref(k) - r(k) [m] */
    double f_hat[2], g_hat[2], delta_hat[2];
    double u_delta[2];     /* robust term inside (16), before 1/g_hat */
    double surface_energy; /* 0.5 sum S_i^2: the S part of (31) */
    double weight_norm_f, weight_norm_g, weight_norm_delta; /* Frobenius */
    double accel_limit[2]; /* acceleration limit in effect [m/s^2, rad/s^2]:
                              max_accel, or lower where observed */
    int delay_steps;       /* command delay in effect (fixed or estimated) */
    double reference_rate; /* governor: advance the reference clock by this
                              many T0 this sample (1 when off) */
    double reference_lag;  /* governor: how far the reference clock is
                              behind time [s], >= 0 */
    unsigned status;       /* NASMC_STATUS_* bits */
} nasmc_output;

typedef struct {
    nasmc_error code;
    char message[NASMC_ERROR_MESSAGE_LEN]; /* names the setting */
} nasmc_error_info;

/* Default settings: every value documented in config/nasmc.yaml. */
void nasmc_settings_default(nasmc_settings *s);

/* Checks every setting; on error fills info (if not NULL). */
nasmc_error nasmc_settings_validate(const nasmc_settings *s,
                                    nasmc_error_info *info);

/* Validates, copies settings, caches constants, then reset(). */
nasmc_error nasmc_controller_init(nasmc_controller *c,
                                  const nasmc_settings *s,
                                  nasmc_error_info *info);

/* Clears the state: weights to their seeded initial values, integrals and
 * memories to zero. Settings are kept. */
void nasmc_controller_reset(nasmc_controller *c);

/* One control step. Rejects a non-finite or implausible input (see
 * NASMC_SPEED_PLAUSIBILITY): u = 0 (a stop, not
 * rate limited), weights, S, integrals and regressor memories untouched;
 * the zero command is remembered for the rate limit and the next step
 * takes no weight update (have_prev and clipped_prev are cleared). */
void nasmc_controller_step(nasmc_controller *c, const nasmc_input *in,
                           nasmc_output *out);

/* The robot was sent zero by someone else (a driver fault, a stop, stale
 * odometry): the next step rate-limits from zero and takes no weight
 * update. What a rejected input does to the state, without a step. */
void nasmc_controller_notify_stopped(nasmc_controller *c);

/* New speed and acceleration limits (the driver's, read at run time):
 * validated like init; the learned state is kept and the observed limit
 * starts again from the new max_accel. */
nasmc_error nasmc_controller_set_limits(nasmc_controller *c,
                                        const double max_speed[2],
                                        const double max_accel[2],
                                        nasmc_error_info *info);

/* New settings without a reset: validated like init; the learned state
 * (weights, integrals, memories, the firmware model) is kept, the weights
 * brought into the new chi_W, and the observed limit starts again from
 * max_accel when a limit or delay_steps changed. type and t0 change only
 * with init. */
nasmc_error nasmc_controller_update_settings(nasmc_controller *c,
                                             const nasmc_settings *s,
                                             nasmc_error_info *info);

/* Starts from given weights (trained in an earlier run): w_f and w_delta
 * are 2 x neurons, row by row, w_g the two g_hat. Refused unless neurons
 * is NASMC_NEURONS, every weight is finite, g_hat lies in [g_min, g_max]
 * and each row within the projection bound of the settings. */
nasmc_error nasmc_controller_set_weights(nasmc_controller *c, int neurons,
                                         const double *w_f, const double w_g[2],
                                         const double *w_delta,
                                         nasmc_error_info *info);

/* Replaces the oracle's model (simulation: load changes); refused, the
 * old one kept, when theta would not pass nasmc_settings_validate. */
nasmc_error nasmc_controller_set_oracle_theta(nasmc_controller *c,
                                              const nasmc_theta *theta,
                                              nasmc_error_info *info);

/* The input of one step: pose and speeds as measured, r_ref at
 * time + j spacing for j < NASMC_REF_SAMPLES, no freeze. time is the
 * reference's clock [s], spacing its advance per sample (T0 times the
 * governor's reference_rate). */
void nasmc_input_fill(nasmc_input *in, const double pose[3], const double speed[2],
                      const nasmc_trajectory *trajectory, double time,
                      double spacing);

/* Name of status bit i ("input_rejected" for NASMC_STATUS_INPUT_REJECTED,
 * 1 << 0, ...); NULL beyond NASMC_STATUS_BIT_COUNT. */
const char *nasmc_status_bit_name(int bit);

const char *nasmc_controller_type_name(nasmc_controller_type t);
/* Returns NASMC_CONTROLLER_TYPE_COUNT for an unknown name. */
nasmc_controller_type nasmc_controller_type_from_name(const char *name);

/* RBF layer (14). z and out have NASMC_RBF_INPUTS / NASMC_NEURONS. */
void nasmc_rbf_eval(const nasmc_rbf *rbf, const double in[NASMC_RBF_INPUTS],
                    double out[NASMC_NEURONS]);

/* IMC tuning of a PI on the nominal linearised channel
 * th_a dx/dt = -th_b x + u: kp = th_a / tau_c, ki = th_b / tau_c. */
void nasmc_pid_tune_imc(double th_a, double th_b, double tau_c, double *kp,
                        double *ki);

#ifdef __cplusplus
}
#endif
#endif /* NASMC_CONTROLLER_H */
