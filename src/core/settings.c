/* Default settings and their validation. Every default is documented in
 * config/nasmc.yaml; keep the two in step (test_config checks it). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "nasmc/controller.h"

#include "internal.h"

/* Tuned on the scenario matrix (bench/tracking), see config/nasmc.yaml;
 * RLS_FORGETTING on the sweep's seeds 1, 3, 4 (bench/sweep). */
#define ROBUST_GAIN 0.1
#define RBF_F_WIDTH 3.0
#define RLS_FORGETTING 0.99
#define RLS_P0 27.0
#define RLS_MAX_TRACE 1100.0
#define LEAKAGE 1e-5
#define GOVERNOR_MIN_RATE 0.5
#define GOVERNOR_MAX_RATE 1.25
#define GOVERNOR_MAX_LAG 2.0

/* Five centres along the diagonal of the scaled input space, one neuron
 * per operating level from full reverse to full forward; wide enough
 * (sigma 2) that neighbours overlap and phi never vanishes. */
static void default_rbf_diagonal(nasmc_rbf *rbf, const double scale[NASMC_RBF_INPUTS])
{
    static const double kLevel[NASMC_NEURONS] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    int i, j;
    for (i = 0; i < NASMC_RBF_INPUTS; ++i) rbf->scale[i] = scale[i];
    for (j = 0; j < NASMC_NEURONS; ++j) {
        for (i = 0; i < NASMC_RBF_INPUTS; ++i) rbf->centre[j][i] = kLevel[j];
        rbf->width[j] = 2.0;
    }
}

/* A centre at rest, then full forward and full reverse on the linear
 * inputs (x1, x1(k-1), x1ref, u1) and on the angular ones: the linear and
 * the angular speed move the features independently, so the fit can
 * separate f1 (mostly in x1) from f2 (mostly in x2). On the diagonal they
 * only move together, and the least squares residual on the lemniscate
 * stays ~10x the noise. */
static void default_rbf_star(nasmc_rbf *rbf, const double scale[NASMC_RBF_INPUTS], double width)
{
    int i, j;
    for (i = 0; i < NASMC_RBF_INPUTS; ++i) rbf->scale[i] = scale[i];
    for (j = 0; j < NASMC_NEURONS; ++j) {
        for (i = 0; i < NASMC_RBF_INPUTS; ++i) {
            const int angular = i % 2, want_angular = j >= 3;
            const double level = (j % 2 == 1) ? -1.0 : 1.0;
            rbf->centre[j][i] = (j > 0 && angular == want_angular) ? level : 0.0;
        }
        rbf->width[j] = width;
    }
}

/* Sample time, control point, kinematic loop, limits, delay, governor. */
static void default_loop(nasmc_settings *s)
{
    int i;
    s->t0 = 0.1;
    s->design_sample_time = 0.1;
    s->a = 0.2;
    for (i = 0; i < 2; ++i) {
        s->kinematic.gain[i] = 0.15;
        s->kinematic.saturation[i] = 0.05;
    }
    s->kinematic.t0 = s->t0;
    s->kinematic.a = s->a;
    s->kinematic_design_accel[0] = 1.0;
    s->kinematic_design_accel[1] = 5.0;
    s->kinematic_design_gain = 0.2;
    s->kinematic_preview_gain = 0.5;
    s->kinematic_swing_backoff = 0.7;
    s->kinematic_swing_floor = 0.5;

    s->max_speed[0] = 0.75;
    s->max_speed[1] = 1.745;
    s->max_accel[0] = 1.0;
    s->max_accel[1] = 5.0;
    s->delay_steps = NASMC_DELAY_AUTO;
    s->detect_limits = 1;
    s->detect_floor[0] = 0.15;
    s->detect_floor[1] = 1.5;
    s->governor_enabled = 0;
    s->governor_min_rate = GOVERNOR_MIN_RATE;
    s->governor_max_rate = GOVERNOR_MAX_RATE;
    s->governor_max_lag = GOVERNOR_MAX_LAG;
}

