/**
 * @file nasmc/controller.h
 * @brief The cascade controller: the kinematic controller (3) followed by
 * the dynamic law nasmc_settings.type selects (NA-SMC, SMC, PID, kinematic
 * only, oracle, adaptive compensation).
 *
 * Equation numbers are the discrete-time NA-SMC paper's. doc/design.md
 * derives every step, sets the paper's equations beside the implemented
 * ones and holds the full symbol table with units.
 *
 * Symbols: T0 sample time [s]; a control point offset [m]; x = (x1, x2)
 * measured linear and angular speed [m/s, rad/s]; u the command sent and
 * v the command the firmware applied; d the command delay [samples];
 * r, r_ref the control point and its reference [m]; x_ref the speed
 * reference (3); e = x - x_ref (5); S the sliding surface (6); phi, psi
 * the RBF features (14); W_f, g_hat = W_g, W_delta the weights of the
 * estimates f_hat, g_hat, delta_hat (17)-(19). Index 0 of every 2-vector
 * is the linear channel, index 1 the angular one.
 *
 * Real-time contract: no allocation, no I/O, no clock, no blocking; T0 and
 * every input come in through the settings and nasmc_input.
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

#define NASMC_NEURONS 5    /* m of (17)-(19) */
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
                                error x(k) - x_hat(k) (doc/design.md) */
} nasmc_adaptation_signal;

/* How W_f and g_hat learn; W_delta always follows (30). */
typedef enum {
    NASMC_LAW_GRADIENT = 0, /* (28)-(29) as printed, driven by the signal */
    NASMC_LAW_RLS           /* recursive least squares on the one-step
                               prediction error (doc/design.md) */
} nasmc_adaptation_law;

/* Parameters one channel's least squares estimates: [W_fi, g_hat_i]. */
#define NASMC_RLS_PARAMS (NASMC_NEURONS + 1)
/* The running spread of the least squares fit's a priori error r_i(k)
 * (m/s, rad/s), against which rls_change_threshold judges a jump: its
 * value at start, its floor per channel, and the share of r_i(k)^2
 * (capped at threshold^2 times the spread^2) each learning sample mixes
 * in. The angular floor is the linear one at a Pioneer's control point
 * (1 mm/s at a = 0.2 m): below it, on a noise-free robot, every turn's
 * few mrad/s of model error looked like a change. */
#define NASMC_RLS_CHANGE_ERROR_INIT 1e-2
#define NASMC_RLS_CHANGE_ERROR_FLOOR_LINEAR 1e-3
#define NASMC_RLS_CHANGE_ERROR_FLOOR_ANGULAR 5e-3
#define NASMC_RLS_CHANGE_ERROR_RATE 0.005

typedef enum {
    NASMC_OK = 0,
    NASMC_ERR_NULL,           /* a NULL pointer argument */
    NASMC_ERR_INVALID_SETTING /* a setting out of range; message names it */
} nasmc_error;

