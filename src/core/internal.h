/* Private helpers shared by the core's translation units. */
#ifndef NASMC_INTERNAL_H
#define NASMC_INTERNAL_H

#include "nasmc/controller.h"

/* What every law gets: the state d samples ahead (the measured one when
 * d = 0) and both speed references. */
typedef struct {
    const double *x;        /* x(k+d), predicted */
    double x_prev[2];       /* x(k+d-1) */
    double v_prev[2];       /* v(k+d-1): the command applied just before u(k) */
    double x_ref[2];        /* x_ref(k), within max_speed */
    double x_ref_next[2];   /* x_ref(k+1), within max_speed */
    double e[2];            /* x(k) - x_ref(k) */
    double e_integrated[2]; /* what the integrals sum: e plus the mean error
                               of the predictions across the delay */
    int delay;              /* d in effect */
    double s[2];            /* S(k) of (6); the sliding laws' only */
    int freeze;             /* no adaptation this step */
    int learn[2];           /* the sample x(k) may teach that channel */
    double x_meas[2];       /* x(k) as measured */
    double x_meas_prev[2];  /* x(k-1) */
    double v_meas_prev[2];  /* v(k-1): the command that produced x(k) */
} nasmc_step_context;

/* One sample of a law's own model of the robot, as the rollout across the
 * command delay needs it. */
typedef struct {
    const double *x, *x_prev; /* x(j), x(j-1) */
    const double *v_prev, *v; /* v(j-1), v(j) */
    const double *x_ref_next; /* the RBF input x_ref(j+1) */
} nasmc_model_sample;

/* A dynamic law as the step calls it, in this order. A NULL member: the
 * law has no such part. */
typedef struct {
    /* The robot model the law knows (SMC, oracle, PID, kinematic,
     * adaptive); NULL when it is learned (NA-SMC). */
    nasmc_kappa (*known_model)(const nasmc_controller *c);
    /* x(j+1) of the law's model: the rollout across the delay. */
    void (*predict)(const nasmc_controller *c, const nasmc_model_sample *m, double x_next[2]);
    /* g of the law's model per channel: the kinematic gains scale by it. */
    void (*speed_gain)(const nasmc_controller *c, double g[2]);
    /* Learning from x(k) before the command; 1 when the weights moved. */
    int (*adapt)(nasmc_controller *c, const nasmc_step_context *ctx, nasmc_output *out);
    /* The unlimited command; the caller limits it. */
    void (*command)(nasmc_controller *c, const nasmc_step_context *ctx, double u_raw[2],
                    nasmc_output *out);
    /* Learning that needs the limited command (PID integral, adaptive
     * estimate). */
    void (*after_limit)(nasmc_controller *c, const nasmc_step_context *ctx, const int clipped[2]);
    /* After the command went out: the prediction the next adapt checks. */
    void (*after_commit)(nasmc_controller *c, const double x[2]);
    int own_integral; /* keeps e_sum itself (PID): the step does not */
    int estimates;    /* writes out.f_hat, g_hat, delta_hat itself */
} nasmc_law;

/* t0 / design_sample_time: what the per-sample settings are multiplied
 * by at this sample time (exactly 1 at the design's). */
static inline double nasmc_per_sample(const nasmc_settings *s)
{
    return s->t0 / s->design_sample_time;
}

/* The law of a controller type (a valid one). */
const nasmc_law *nasmc_law_of(nasmc_controller_type type);

/* The laws (sliding.c, baselines.c). */
extern const nasmc_law nasmc_law_nasmc, nasmc_law_smc, nasmc_law_oracle;
extern const nasmc_law nasmc_law_pid, nasmc_law_kinematic, nasmc_law_adaptive;

/* Shared by the laws with a known model: (2) with that model. */
void nasmc_predict_known(const nasmc_controller *c, const nasmc_model_sample *m, double x_next[2]);
void nasmc_speed_gain_known(const nasmc_controller *c, double g[2]);
nasmc_kappa nasmc_model_nominal(const nasmc_controller *c);

static inline double nasmc_dot(const double *a, const double *b, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
}
/* Projection onto ||w|| <= bound; 1 when it moved w. */
int nasmc_project_ball(double *w, int n, double bound);
/* P = p0 I. */
void nasmc_rls_reset(double p[NASMC_RLS_PARAMS][NASMC_RLS_PARAMS], double p0);

/* v within [lo, hi]. NaN compares false everywhere: it lands on lo, never
 * passes through. Inline: the firmware model calls it on every candidate. */
static inline double nasmc_clamp(double v, double lo, double hi)
{
    return v >= lo ? (v > hi ? hi : v) : lo;
}

/* NASMC_ERR_INVALID_SETTING, with the message in info if not NULL. */
nasmc_error nasmc_fail(nasmc_error_info *info, const char *fmt, ...);

/* The checks of nasmc_settings_validate for one theta (settings.c). */
nasmc_error nasmc_theta_validate(const nasmc_theta *theta, const char *name,
                                 nasmc_error_info *info);

/* Firmware model (firmware.c). */
void nasmc_firmware_reset(nasmc_controller *c);
void nasmc_firmware_limits_changed(nasmc_controller *c);
/* Step k, x(k) measured: updates the limit detector and the delay
 * estimate; learn[i] says whether x(k) may teach channel i. */
void nasmc_firmware_observe(nasmc_controller *c, const double x[2], int learn[2]);
/* v(k+j), j = 0..d-1: the commands in flight as the firmware will apply
 * them. Returns d. */
int nasmc_firmware_in_flight(const nasmc_controller *c, double v[NASMC_MAX_DELAY_STEPS][2]);
/* u(k) was sent: advances the model to v(k). */
void nasmc_firmware_commit(nasmc_controller *c, const double u[2]);
/* The robot was sent zero for an unknown time. */
void nasmc_firmware_stopped(nasmc_controller *c);
/* A channel's lag run is on: the robot does not follow the model. */
int nasmc_firmware_lagging(const nasmc_controller *c, int channel);
/* Nonzero once the limit detector has put the channel's limit in effect
 * to the test (a ramp followed, or the limit lowered or raised). */
int nasmc_firmware_limit_judged(const nasmc_controller *c, int channel);

/* Swing guard (swing_guard.c). */
void nasmc_swing_guard_reset(nasmc_controller *c);
/* Step k: x_ref(k) of (3) before its clamp to max_speed, and r~(k). */
void nasmc_swing_guard_observe(nasmc_controller *c, const double x_ref[2],
                               const double pose_error[2]);

/* (14) with the reciprocals of scale and sigma^2 precomputed. */
void nasmc_rbf_eval_cached(const nasmc_rbf *rbf, const double inv_scale[NASMC_RBF_INPUTS],
                           const double inv_width2[NASMC_NEURONS],
                           const double in[NASMC_RBF_INPUTS], double out[NASMC_NEURONS]);

/* (3) with cos and sin of the heading already known (the step needs them
 * several times per sample). */
void nasmc_kinematic_control_cs(const nasmc_kinematic_params *p, const double point[3], double c,
                                double s, const double ref_now[2], const double ref_next[2],
                                double x_ref[2], double pose_error[2]);

#endif /* NASMC_INTERNAL_H */