/* The sliding surface, the reaching law and the robust term. */
static void default_sliding(nasmc_settings *s)
{
    int i;
    for (i = 0; i < 2; ++i) {
        s->lambda[i] = 1.66;
        s->alpha[i] = 2.0;
        s->alpha_near_width[i] = 0.03;
        s->alpha_near_gain[i] = 2.5;
        s->far_g_floor[i] = 0.3;
        s->far_g_max_ratio[i] = i == 0 ? 3.0 : 0.0;
        s->far_width[i] = 0.1;
        s->eta[i] = 0.01;
        s->boundary_layer[i] = 0.0;
        s->robust_max[i] = 0.05;
    }
    s->robust_enabled = 1;
    s->robust_alpha0 = 0.001;
    s->robust_gain = ROBUST_GAIN;
}

/* The learned model: its structure, the RBF layers, the laws, projection. */
static void default_adaptation(nasmc_settings *s)
{
    /* u(k-1) enters phi on a scale 30 times its range: it stays an input
     * of (14), but phi hardly moves with it, so that the fit gives the
     * response to the command to g_hat (see config/nasmc.yaml). */
    static const double kSpeedScale[NASMC_RBF_INPUTS] = {0.75, 1.745, 0.75, 1.745,
                                                         0.75, 1.745, 22.5, 52.35};
    static const double kSurfaceScale[NASMC_RBF_INPUTS] = {0.1,  0.3,   0.1,  0.3,
                                                           0.75, 1.745, 0.75, 1.745};
    s->f_structure = NASMC_F_RELATIVE;
    s->adaptation_signal = NASMC_ADAPT_SURFACE;
    s->adaptation_law = NASMC_LAW_RLS;
    default_rbf_star(&s->rbf_f, kSpeedScale, RBF_F_WIDTH);
    default_rbf_diagonal(&s->rbf_delta, kSurfaceScale);
    s->gamma_f = 0.2;
    s->gamma_g = 0.5;
    s->gamma_delta = 1e-4;
    s->bound_f = 50.0;
    s->bound_delta = 1.0;
    s->g_min = 0.05;
    s->g_max = 1.0;
    s->g_init[0] = 1.0;
    s->g_init[1] = 1.0;
    s->rls_forgetting = RLS_FORGETTING;
    s->rls_initial_covariance = RLS_P0;
    s->rls_max_trace = RLS_MAX_TRACE;
    /* both channels; the angular spread's floor keeps a turn's model
     * error from looking like a change (NASMC_RLS_CHANGE_ERROR_FLOOR_ANGULAR) */
    s->rls_change_threshold[0] = 4.0;
    s->rls_change_threshold[1] = 4.0;
    s->rls_change_covariance = 0.3;
    s->rls_change_max_delay = 2.0;
    s->leakage = LEAKAGE;
    s->weight_init_std = 0.01;
    s->seed = 1;
}

/* The peers, all from the nominal robot: PID tuned by IMC, SMC's model,
 * the oracle's and adaptive compensation's start. */
static void default_peers(nasmc_settings *s)
{
    const nasmc_theta *nominal = nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
    int i;
    nasmc_pid_tune_imc(nominal->theta[0], nominal->theta[3], 0.3, &s->pid_kp[0], &s->pid_ki[0]);
    nasmc_pid_tune_imc(nominal->theta[1], nominal->theta[5], 0.3, &s->pid_kp[1], &s->pid_ki[1]);
    s->pid_kd[0] = s->pid_kd[1] = 0.0;

    s->nominal_theta = *nominal;
    s->oracle_theta = *nominal;
    s->adaptive_theta_init = *nominal;
    s->adaptive_k[0] = s->adaptive_k[1] = 4.0;
    for (i = 0; i < 6; ++i) {
        s->adaptive_gamma[i] = 2.0;
        s->adaptive_leak[i] = 0.001;
    }
}