/* Status bits of nasmc_output.status: outcomes, not errors. */
enum {
    NASMC_STATUS_INPUT_REJECTED = 1u << 0,       /* non-finite or implausible
                                                    input: u = 0 */
    NASMC_STATUS_SPEED_LIMITED = 1u << 1,        /* |u| clipped to max_speed */
    NASMC_STATUS_ACCEL_LIMITED = 1u << 2,        /* du clipped to max_accel T0 */
    NASMC_STATUS_WEIGHTS_PROJECTED = 1u << 3,    /* a weight hit chi_W */
    NASMC_STATUS_G_CLAMPED = 1u << 4,            /* g_hat held in [g_min, g_max] */
    NASMC_STATUS_ADAPTATION_FROZEN = 1u << 5,    /* no weight update this step */
    NASMC_STATUS_REF_LIMITED = 1u << 6,          /* x_ref clipped to max_speed */
    NASMC_STATUS_OUTPUT_GUARDED = 1u << 7,       /* the law gave a non-finite
                                                    command: a stop was sent */
    NASMC_STATUS_LIMIT_OBSERVED = 1u << 8,       /* the robot accelerates more
                                                    slowly than max_accel: the
                                                    limit in effect was lowered */
    NASMC_STATUS_GOVERNOR_ACTIVE = 1u << 9,      /* the reference clock runs
                                                    slow or catches up */
    NASMC_STATUS_MODEL_CHANGED = 1u << 10,       /* the one-step prediction
                                                    error jumped (a load change):
                                                    the least squares covariance
                                                    was widened along q */
    NASMC_STATUS_POSE_LOOP_BACKED_OFF = 1u << 11 /* the swing guard has slowed
                                                    the pose loop (3):
                                                    kinematic_scale < 1 */
};
#define NASMC_STATUS_BIT_COUNT 12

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
    /* The sample time that the per-sample settings are for: kinematic
     * gain, saturation and design_gain, far_g_floor and g_min (all shares
     * of an error or a gap per sample, as g = T0/theta1 is). At another
     * t0 the core uses them times t0 / design_sample_time, the kinematic
     * gain at most 1: the same rates in 1/s and m/s. [s] */
    double design_sample_time;
    double a;                         /* control point offset [m] */
    nasmc_kinematic_params kinematic; /* t0 and a are copied in by init */
    /* Accelerations the kinematic gains are meant for: below them (the
     * limit in effect is lower), gain and saturation scale down with the
     * square root of the smallest ratio, so the pose loop stays slower
     * than what the robot can deliver. */
    double kinematic_design_accel[2]; /* [m/s^2, rad/s^2] */
    /* ... and the speed loop's g = T0/theta1 they are meant for (the
     * model's g_hat, or its g): a slower robot scales them the same way */
    double kinematic_design_gain;
    /* Corner preview (not in the paper): when the reference's velocity
     * jumps faster than the linear limit in effect lets the robot follow
     * (a corner, a stop), (3) is evaluated L samples further on, at the
     * pose the robot would reach holding its predicted speeds, with
     * L = round(preview_gain * jump / step), step = min(accel_limit T0,
     * g (max_speed - |x|)) the speed change the robot can make in a
     * sample (g the law's g_hat or model g: a heavy robot with its command
     * at max_speed closes only g of that gap a sample), at most
     * ref_count - 3 - d (the samples given beyond the delay: the reference
     * is never extrapolated for it, and the sweep's reach bound holds);
     * L then falls by at most one a sample.
     * 0.5 by default, 0 = off. [-], in [0, 2] */
    double kinematic_preview_gain;
    /* Swing guard (not in the paper): when x_ref of either channel goes
     * from one speed limit to the other and back (two reversals, the
     * second within NASMC_SWING_WINDOW s of x_ref's last sample at the
     * other limit and with the position error not smaller than 0.9 of the
     * one at the first), the pose
     * loop is faster than the robot can follow: gain and saturation of (3)
     * are multiplied by swing_backoff, down to swing_floor times their
     * value, and stay there until reset or new limits. Not counted in the
     * first NASMC_SWING_WARMUP s, while the limit detector and the delay
     * estimate settle. 0.7 and 0.5 by default; swing_backoff 1 = off.
     * [-], in (0, 1] each */
    double kinematic_swing_backoff;
    double kinematic_swing_floor;

    /* Limits of the robot, applied to x_ref and to u. */
    double max_speed[2]; /* [m/s, rad/s] */
    double max_accel[2]; /* [m/s^2, rad/s^2] */
    /* Command delay of the robot in samples: 0..NASMC_MAX_DELAY_STEPS, or
     * NASMC_DELAY_AUTO to estimate it from the lag between commands and
     * measured speeds. */
    int delay_steps;
    int detect_limits;      /* nonzero: lower max_accel in effect when the
                               robot is seen accelerating more slowly */
    double detect_floor[2]; /* the detector never lowers the limit in
                               effect below this [m/s^2, rad/s^2] (nor
                               below 0.185 max_accel) */

    /* Reference governor: the caller advances the reference's clock by
     * out.reference_rate T0 per sample. */
    int governor_enabled;
    double governor_min_rate; /* slowest clock rate, (0, 1] */
    double governor_max_rate; /* catch-up rate, >= 1 */
    double governor_max_lag;  /* bound on the clock's lag [s], > 0 */

    /* Sliding surface and reaching law, (6)-(16). */
    double lambda[2];           /* lambda_i of (6) [1/s], lambda T0 <= 1 */
    double alpha[2];            /* alpha_i of A in (11) [1/s], 0 < alpha T0 <= 1: the
                                   paper asks |alpha_i| <= 1, the discrete law needs
                                   alpha T0 <= 1 */
    double alpha_near_gain[2];  /* [-], >= 1: with no command delay in effect,
                                   alpha in effect is alpha (1 + (gain - 1) /
                                   (1 + (S/width)^2)), never above 1/T0;
                                   1 = alpha everywhere */
    double alpha_near_width[2]; /* width of that region of S [m/s, rad/s], > 0 */
    double far_g_floor[2];      /* [-], >= 0: far from the surface the command
                                   divides the speed change it asks for by
                                   g_hat + (max(g_hat, floor) - g_hat)
                                   r^2 / (1 + r^2), r = S/far_width, in place of
                                   g_hat (16): a robot slower than the floor is
                                   pushed as if it were that fast; 0 = off.
                                   Linear: only once the limit detector has
                                   judged the limit (fw.limit_judged), since a
                                   softer push hides a firmware limit */
    double far_g_max_ratio[2];  /* [-], 0 or >= 1: the floor in effect is at
                                   most this many times g_hat, so a robot far
                                   slower than the floor is not pushed too
                                   softly to close S; 0 = no such cap */
    double far_width[2];        /* [m/s, rad/s], > 0 */
    double eta[2];              /* eta_i of (11) [m/s^2, rad/s^2] */
    double boundary_layer[2];   /* 0: sign(S) as in the paper; > 0: S/phi
                                   saturated at 1 inside |S| < phi */

    /* Robust term (46). */
    int robust_enabled;
    double robust_alpha0; /* alpha_0 [m/s or rad/s], >= 0 */
    double robust_gain;   /* kappa_Delta in (0, 1]: Delta_i scaled by it;
                             1 = (46) as printed */
    double robust_max[2]; /* cap on Delta_i, > 0 */

    /* Neural approximators (14)-(19) and adaptation (28)-(30). */
    nasmc_f_structure f_structure;
    nasmc_adaptation_signal adaptation_signal;
    nasmc_adaptation_law adaptation_law;
    nasmc_rbf rbf_f;     /* phi over x_bar */
    nasmc_rbf rbf_delta; /* psi over S_bar */
    /* gamma_1 [-], gamma_2 [(m/s)^-2, (rad/s)^-2], gamma_3 [-]; >= 0 */
    double gamma_f, gamma_g, gamma_delta;
    double bound_f, bound_delta;   /* sigma_f, sigma_delta, > 0 */
    double g_min, g_max;           /* 0 < g_min < g_max */
    double g_init[2];              /* g_hat(0), in [g_min, g_max] */
    double rls_forgetting;         /* forgetting factor mu, in [0.5, 1] (not
                                      in the paper: doc/design.md, step 4) */
    double rls_initial_covariance; /* P_i(0) = p0 I, > 0 */
    double rls_max_trace;          /* trace(P_i) capped here, > 0 */
    /* A changed robot (a load) under a P that long steady tracking has
     * shrunk: when |r_i(k)| exceeds rls_change_threshold[i] times the
     * running spread of r_i, P_i is widened along q to q^T P_i q =
     * rls_change_covariance, so this sample moves the fit [W_fi, g_hat_i]
     * most of the way, and g_hat_i's own entry of P_i goes back to at
     * least rls_initial_covariance, so the next corners teach g_hat_i as at
     * the start (NASMC_STATUS_MODEL_CHANGED). Not while an estimated
     * delay (delay_steps NASMC_DELAY_AUTO) exceeds rls_change_max_delay:
     * the longer the delay, the less sure its estimate; a configured
     * delay_steps is trusted at any length. When the delay estimate
     * moves, a g_hat_i below 2 g_min (taught under the wrong delay) gets
     * its entry of P_i back to at least rls_initial_covariance too (as
     * far as rls_max_trace leaves room). */
    double rls_change_threshold[2]; /* [-], 0 (off) or in [1, 1e3] */
    double rls_change_covariance;   /* [-], in (0, 1e3] */
    double rls_change_max_delay;    /* [samples], in [0, NASMC_MAX_DELAY_STEPS] */
    double leakage;                 /* sigma in [0, 0.1]: W_f, W_delta *= 1 - sigma
                                       after each update */
    double weight_init_std;         /* random W_f, W_delta at start */
    uint64_t seed;                  /* seed of that initialisation:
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
    double adaptive_k[2];     /* K of sigma = dv_c/dt + K (v_c - v) */
    double adaptive_gamma[6]; /* Gamma_a diagonal */
    double adaptive_leak[6];  /* L diagonal (sigma-modification) */
} nasmc_settings;