void nasmc_settings_default(nasmc_settings *s)
{
    memset(s, 0, sizeof(*s));
    s->type = NASMC_NASMC;
    default_loop(s);
    default_sliding(s);
    default_adaptation(s);
    default_peers(s);
}

void nasmc_pid_tune_imc(double th_a, double th_b, double tau_c, double *kp, double *ki)
{
    /* Channel th_a dx/dt = -th_b x + u is K/(tau s + 1) with K = 1/th_b,
     * tau = th_a/th_b; IMC PI for a first-order lag: kp = tau/(K tau_c),
     * Ti = tau. */
    *kp = th_a / tau_c;
    *ki = th_b / tau_c;
}

nasmc_error nasmc_fail(nasmc_error_info *info, const char *fmt, ...)
{
    if (info) {
        va_list ap;
        va_start(ap, fmt);
        info->code = NASMC_ERR_INVALID_SETTING;
        vsnprintf(info->message, sizeof(info->message), fmt, ap);
        va_end(ap);
    }
    return NASMC_ERR_INVALID_SETTING;
}

/* Checks lo < v < hi (or <= when the bound is inclusive). */
#define REQUIRE(cond, ...)                                                                         \
    do {                                                                                           \
        if (!(cond)) return nasmc_fail(info, __VA_ARGS__);                                         \
    } while (0)

static int finite_positive(double v)
{
    return isfinite(v) && v > 0.0;
}
static int finite_nonneg(double v)
{
    return isfinite(v) && v >= 0.0;
}
static int in_range(double v, double lo, double hi)
{
    return v >= lo && v <= hi;
}

static nasmc_error validate_rbf(const nasmc_rbf *rbf, const char *name, nasmc_error_info *info)
{
    int i, j;
    for (i = 0; i < NASMC_RBF_INPUTS; ++i)
        REQUIRE(finite_positive(rbf->scale[i]) && rbf->scale[i] >= 1e-6 && rbf->scale[i] <= 1e6,
                "%s.scale[%d] must be in [1e-6, 1e6] (got %g)", name, i, rbf->scale[i]);
    for (j = 0; j < NASMC_NEURONS; ++j) {
        REQUIRE(in_range(rbf->width[j], 1e-3, 1e6), "%s.width[%d] must be in [1e-3, 1e6] (got %g)",
                name, j, rbf->width[j]);
        for (i = 0; i < NASMC_RBF_INPUTS; ++i)
            REQUIRE(in_range(rbf->centre[j][i], -1e6, 1e6),
                    "%s.centres[%d][%d] must be in [-1e6, 1e6]", name, j, i);
    }
    return NASMC_OK;
}

nasmc_error nasmc_theta_validate(const nasmc_theta *theta, const char *name, nasmc_error_info *info)
{
    int i;
    for (i = 0; i < 6; ++i)
        REQUIRE(in_range(theta->theta[i], -100.0, 100.0), "%s[%d] must be in [-100, 100] (got %g)",
                name, i, theta->theta[i]);
    REQUIRE(theta->theta[0] >= 1e-3 && theta->theta[1] >= 1e-3,
            "%s[0] and [1] (th1, th2) must be >= 1e-3 s", name);
    return NASMC_OK;
}

/* Sample time, control point, kinematic controller (3), limits, the
 * firmware model and the reference governor. */