/* Swing guard (kinematic_swing_backoff): the longest time from x_ref's
 * last sample at one speed limit to a reversal at the other that counts,
 * and the time from the start (or a reset) before any counts. [s] */
#define NASMC_SWING_WINDOW 3.0
#define NASMC_SWING_WARMUP 10.0

/* Samples over which the limit detector averages accelerations. */
#define NASMC_DETECT_WINDOW 5
/* Candidate limits the detector weighs against each other: max_accel
 * times 0.3^(m / 5), m = 0..N-1 (down to 0.185 max_accel), floored like
 * the detector. */
#define NASMC_LIMIT_CANDIDATES 8

/* The core's model of the robot's firmware between the command it sends
 * and the speed the wheels are driven to, and what it has learned of it:
 * the acceleration limit in effect and the command delay d. v(k) is the
 * command applied in the period k -> k+1: u(k-d), rate limited from
 * v(k-1) at the limit in effect and clipped to max_speed. */
typedef struct {
    double sent[NASMC_MAX_DELAY_STEPS + 1][2]; /* u(k-1-j) as sent */
    double applied[2];                         /* v(k-1) */
    double accel_limit[2];                     /* limit in effect [m/s^2, rad/s^2] */
    int delay;                                 /* d in effect */
    int quiet[2];                              /* samples before a channel may learn again */
    int resync;                                /* next step: v(k-1) := measured speed */
    /* limit detector */
    double x_hist[NASMC_DETECT_WINDOW + 2][2]; /* x(k-j) */
    double v_hist[NASMC_DETECT_WINDOW + 1][2]; /* v(k-1-j) */
    int hist_count;
    int mismatch_run[2];    /* samples the robot lagged the model in a row */
    int lagging_now[2];     /* it lags in this sample: learn nothing from it */
    int keepup_run[2];      /* samples the robot kept up at the limit */
    int judged_run[2];      /* samples it followed a ramp of the model's command as a lag */
    int limit_judged[2];    /* the limit in effect has been put to the test */
    double run_peak[2];     /* fastest averaged acceleration in the run */
    int closing_hits[2];    /* ramp ends closed at a constant rate, recently */
    int closing_age[2];     /* samples since the last of them */
    double closing_peak[2]; /* fastest of their steps / T0 */
    /* delay estimator: for each candidate delay j, the firmware model's
     * v(k-1) under j and a one-parameter lag model dx = b (v - x) */
    double cand_applied[NASMC_MAX_DELAY_STEPS + 1][2];
    double cand_gain[NASMC_MAX_DELAY_STEPS + 1][2];  /* b */
    double cand_cov[NASMC_MAX_DELAY_STEPS + 1][2];   /* its variance */
    double cand_residual[NASMC_MAX_DELAY_STEPS + 1]; /* a priori errors^2 */
    int delay_candidate, candidate_count;            /* the latest best, samples it kept its side */
    int delay_margin_seen; /* in that run the best beat the delay in effect by the margin */
    /* the same lag model at the delay in effect under each candidate
     * limit, with an offset and x's own gain (theta4 != 1, a speed bias):
     * a slow robot and a low limit both lag a ramp, but only the right
     * limit explains the shape of the lag */
    double limit_grid[NASMC_LIMIT_CANDIDATES][2]; /* max_accel 0.3^(m/5), unfloored */
    double limit_applied[NASMC_LIMIT_CANDIDATES][2];
    double limit_fit[NASMC_LIMIT_CANDIDATES][2][3]; /* dx = a0 v + a1 x + a2 */
    double limit_cov[NASMC_LIMIT_CANDIDATES][2][3][3];
    double limit_residual[NASMC_LIMIT_CANDIDATES][2];
    int raise_run[2]; /* samples a higher candidate explained them clearly better */
    /* per channel: the residuals over the ramps of v, their forgotten
     * count, the samples a lower candidate won them in a row */
    double ramp_residual[NASMC_LIMIT_CANDIDATES][2];
    double ramp_weight[2];
    int lower_run[2];
    int weighed; /* samples weighed since the reset, counted up to a warm-up */
} nasmc_firmware_state;