static nasmc_error validate_loop(const nasmc_settings *s, nasmc_error_info *info)
{
    int i;
    REQUIRE((int)s->type >= 0 && s->type < NASMC_CONTROLLER_TYPE_COUNT,
            "controller type %d is unknown", (int)s->type);
    REQUIRE(isfinite(s->t0) && s->t0 >= 1e-4 && s->t0 <= 10.0,
            "sample_time must be in [1e-4, 10] s (got %g)", s->t0);
    REQUIRE(isfinite(s->design_sample_time) && s->design_sample_time >= 1e-4 &&
                s->design_sample_time <= 10.0,
            "design_sample_time must be in [1e-4, 10] s (got %g)", s->design_sample_time);
    REQUIRE(isfinite(s->a) && s->a >= 0.01 && s->a <= 2.0,
            "control_point_offset must be in [0.01, 2] m (got %g)", s->a);
    /* Upper bounds are far beyond any robot; they keep products such as
     * gamma * S * phi and 1/g_hat finite whatever the file says. */
    REQUIRE(isfinite(s->kinematic_design_gain) && s->kinematic_design_gain > 0.0 &&
                s->kinematic_design_gain <= 1e3,
            "kinematic.design_gain must be in (0, 1e3] (got %g)", s->kinematic_design_gain);
    REQUIRE(in_range(s->kinematic_preview_gain, 0.0, 2.0),
            "kinematic.preview_gain must be in [0, 2] (got %g)", s->kinematic_preview_gain);
    REQUIRE(isfinite(s->kinematic_swing_backoff) && s->kinematic_swing_backoff > 0.0 &&
                s->kinematic_swing_backoff <= 1.0,
            "kinematic.swing_backoff must be in (0, 1] (got %g)", s->kinematic_swing_backoff);
    REQUIRE(isfinite(s->kinematic_swing_floor) && s->kinematic_swing_floor > 0.0 &&
                s->kinematic_swing_floor <= 1.0,
            "kinematic.swing_floor must be in (0, 1] (got %g)", s->kinematic_swing_floor);
    for (i = 0; i < 2; ++i) {
        REQUIRE(isfinite(s->kinematic.gain[i]) && s->kinematic.gain[i] > 0.0 &&
                    s->kinematic.gain[i] <= 1.0,
                "kinematic.gain[%d] must be in (0, 1] (got %g)", i, s->kinematic.gain[i]);
        REQUIRE(finite_positive(s->kinematic.saturation[i]) && s->kinematic.saturation[i] <= 100.0,
                "kinematic.saturation[%d] must be in (0, 100] m (got %g)", i,
                s->kinematic.saturation[i]);
        REQUIRE(finite_positive(s->kinematic_design_accel[i]) &&
                    s->kinematic_design_accel[i] <= 1e4,
                "kinematic.design_accel[%d] must be in (0, 1e4] (got %g)", i,
                s->kinematic_design_accel[i]);
        REQUIRE(finite_positive(s->max_speed[i]) && s->max_speed[i] <= 100.0,
                "limits.max_speed[%d] must be in (0, 100] (got %g)", i, s->max_speed[i]);
        REQUIRE(finite_positive(s->max_accel[i]) && s->max_accel[i] <= 1e4,
                "limits.max_accel[%d] must be in (0, 1e4] (got %g)", i, s->max_accel[i]);
        REQUIRE(isfinite(s->detect_floor[i]) && s->detect_floor[i] >= 0.0 &&
                    s->detect_floor[i] <= 1e4,
                "limits.detect_floor[%d] must be in [0, 1e4] (got %g)", i, s->detect_floor[i]);
    }
    REQUIRE(s->delay_steps == NASMC_DELAY_AUTO ||
                (s->delay_steps >= 0 && s->delay_steps <= NASMC_MAX_DELAY_STEPS),
            "delay_steps must be auto or in [0, %d] (got %d)", NASMC_MAX_DELAY_STEPS,
            s->delay_steps);
    REQUIRE(s->detect_limits == 0 || s->detect_limits == 1, "limits.detect must be 0 or 1 (got %d)",
            s->detect_limits);
    REQUIRE(s->governor_enabled == 0 || s->governor_enabled == 1,
            "governor.enabled must be 0 or 1 (got %d)", s->governor_enabled);
    REQUIRE(isfinite(s->governor_min_rate) && s->governor_min_rate >= 0.05 &&
                s->governor_min_rate <= 1.0,
            "governor.min_rate must be in [0.05, 1] (got %g)", s->governor_min_rate);
    REQUIRE(in_range(s->governor_max_rate, 1.0, 4.0),
            "governor.max_rate must be in [1, 4] (got %g)", s->governor_max_rate);
    REQUIRE(isfinite(s->governor_max_lag) && s->governor_max_lag > 0.0 &&
                s->governor_max_lag <= 60.0,
            "governor.max_lag must be in (0, 60] s (got %g)", s->governor_max_lag);
    return NASMC_OK;
}

/* Sliding surface (6), reaching law (11) and the robust term (46). The
 * paper asks |alpha_i| <= 1; what the discrete law needs is alpha_i T0 <= 1
 * (S(k+1) = (1 - alpha T0) S(k) without the other terms). */
static nasmc_error validate_sliding(const nasmc_settings *s, nasmc_error_info *info)
{
    int i;
    for (i = 0; i < 2; ++i) {
        REQUIRE(finite_nonneg(s->lambda[i]) && s->lambda[i] * s->t0 <= 1.0,
                "sliding.lambda[%d] must be >= 0 with lambda*T0 <= 1 (got %g)", i, s->lambda[i]);
        REQUIRE(finite_positive(s->alpha[i]) && s->alpha[i] * s->t0 <= 1.0,
                "sliding.alpha[%d] must be > 0 with alpha*T0 <= 1 (got %g)", i, s->alpha[i]);
        REQUIRE(in_range(s->alpha_near_gain[i], 1.0, 1e3),
                "sliding.alpha_near_gain[%d] must be in [1, 1e3] (got %g)", i,
                s->alpha_near_gain[i]);
        REQUIRE(in_range(s->far_g_floor[i], 0.0, 1e3),
                "sliding.far_g_floor[%d] must be in [0, 1e3] (got %g)", i, s->far_g_floor[i]);
        REQUIRE(s->far_g_max_ratio[i] == 0.0 || in_range(s->far_g_max_ratio[i], 1.0, 1e3),
                "sliding.far_g_max_ratio[%d] must be 0 or in [1, 1e3] (got %g)", i,
                s->far_g_max_ratio[i]);
        REQUIRE(finite_positive(s->far_width[i]) && s->far_width[i] <= 1e3,
                "sliding.far_width[%d] must be in (0, 1e3] (got %g)", i, s->far_width[i]);
        REQUIRE(finite_positive(s->alpha_near_width[i]) && s->alpha_near_width[i] <= 1e3,
                "sliding.alpha_near_width[%d] must be in (0, 1e3] (got %g)", i,
                s->alpha_near_width[i]);
        REQUIRE(in_range(s->eta[i], 0.0, 1e3), "sliding.eta[%d] must be in [0, 1e3] (got %g)", i,
                s->eta[i]);
        REQUIRE(in_range(s->boundary_layer[i], 0.0, 1e3),
                "sliding.boundary_layer[%d] must be in [0, 1e3] (got %g)", i, s->boundary_layer[i]);
        REQUIRE(finite_positive(s->robust_max[i]) && s->robust_max[i] <= 1e3,
                "robust.max[%d] must be in (0, 1e3] (got %g)", i, s->robust_max[i]);
    }
    REQUIRE(s->robust_enabled == 0 || s->robust_enabled == 1,
            "robust.enabled must be 0 or 1 (got %d)", s->robust_enabled);
    REQUIRE(in_range(s->robust_alpha0, 0.0, 1e3), "robust.alpha0 must be in [0, 1e3] (got %g)",
            s->robust_alpha0);
    REQUIRE(isfinite(s->robust_gain) && s->robust_gain > 0.0 && s->robust_gain <= 1.0,
            "robust.gain must be in (0, 1] (got %g)", s->robust_gain);
    return NASMC_OK;
}