/* Learning state and memory between steps. Everything reset() clears. */
typedef struct {
    double w_f[2][NASMC_NEURONS];
    double w_g[2];
    double w_delta[2][NASMC_NEURONS];
    double e_sum[2];           /* sum_{i<k} e(i) T0 of (6); PID: of e_p = -e */
    double x_prev[2];          /* x(k-1) */
    double u_prev[2];          /* u(k-1), as sent */
    double s_prev[2];          /* S(k-1) */
    double x_pred[2];          /* x_hat(k) predicted at k-1 with the applied v(k-1) */
    double x_ref_next_prev[2]; /* x_ref(k+1) of step k-1: RBF input of
                                  the rollout across the delay */
    /* x(k+d) as predicted at steps k-1 .. k-D, and the mean of
     * x(k) minus the prediction made for it: the integral of (6) adds it
     * to e, so a model error in the prediction across the delay (a speed
     * bias, a load) does not stay as an offset */
    double x_ahead_sent[NASMC_MAX_DELAY_STEPS][2];
    int x_ahead_sent_count;
    double prediction_bias[2];
    double phi_prev[NASMC_NEURONS]; /* phi(x_bar(k-1)) */
    double psi_prev[NASMC_NEURONS]; /* psi(S_bar(k-1)) */
    double e_p_prev[2];             /* PID: previous speed error */
    double theta_hat[6];            /* adaptive: theta estimate */
    /* RLS covariance P_i of [W_fi, g_hat_i], symmetric */
    double rls_cov[2][NASMC_RLS_PARAMS][NASMC_RLS_PARAMS];
    double rls_error_var[2]; /* running spread^2 of r_i(k) */
    int clipped_prev[2];     /* u(k-1) was clipped on that channel */
    int have_prev;           /* step k-1 was a valid step */
    uint64_t steps;          /* valid steps taken */
    nasmc_firmware_state fw;
    /* reference governor */
    double reference_rate, reference_lag;
    double governor_error_prev;
    int governor_count;
    int preview_steps; /* L of the corner preview at step k-1 */
    /* swing guard: the factor on (3)'s gain and saturation; per channel
     * the sign of x_ref's last visit to a speed limit, the samples since,
     * the reversals counted and the position error at the last one */
    double kinematic_scale;
    int swing_sign[2], swing_age[2], swing_count[2];
    double swing_error[2];
} nasmc_state;