/* The approximators (14)-(19), their adaptation and the set chi_W. */
static nasmc_error validate_adaptation(const nasmc_settings *s, nasmc_error_info *info)
{
    nasmc_error err;
    int i;
    REQUIRE(in_range(s->g_min, 1e-3, 1e3), "projection.g_min must be in [1e-3, 1e3] (got %g)",
            s->g_min);
    REQUIRE(in_range(s->g_max, s->g_min, 1e3) && s->g_max > s->g_min,
            "projection.g_max must be in (g_min, 1e3] (got %g, g_min %g)", s->g_max, s->g_min);
    REQUIRE(nasmc_settings_g_min(s) < s->g_max,
            "projection.g_min at this sample_time (g_min sample_time / design_sample_time = %g) "
            "must be below g_max %g",
            nasmc_settings_g_min(s), s->g_max);
    for (i = 0; i < 2; ++i)
        REQUIRE(in_range(s->g_init[i], nasmc_settings_g_min(s), s->g_max),
                "adaptation.g_init[%d] must be in [g_min, g_max] = [%g, %g] at this sample_time "
                "(got %g)",
                i, nasmc_settings_g_min(s), s->g_max, s->g_init[i]);
    REQUIRE(s->f_structure == NASMC_F_INCREMENT || s->f_structure == NASMC_F_PLAIN ||
                s->f_structure == NASMC_F_RELATIVE,
            "f_structure %d is unknown", (int)s->f_structure);
    REQUIRE(s->adaptation_signal == NASMC_ADAPT_SURFACE ||
                s->adaptation_signal == NASMC_ADAPT_PREDICTION,
            "adaptation.signal %d is unknown", (int)s->adaptation_signal);
    REQUIRE(s->adaptation_law == NASMC_LAW_GRADIENT || s->adaptation_law == NASMC_LAW_RLS,
            "adaptation.law %d is unknown", (int)s->adaptation_law);
    REQUIRE(in_range(s->leakage, 0.0, 0.1), "adaptation.leakage must be in [0, 0.1] (got %g)",
            s->leakage);
    /* mu < 0.5 forgets within two samples: no longer a fit. */
    REQUIRE(in_range(s->rls_forgetting, 0.5, 1.0),
            "adaptation.rls_forgetting must be in [0.5, 1] (got %g)", s->rls_forgetting);
    REQUIRE(finite_positive(s->rls_initial_covariance) && s->rls_initial_covariance <= 1e6,
            "adaptation.rls_initial_covariance must be in (0, 1e6] (got %g)",
            s->rls_initial_covariance);
    /* P(0) = p0 I must itself lie under the cap. */
    REQUIRE(isfinite(s->rls_max_trace) &&
                s->rls_max_trace >= NASMC_RLS_PARAMS * s->rls_initial_covariance &&
                s->rls_max_trace <= 1e9,
            "adaptation.rls_max_trace must be in [%d * rls_initial_covariance, 1e9] "
            "(got %g)",
            NASMC_RLS_PARAMS, s->rls_max_trace);
    for (i = 0; i < 2; ++i)
        REQUIRE(s->rls_change_threshold[i] == 0.0 || in_range(s->rls_change_threshold[i], 1.0, 1e3),
                "adaptation.rls_change_threshold[%d] must be 0 or in [1, 1e3] (got %g)", i,
                s->rls_change_threshold[i]);
    REQUIRE(finite_positive(s->rls_change_covariance) && s->rls_change_covariance <= 1e3,
            "adaptation.rls_change_covariance must be in (0, 1e3] (got %g)",
            s->rls_change_covariance);
    REQUIRE(in_range(s->rls_change_max_delay, 0.0, NASMC_MAX_DELAY_STEPS),
            "adaptation.rls_change_max_delay must be in [0, %d] samples (got %g)",
            NASMC_MAX_DELAY_STEPS, s->rls_change_max_delay);
    err = validate_rbf(&s->rbf_f, "rbf_f", info);
    if (err != NASMC_OK) return err;
    err = validate_rbf(&s->rbf_delta, "rbf_delta", info);
    if (err != NASMC_OK) return err;
    REQUIRE(in_range(s->gamma_f, 0.0, 100.0), "adaptation.gamma_f must be in [0, 100] (got %g)",
            s->gamma_f);
    REQUIRE(in_range(s->gamma_g, 0.0, 100.0), "adaptation.gamma_g must be in [0, 100] (got %g)",
            s->gamma_g);
    REQUIRE(in_range(s->gamma_delta, 0.0, 100.0),
            "adaptation.gamma_delta must be in [0, 100] (got %g)", s->gamma_delta);
    /* Below 1e-6 m/s a bound means no network at all, and its square
     * (the projection compares squared norms) would lose precision. */
    REQUIRE(in_range(s->bound_f, 1e-6, 1e3), "projection.bound_f must be in [1e-6, 1e3] (got %g)",
            s->bound_f);
    REQUIRE(in_range(s->bound_delta, 1e-6, 1e3),
            "projection.bound_delta must be in [1e-6, 1e3] (got %g)", s->bound_delta);
    REQUIRE(finite_nonneg(s->weight_init_std),
            "adaptation.weight_init_std must be finite and >= 0 (got %g)", s->weight_init_std);
    return NASMC_OK;
}