/* Constants init() derives from the settings, so that step() divides by
 * nothing it could have divided by once. */
typedef struct {
    double rho[2];                         /* lambda T0 - 1 (7) */
    double inv_forgetting;                 /* 1 / rls_forgetting */
    double inv_scale[2][NASMC_RBF_INPUTS]; /* 1/scale of phi, psi */
    double inv_width2[2][NASMC_NEURONS];   /* 1/sigma^2 of phi, psi */
    int swing_window, swing_warmup;        /* NASMC_SWING_WINDOW, _WARMUP in samples */
} nasmc_cache;

typedef struct {
    nasmc_settings settings;
    nasmc_state state;
    nasmc_cache cache;
} nasmc_controller;

typedef struct {
    double pose[3];  /* base (axle midpoint) [x, y, psi] from odometry */
    double speed[2]; /* measured x(k) [m/s, rad/s] */
    /* control point reference r_ref(k), r_ref(k+1), ...: ref_count samples
     * (3 when 0); with a delay of d the step reads up to r_ref(k+d+2) and
     * extrapolates along the last given segment beyond ref_count */
    double ref[NASMC_REF_SAMPLES][2];
    int ref_count;
    int freeze_adaptation; /* nonzero: take no weight update this step */
} nasmc_input;

typedef struct {
    double u[2];          /* command to send [m/s, rad/s] */
    double x_ref[2];      /* x_ref(k) */
    double x_ref_next[2]; /* x_ref(k+1) */
    double e[2];          /* e(k) = x - x_ref */
    double s[2];          /* S(k) */
    double pose_error[2]; /* r~(k) = r_ref(k) - r(k) [m] */
    double f_hat[2], g_hat[2], delta_hat[2];
    double u_delta[2];     /* robust term inside (16), before 1/g_hat */
    double surface_energy; /* 0.5 sum S_i^2: the S part of (31) */
    double weight_norm_f, weight_norm_g, weight_norm_delta; /* Frobenius */
    double accel_limit[2];  /* acceleration limit in effect [m/s^2, rad/s^2]:
                               max_accel, or lower where observed */
    int delay_steps;        /* command delay in effect (fixed or estimated) */
    double reference_rate;  /* governor: advance the reference clock by this
                               many T0 this sample (1 when off) */
    double reference_lag;   /* governor: how far the reference clock is
                               behind time [s], >= 0 */
    double kinematic_scale; /* swing guard: factor on (3)'s gain and
                               saturation, in [swing_floor, 1] */
    unsigned status;        /* NASMC_STATUS_* bits */
} nasmc_output;

typedef struct {
    nasmc_error code;
    char message[NASMC_ERROR_MESSAGE_LEN]; /* names the setting */
} nasmc_error_info;

/** @brief Default settings; config/nasmc.yaml documents every value. */
void nasmc_settings_default(nasmc_settings *s);

/** @brief Checks every setting; on error fills info (if not NULL) with a
 * message naming the setting. */
nasmc_error nasmc_settings_validate(const nasmc_settings *s, nasmc_error_info *info);

/** @brief Validates and copies the settings, derives the cache, then
 * nasmc_controller_reset(). */
nasmc_error nasmc_controller_init(nasmc_controller *c, const nasmc_settings *s,
                                  nasmc_error_info *info);

/** @brief Clears the state: weights to their seeded initial values,
 * integrals and memories to zero; the settings are kept. */
void nasmc_controller_reset(nasmc_controller *c);

/** @brief One control step: the command for in, and what led to it.
 * A non-finite or implausible input (NASMC_SPEED_PLAUSIBILITY) is
 * rejected: u = 0 (a stop, not rate limited), weights, S, integrals and
 * regressor memories untouched; the zero is remembered for the rate limit
 * and the next step takes no weight update. A NULL c or in gives the
 * same stop with NASMC_STATUS_INPUT_REJECTED; a NULL out does nothing. */