/* The peers' gains and the robot models. */
static nasmc_error validate_baselines(const nasmc_settings *s, nasmc_error_info *info)
{
    nasmc_error err;
    int i;
    for (i = 0; i < 2; ++i) {
        REQUIRE(in_range(s->pid_kp[i], 0.0, 1e3), "pid.kp[%d] must be in [0, 1e3] (got %g)", i,
                s->pid_kp[i]);
        REQUIRE(in_range(s->pid_ki[i], 0.0, 1e3), "pid.ki[%d] must be in [0, 1e3] (got %g)", i,
                s->pid_ki[i]);
        REQUIRE(in_range(s->pid_kd[i], 0.0, 1e3), "pid.kd[%d] must be in [0, 1e3] (got %g)", i,
                s->pid_kd[i]);
        REQUIRE(finite_positive(s->adaptive_k[i]) && s->adaptive_k[i] * s->t0 <= 1.0,
                "adaptive.k[%d] must be > 0 with k*T0 <= 1 (got %g)", i, s->adaptive_k[i]);
    }
    for (i = 0; i < 6; ++i) {
        REQUIRE(in_range(s->adaptive_gamma[i], 0.0, 1e3),
                "adaptive.gamma[%d] must be in [0, 1e3] (got %g)", i, s->adaptive_gamma[i]);
        /* theta += T0 Gamma (... - L theta): stable leakage needs
         * T0 Gamma L < 1. */
        REQUIRE(finite_nonneg(s->adaptive_leak[i]) &&
                    s->t0 * s->adaptive_gamma[i] * s->adaptive_leak[i] < 1.0,
                "adaptive.leak[%d] must be >= 0 with T0*gamma*leak < 1 (got %g)", i,
                s->adaptive_leak[i]);
    }
    err = nasmc_theta_validate(&s->oracle_theta, "oracle.theta", info);
    if (err != NASMC_OK) return err;
    err = nasmc_theta_validate(&s->nominal_theta, "nominal.theta", info);
    if (err != NASMC_OK) return err;
    return nasmc_theta_validate(&s->adaptive_theta_init, "adaptive.theta_init", info);
}

nasmc_error nasmc_settings_validate(const nasmc_settings *s, nasmc_error_info *info)
{
    nasmc_error err;
    if (info) {
        info->code = NASMC_OK;
        info->message[0] = '\0';
    }
    if (!s) {
        if (info) {
            info->code = NASMC_ERR_NULL;
            snprintf(info->message, sizeof(info->message), "settings is NULL");
        }
        return NASMC_ERR_NULL;
    }
    err = validate_loop(s, info);
    if (err == NASMC_OK) err = validate_sliding(s, info);
    if (err == NASMC_OK) err = validate_adaptation(s, info);
    if (err == NASMC_OK) err = validate_baselines(s, info);
    return err;
}

double nasmc_settings_g_min(const nasmc_settings *s)
{
    return s->g_min * nasmc_per_sample(s);
}