void nasmc_controller_step(nasmc_controller *c, const nasmc_input *in, nasmc_output *out);

/** @brief The robot was sent zero by someone else (a driver fault, a
 * stop, stale odometry): the next step rate-limits from zero and takes no
 * weight update. */
void nasmc_controller_notify_stopped(nasmc_controller *c);

/** @brief New speed and acceleration limits (the driver's, read at run
 * time), as nasmc_controller_update_settings takes them; the observed
 * limit starts again from the new max_accel. */
nasmc_error nasmc_controller_set_limits(nasmc_controller *c, const double max_speed[2],
                                        const double max_accel[2], nasmc_error_info *info);

/** @brief New settings without a reset, validated like init.
 * The learned state (weights, integrals, memories, the firmware model) is
 * kept, the weights brought into the new chi_W, and the observed limit
 * starts again from max_accel when a limit or delay_steps changed. type
 * and t0 change only with init. */
nasmc_error nasmc_controller_update_settings(nasmc_controller *c, const nasmc_settings *s,
                                             nasmc_error_info *info);

/** @brief Starts from given weights (trained in an earlier run).
 * w_f and w_delta are 2 x neurons, row by row, w_g the two g_hat. Refused
 * unless neurons is NASMC_NEURONS, every weight is finite, g_hat lies in
 * [g_min, g_max] and each row within the projection bound of the
 * settings. */
nasmc_error nasmc_controller_set_weights(nasmc_controller *c, int neurons, const double *w_f,
                                         const double w_g[2], const double *w_delta,
                                         nasmc_error_info *info);

/** @brief Replaces the oracle's model (simulation: load changes); refused,
 * the old one kept, when theta would not pass nasmc_settings_validate. */
nasmc_error nasmc_controller_set_oracle_theta(nasmc_controller *c, const nasmc_theta *theta,
                                              nasmc_error_info *info);

/** @brief The input of one step: pose and speeds as measured, r_ref at
 * time + j spacing for j < NASMC_REF_SAMPLES, no freeze.
 * time is the reference's clock [s] (t - reference_lag with the
 * governor), spacing its advance per sample (reference_rate T0). */
void nasmc_input_fill(nasmc_input *in, const double pose[3], const double speed[2],
                      const nasmc_trajectory *trajectory, double time, double spacing);

/** @brief Name of status bit i ("input_rejected" for 1 << 0, ...), as
 * the STATUS_ constants of the message and the telemetry spell it in
 * upper case; NULL beyond NASMC_STATUS_BIT_COUNT. */
const char *nasmc_status_bit_name(int bit);

/* g_min as the core applies it: g_min t0 / design_sample_time. */
double nasmc_settings_g_min(const nasmc_settings *s);

/** @brief The controller's name ("nasmc", "smc", ...): the one list of
 * names, which YAML files, topics and telemetry use; "unknown" beyond. */
const char *nasmc_controller_type_name(nasmc_controller_type t);
/** @brief The type of a name; NASMC_CONTROLLER_TYPE_COUNT if unknown. */
nasmc_controller_type nasmc_controller_type_from_name(const char *name);

/** @brief RBF layer (14): in has NASMC_RBF_INPUTS values, out gets
 * NASMC_NEURONS activations. */
void nasmc_rbf_eval(const nasmc_rbf *rbf, const double in[NASMC_RBF_INPUTS],
                    double out[NASMC_NEURONS]);

/** @brief IMC tuning of a PI on the nominal linearised channel
 * th_a dx/dt = -th_b x + u: kp = th_a / tau_c, ki = th_b / tau_c. */
void nasmc_pid_tune_imc(double th_a, double th_b, double tau_c, double *kp, double *ki);

#ifdef __cplusplus
}
#endif
#endif /* NASMC_CONTROLLER_H */
