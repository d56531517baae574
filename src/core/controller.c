/* The cascade step: kinematic controller (3), a dynamic law, limits, and
 * the controller's life cycle. The sliding-mode laws live in sliding.c,
 * the baselines in baselines.c; doc/design.md gives the causal order. */
#include "nasmc/controller.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "nasmc/plant.h"

static const char *const kTypeName[NASMC_CONTROLLER_TYPE_COUNT] = {
    "nasmc", "smc", "pid", "kinematic", "oracle", "adaptive"};

const char *nasmc_controller_type_name(nasmc_controller_type t)
{
    if ((int)t < 0 || t >= NASMC_CONTROLLER_TYPE_COUNT) return "unknown";
    return kTypeName[t];
}

nasmc_controller_type nasmc_controller_type_from_name(const char *name)
{
    int i;
    if (!name) return NASMC_CONTROLLER_TYPE_COUNT;
    for (i = 0; i < NASMC_CONTROLLER_TYPE_COUNT; ++i)
        if (strcmp(name, kTypeName[i]) == 0) return (nasmc_controller_type)i;
    return NASMC_CONTROLLER_TYPE_COUNT;
}

/* Projection onto ||w|| <= bound (Sec. 4.3): radial, keeps the direction.
 * A row that overflowed has no direction left: it restarts from zero. */
int nasmc_project_ball(double *w, int n, double bound)
{
    const double norm2 = nasmc_dot(w, w, n);
    double norm;
    int i;
    if (norm2 <= bound * bound) return 0; /* the common case: no sqrt */
    norm = sqrt(norm2);
    for (i = 0; i < n; ++i) w[i] = isfinite(norm) ? w[i] * (bound / norm) : 0.0;
    return 1;
}

void nasmc_rls_reset(double p[NASMC_RLS_PARAMS][NASMC_RLS_PARAMS], double p0)
{
    int j, l;
    for (j = 0; j < NASMC_RLS_PARAMS; ++j)
        for (l = 0; l < NASMC_RLS_PARAMS; ++l) p[j][l] = j == l ? p0 : 0.0;
}

const nasmc_law *nasmc_law_of(nasmc_controller_type type)
{
    switch (type) {
    case NASMC_NASMC: return &nasmc_law_nasmc;
    case NASMC_SMC: return &nasmc_law_smc;
    case NASMC_PID: return &nasmc_law_pid;
    case NASMC_ORACLE: return &nasmc_law_oracle;
    case NASMC_ADAPTIVE: return &nasmc_law_adaptive;
    case NASMC_KINEMATIC:
    default: return &nasmc_law_kinematic;
    }
}

static void nasmc_cache_init(nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    const nasmc_rbf *rbf[2] = {&s->rbf_f, &s->rbf_delta};
    int n, i;
    for (i = 0; i < 2; ++i) c->cache.rho[i] = s->lambda[i] * s->t0 - 1.0;
    c->cache.inv_forgetting = 1.0 / s->rls_forgetting;
    c->cache.swing_window = (int)floor(NASMC_SWING_WINDOW / s->t0 + 0.5);
    c->cache.swing_warmup = (int)floor(NASMC_SWING_WARMUP / s->t0 + 0.5);
    for (n = 0; n < 2; ++n) {
        for (i = 0; i < NASMC_RBF_INPUTS; ++i) c->cache.inv_scale[n][i] = 1.0 / rbf[n]->scale[i];
        for (i = 0; i < NASMC_NEURONS; ++i)
            c->cache.inv_width2[n][i] = 1.0 / (rbf[n]->width[i] * rbf[n]->width[i]);
    }
}

static nasmc_error null_argument(nasmc_error_info *info, const char *what)
{
    if (info) {
        info->code = NASMC_ERR_NULL;
        snprintf(info->message, sizeof(info->message), "%s is NULL", what);
    }
    return NASMC_ERR_NULL;
}

/* Validated settings in place, with the constants derived from them. */
static void install_settings(nasmc_controller *c, const nasmc_settings *s)
{
    c->settings = *s;
    c->settings.kinematic.t0 = s->t0;
    c->settings.kinematic.a = s->a;
    nasmc_cache_init(c);
}

nasmc_error nasmc_controller_init(nasmc_controller *c, const nasmc_settings *s,
                                  nasmc_error_info *info)
{
    nasmc_error err;
    if (!c) return null_argument(info, "controller");
    err = nasmc_settings_validate(s, info);
    if (err != NASMC_OK) return err;
    install_settings(c, s);
    nasmc_controller_reset(c);
    return NASMC_OK;
}

void nasmc_controller_reset(nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    uint64_t rng = s->seed;
    int i, j;
    memset(st, 0, sizeof(*st));
    /* The paper starts from random weights; seeded so runs repeat. */
    for (i = 0; i < 2; ++i)
        for (j = 0; j < NASMC_NEURONS; ++j)
            st->w_f[i][j] = s->weight_init_std * nasmc_rng_normal(&rng);
    for (i = 0; i < 2; ++i)
        for (j = 0; j < NASMC_NEURONS; ++j)
            st->w_delta[i][j] = s->weight_init_std * nasmc_rng_normal(&rng);
    /* The seeded draw starts inside chi_W like every later weight. */
    for (i = 0; i < 2; ++i) {
        nasmc_project_ball(st->w_f[i], NASMC_NEURONS, s->bound_f);
        nasmc_project_ball(st->w_delta[i], NASMC_NEURONS, s->bound_delta);
    }
    st->w_g[0] = s->g_init[0];
    st->w_g[1] = s->g_init[1];
    for (i = 0; i < 2; ++i) nasmc_rls_reset(st->rls_cov[i], s->rls_initial_covariance);
    for (i = 0; i < 2; ++i)
        st->rls_error_var[i] = NASMC_RLS_CHANGE_ERROR_INIT * NASMC_RLS_CHANGE_ERROR_INIT;
    for (i = 0; i < 6; ++i) st->theta_hat[i] = s->adaptive_theta_init.theta[i];
    nasmc_firmware_reset(c);
    nasmc_swing_guard_reset(c);
    st->reference_rate = 1.0;
}

static int same_limits(const nasmc_settings *a, const nasmc_settings *b)
{
    int i;
    for (i = 0; i < 2; ++i)
        if (a->max_speed[i] != b->max_speed[i] || a->max_accel[i] != b->max_accel[i]) return 0;
    return a->delay_steps == b->delay_steps;
}

/* The learned weights brought into the set chi_W of the settings in
 * effect (a no-op unless its bounds shrank). */
static void keep_weights_in_bounds(nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    int i;
    for (i = 0; i < 2; ++i) {
        nasmc_project_ball(st->w_f[i], NASMC_NEURONS, s->bound_f);
        nasmc_project_ball(st->w_delta[i], NASMC_NEURONS, s->bound_delta);
        st->w_g[i] = nasmc_clamp(st->w_g[i], nasmc_settings_g_min(s), s->g_max);
    }
}

static nasmc_error change_settings(nasmc_controller *c, const nasmc_settings *s, int limits_restart,
                                   nasmc_error_info *info)
{
    nasmc_error err = nasmc_settings_validate(s, info);
    int guard_restart;
    if (err != NASMC_OK) return err;
    if (s->type != c->settings.type)
        return nasmc_fail(info, "controller type %s -> %s needs nasmc_controller_init",
                          nasmc_controller_type_name(c->settings.type),
                          nasmc_controller_type_name(s->type));
    if (s->t0 != c->settings.t0)
        return nasmc_fail(info, "sample_time %g -> %g needs nasmc_controller_init", c->settings.t0,
                          s->t0);
    limits_restart = limits_restart || !same_limits(s, &c->settings);
    /* the guard's evidence was gathered against the old limits */
    guard_restart = limits_restart ||
                    s->kinematic_swing_backoff != c->settings.kinematic_swing_backoff ||
                    s->kinematic_swing_floor != c->settings.kinematic_swing_floor;
    install_settings(c, s);
    keep_weights_in_bounds(c);
    if (limits_restart) nasmc_firmware_limits_changed(c);
    if (guard_restart) nasmc_swing_guard_reset(c);
    return NASMC_OK;
}

nasmc_error nasmc_controller_update_settings(nasmc_controller *c, const nasmc_settings *s,
                                             nasmc_error_info *info)
{
    if (!c) return null_argument(info, "controller");
    if (!s) return null_argument(info, "settings");
    return change_settings(c, s, 0, info);
}

nasmc_error nasmc_controller_set_limits(nasmc_controller *c, const double max_speed[2],
                                        const double max_accel[2], nasmc_error_info *info)
{
    nasmc_settings s;
    if (!c || !max_speed || !max_accel) return null_argument(info, "controller or limits");
    s = c->settings;
    s.max_speed[0] = max_speed[0];
    s.max_speed[1] = max_speed[1];
    s.max_accel[0] = max_accel[0];
    s.max_accel[1] = max_accel[1];
    return change_settings(c, &s, 1, info);
}

/* Rows of a weight matrix: finite and inside the ball of radius bound
 * (with a relative margin for the rounding of a saved file). */
static nasmc_error check_weight_rows(const double *w, double bound, const char *name,
                                     nasmc_error_info *info)
{
    int i, j;
    for (i = 0; i < 2; ++i) {
        const double *row = w + i * NASMC_NEURONS;
        double norm;
        for (j = 0; j < NASMC_NEURONS; ++j)
            if (!isfinite(row[j])) return nasmc_fail(info, "%s[%d][%d] is not finite", name, i, j);
        norm = sqrt(nasmc_dot(row, row, NASMC_NEURONS));
        if (norm > bound * (1.0 + 1e-12))
            return nasmc_fail(info,
                              "%s row %d has norm %g, outside the projection bound %g "
                              "of the settings",
                              name, i, norm, bound);
    }
    return NASMC_OK;
}

nasmc_error nasmc_controller_set_weights(nasmc_controller *c, int neurons, const double *w_f,
                                         const double w_g[2], const double *w_delta,
                                         nasmc_error_info *info)
{
    const nasmc_settings *s;
    nasmc_error err;
    int i;
    if (!c || !w_f || !w_g || !w_delta) return null_argument(info, "controller or weights");
    s = &c->settings;
    if (neurons != NASMC_NEURONS)
        return nasmc_fail(info, "weights for %d neurons, the controller has %d", neurons,
                          NASMC_NEURONS);
    for (i = 0; i < 2; ++i)
        if (!(w_g[i] >= nasmc_settings_g_min(s) && w_g[i] <= s->g_max))
            return nasmc_fail(info,
                              "g_hat outside [g_min, g_max] of the settings "
                              "(g_hat[%d] = %g, range [%g, %g])",
                              i, w_g[i], nasmc_settings_g_min(s), s->g_max);
    /* Weights trained under a larger bound lie outside this controller's
     * chi_W: they are another configuration's, not these. */
    err = check_weight_rows(w_f, s->bound_f, "W_f", info);
    if (err != NASMC_OK) return err;
    err = check_weight_rows(w_delta, s->bound_delta, "W_delta", info);
    if (err != NASMC_OK) return err;
    memcpy(c->state.w_f, w_f, sizeof(c->state.w_f));
    memcpy(c->state.w_g, w_g, sizeof(c->state.w_g));
    memcpy(c->state.w_delta, w_delta, sizeof(c->state.w_delta));
    if (info) {
        info->code = NASMC_OK;
        info->message[0] = '\0';
    }
    return NASMC_OK;
}

nasmc_error nasmc_controller_set_oracle_theta(nasmc_controller *c, const nasmc_theta *theta,
                                              nasmc_error_info *info)
{
    nasmc_error err;
    if (!c || !theta) return null_argument(info, "controller or theta");
    err = nasmc_theta_validate(theta, "oracle.theta", info);
    if (err != NASMC_OK) return err;
    c->settings.oracle_theta = *theta;
    return NASMC_OK;
}

void nasmc_input_fill(nasmc_input *in, const double pose[3], const double speed[2],
                      const nasmc_trajectory *trajectory, double time, double spacing)
{
    memset(in, 0, sizeof(*in));
    memcpy(in->pose, pose, sizeof(in->pose));
    memcpy(in->speed, speed, sizeof(in->speed));
    nasmc_trajectory_samples(trajectory, time, spacing, in->ref, NASMC_REF_SAMPLES);
    in->ref_count = NASMC_REF_SAMPLES;
}

static const char *const kStatusName[NASMC_STATUS_BIT_COUNT] = {
    "input_rejected", "speed_limited",     "accel_limited", "weights_projected",
    "g_clamped",      "adaptation_frozen", "ref_limited",   "output_guarded",
    "limit_observed", "governor_active",   "model_changed", "pose_loop_backed_off"};

const char *nasmc_status_bit_name(int bit)
{
    return bit >= 0 && bit < NASMC_STATUS_BIT_COUNT ? kStatusName[bit] : NULL;
}

static int all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int all_within(const double *v, int n, double bound)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!(fabs(v[i]) <= bound)) return 0;
    return 1;
}

/* Finite and physically possible: a measured speed beyond ten times the
 * robot's limit, or a pose or reference beyond NASMC_MAX_COORDINATE, is a
 * corrupted sample, and taking it would saturate the learning state. */
static int input_plausible(const nasmc_controller *c, const nasmc_input *in)
{
    const nasmc_settings *s = &c->settings;
    const int refs = in->ref_count == 0 ? 3 : in->ref_count;
    return refs >= 3 && refs <= NASMC_REF_SAMPLES && all_finite(in->pose, 3) &&
           all_finite(in->speed, 2) && all_finite(&in->ref[0][0], 2 * refs) &&
           all_within(in->pose, 3, NASMC_MAX_COORDINATE) &&
           all_within(&in->ref[0][0], 2 * refs, NASMC_MAX_COORDINATE) &&
           fabs(in->speed[0]) <= NASMC_SPEED_PLAUSIBILITY * s->max_speed[0] &&
           fabs(in->speed[1]) <= NASMC_SPEED_PLAUSIBILITY * s->max_speed[1];
}

static void weight_norms(const nasmc_state *st, nasmc_output *out)
{
    out->weight_norm_f = sqrt(nasmc_dot(st->w_f[0], st->w_f[0], 2 * NASMC_NEURONS));
    out->weight_norm_g = sqrt(nasmc_dot(st->w_g, st->w_g, 2));
    out->weight_norm_delta = sqrt(nasmc_dot(st->w_delta[0], st->w_delta[0], 2 * NASMC_NEURONS));
}

void nasmc_controller_notify_stopped(nasmc_controller *c)
{
    nasmc_state *st = &c->state;
    /* The firmware ramps down from wherever it was: the next step takes
     * its setpoint from the measured speed and learns nothing until the
     * commands in flight are the controller's again. */
    nasmc_firmware_stopped(c);
    st->u_prev[0] = st->u_prev[1] = 0.0;
    st->clipped_prev[0] = st->clipped_prev[1] = 0;
    st->have_prev = 0;
    st->x_ahead_sent_count = 0;
}

static void fill_firmware_outputs(const nasmc_controller *c, nasmc_output *out)
{
    const nasmc_state *st = &c->state;
    int i;
    for (i = 0; i < 2; ++i) {
        out->accel_limit[i] = st->fw.accel_limit[i];
        if (st->fw.accel_limit[i] < c->settings.max_accel[i])
            out->status |= NASMC_STATUS_LIMIT_OBSERVED;
    }
    out->delay_steps = st->fw.delay;
    out->reference_rate = st->reference_rate;
    out->reference_lag = st->reference_lag;
    out->kinematic_scale = st->kinematic_scale;
    if (st->kinematic_scale < 1.0) out->status |= NASMC_STATUS_POSE_LOOP_BACKED_OFF;
}

static void reject(nasmc_controller *c, nasmc_output *out)
{
    nasmc_state *st = &c->state;
    static const double kZero[2] = {0.0, 0.0};
    int i;
    out->status = NASMC_STATUS_INPUT_REJECTED | NASMC_STATUS_ADAPTATION_FROZEN;
    out->g_hat[0] = st->w_g[0];
    out->g_hat[1] = st->w_g[1];
    weight_norms(st, out);
    /* The zero goes out like any command: the firmware ramps down to it. */
    nasmc_firmware_commit(c, kZero);
    for (i = 0; i < 2; ++i)
        if (st->fw.quiet[i] < st->fw.delay + 2) st->fw.quiet[i] = st->fw.delay + 2;
    st->u_prev[0] = st->u_prev[1] = 0.0;
    st->clipped_prev[0] = st->clipped_prev[1] = 0;
    st->have_prev = 0;
    st->x_ahead_sent_count = 0;
    fill_firmware_outputs(c, out);
}

/* r_ref(k+j): given for j < ref_count (3 when 0), extrapolated along the
 * last given segment beyond. */
static void reference_ahead(const nasmc_input *in, int j, double r[2])
{
    const int n = in->ref_count >= 3 && in->ref_count <= NASMC_REF_SAMPLES ? in->ref_count : 3;
    int i;
    for (i = 0; i < 2; ++i)
        r[i] = j < n ? in->ref[j][i]
                     : in->ref[n - 1][i] + (j - n + 1) * (in->ref[n - 1][i] - in->ref[n - 2][i]);
}

/* Pose of the control point one sample on, eq. (1) without slip. */
static void point_step(double a, double t0, const double p[3], const double x[2], double next[3])
{
    const double cs = cos(p[2]), sn = sin(p[2]);
    next[0] = p[0] + t0 * (cs * x[0] - a * sn * x[1]);
    next[1] = p[1] + t0 * (sn * x[0] + a * cs * x[1]);
    next[2] = p[2] + t0 * x[1];
}

/* Gain and saturation of (3) for the robot as it is now: times the swing
 * guard's factor, and scaled by the square root of the smallest of limit
 * in effect / design_accel and the law's g / design_gain, so the pose
 * loop stays slower than the robot. */
static nasmc_kinematic_params kinematic_in_effect(const nasmc_controller *c, const double g[2])
{
    const nasmc_settings *s = &c->settings;
    nasmc_kinematic_params kin = s->kinematic;
    const double per_sample = nasmc_per_sample(s);
    double ratio = 1.0;
    int i;
    for (i = 0; i < 2; ++i) {
        kin.gain[i] = fmin(1.0, kin.gain[i] * per_sample) * c->state.kinematic_scale;
        kin.saturation[i] *= per_sample * c->state.kinematic_scale;
    }
    for (i = 0; i < 2; ++i) {
        const double r = c->state.fw.accel_limit[i] / s->kinematic_design_accel[i];
        if (r < ratio) ratio = r;
    }
    /* a sluggish robot (a small g = T0/theta1, or a heavy load) needs a
     * slower pose loop too */
    for (i = 0; i < 2; ++i) {
        const double r = g[i] / (s->kinematic_design_gain * per_sample);
        if (r < ratio) ratio = r;
    }
    if (ratio < 1.0) {
        const double scale = sqrt(ratio);
        for (i = 0; i < 2; ++i) {
            kin.gain[i] *= scale;
            kin.saturation[i] *= scale;
        }
    }
    return kin;
}

/* The speeds and the control point d samples ahead, rolled out from the
 * measurement with the law's model and the commands in flight v. */
static void roll_out(const nasmc_controller *c, const nasmc_law *law, int d,
                     double v[NASMC_MAX_DELAY_STEPS][2], double point[3], double x[2],
                     double x_prev[2], double v_prev[2])
{
    const nasmc_settings *s = &c->settings;
    int i, j;
    for (j = 0; j < d; ++j) {
        double x_next[2], point_next[3];
        /* x_ref(k+1) is only an RBF input here: the one of k-1 */
        const nasmc_model_sample m = {x, x_prev, v_prev, v[j], c->state.x_ref_next_prev};
        law->predict(c, &m, x_next);
        point_step(s->a, s->t0, point, x, point_next);
        memcpy(point, point_next, sizeof(point_next));
        for (i = 0; i < 2; ++i) {
            x_prev[i] = x[i];
            x[i] = nasmc_clamp(x_next[i], -NASMC_SPEED_PLAUSIBILITY * s->max_speed[i],
                               NASMC_SPEED_PLAUSIBILITY * s->max_speed[i]);
            v_prev[i] = v[j][i];
        }
    }
}

/* Corner preview: the samples L that (3) looks beyond the delay. The
 * reference's largest change of velocity in one sample, over the samples
 * given, against what the robot can change its speed by in one: the
 * linear limit in effect, or less on a robot that even with the command
 * at max_speed closes only g of that gap a sample (a heavy load). A
 * smooth path gives L = 0, a corner the robot needs several samples for
 * gives L > 0 from when it is in sight. L falls by one a sample once the
 * corner is passed, so x_ref does not jump mid-turn. */
static int preview_steps(nasmc_controller *c, const nasmc_input *in, int d, const double g[2])
{
    const nasmc_settings *s = &c->settings;
    double speed_step;
    const int n = in->ref_count >= 3 && in->ref_count <= NASMC_REF_SAMPLES ? in->ref_count : 3;
    const int most = n - 3 - d > 0 ? n - 3 - d : 0;
    double jump = 0.0, wanted;
    int j, steps = 0;
    if (s->kinematic_preview_gain > 0.0) {
        for (j = 1; j + 1 < n; ++j) {
            const double dx = in->ref[j + 1][0] - 2.0 * in->ref[j][0] + in->ref[j - 1][0];
            const double dy = in->ref[j + 1][1] - 2.0 * in->ref[j][1] + in->ref[j - 1][1];
            const double h = sqrt(dx * dx + dy * dy) / s->t0;
            if (h > jump) jump = h;
        }
        speed_step =
            fmin(c->state.fw.accel_limit[0] * s->t0, g[0] * (s->max_speed[0] - fabs(in->speed[0])));
        wanted = speed_step > 1e-6 ? s->kinematic_preview_gain * jump / speed_step : most;
        steps = wanted < most ? (int)floor(wanted + 0.5) : most;
    }
    if (steps < c->state.preview_steps - 1) steps = c->state.preview_steps - 1;
    if (steps > most) steps = most;
    c->state.preview_steps = steps;
    return steps;
}

/* Steps 1-2 with the delay: the state d samples ahead; x_ref there (3) and
 * one sample later, at the pose (1) predicts (with the corner preview: L
 * samples on at the predicted speeds, against the reference there). */
static void predict(nasmc_controller *c, const nasmc_law *law, const nasmc_input *in,
                    nasmc_step_context *ctx, double x_ahead[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    const nasmc_state *st = &c->state;
    double g[2], v[NASMC_MAX_DELAY_STEPS][2], point[3], point_next[3], r0[2], r1[2], r2[2];
    nasmc_kinematic_params kin;
    const int d = nasmc_firmware_in_flight(c, v);
    int i, j, lead;
    /* the law's g, for the pose loop's scale and the corner preview */
    law->speed_gain(c, g);
    kin = kinematic_in_effect(c, g);
    ctx->delay = d;
    point[0] = in->pose[0] + s->a * cos(in->pose[2]);
    point[1] = in->pose[1] + s->a * sin(in->pose[2]);
    point[2] = in->pose[2];
    /* the error the user sees is r~(k), measured now, whatever d is */
    for (i = 0; i < 2; ++i) {
        out->pose_error[i] = in->ref[0][i] - point[i];
        x_ahead[i] = in->speed[i];
        ctx->x_prev[i] = st->x_prev[i];
        ctx->v_prev[i] = st->fw.applied[i];
        ctx->x_meas[i] = in->speed[i];
        ctx->x_meas_prev[i] = st->x_prev[i];
        ctx->v_meas_prev[i] = st->fw.applied[i];
    }
    roll_out(c, law, d, v, point, x_ahead, ctx->x_prev, ctx->v_prev);
    lead = preview_steps(c, in, d, g);
    for (j = 0; j < lead; ++j) {
        point_step(s->a, s->t0, point, x_ahead, point_next);
        memcpy(point, point_next, sizeof(point));
    }
    reference_ahead(in, d + lead, r0);
    reference_ahead(in, d + lead + 1, r1);
    reference_ahead(in, d + lead + 2, r2);
    nasmc_kinematic_control_cs(&kin, point, cos(point[2]), sin(point[2]), r0, r1, ctx->x_ref, NULL);
    point_step(s->a, s->t0, point, x_ahead, point_next);
    nasmc_kinematic_control_cs(&kin, point_next, cos(point_next[2]), sin(point_next[2]), r1, r2,
                               ctx->x_ref_next, NULL);
}

/* x_ref within max_speed, e (5) and S (6) at k+d, and who may learn. */
static void speed_error(const nasmc_controller *c, const nasmc_input *in, nasmc_step_context *ctx,
                        nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    const int d = ctx->delay;
    int i;
    for (i = 0; i < 2; ++i) {
        const double lim = s->max_speed[i];
        if (fabs(ctx->x_ref[i]) > lim || fabs(ctx->x_ref_next[i]) > lim)
            out->status |= NASMC_STATUS_REF_LIMITED;
        ctx->x_ref[i] = nasmc_clamp(ctx->x_ref[i], -lim, lim);
        ctx->x_ref_next[i] = nasmc_clamp(ctx->x_ref_next[i], -lim, lim);
        ctx->e[i] = ctx->x[i] - ctx->x_ref[i];
        ctx->s[i] = ctx->e[i] + s->lambda[i] * c->state.e_sum[i];
        ctx->learn[i] = ctx->learn[i] && !in->freeze_adaptation;
        /* The prediction across the delay carries the model's error d
         * times (a speed bias, a load): an integral of e alone would hold
         * that offset in place; with the predictions' mean error added it
         * sums what the robot really did (a Smith predictor's correction). */
        ctx->e_integrated[i] = ctx->e[i] + (d > 0 ? c->state.prediction_bias[i] : 0.0);
    }
    ctx->freeze = in->freeze_adaptation;
}

/* Step 7: rate limit from the command the firmware will be applying when
 * this one arrives, at the limit in effect; then from u(k-1) as sent at the
 * configured max_accel (after a stop: from zero); then magnitude. A
 * non-finite law output (it cannot happen with validated settings) is
 * answered with a stop. */
static void limit_command(const nasmc_controller *c, const nasmc_step_context *ctx,
                          const double u_raw[2], int clipped[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    const nasmc_state *st = &c->state;
    int i;
    for (i = 0; i < 2; ++i) {
        const double step = st->fw.accel_limit[i] * s->t0;
        const double hard_step = s->max_accel[i] * s->t0;
        const double base = ctx->v_prev[i];
        double u = u_raw[i];
        clipped[i] = 0;
        if (!isfinite(u)) {
            u = 0.0;
            out->status |= NASMC_STATUS_OUTPUT_GUARDED;
        }
        if (u > base + step || u < base - step) {
            u = nasmc_clamp(u, base - step, base + step);
            out->status |= NASMC_STATUS_ACCEL_LIMITED;
            clipped[i] = 1;
        }
        if (u > st->u_prev[i] + hard_step || u < st->u_prev[i] - hard_step) {
            u = nasmc_clamp(u, st->u_prev[i] - hard_step, st->u_prev[i] + hard_step);
            out->status |= NASMC_STATUS_ACCEL_LIMITED;
            clipped[i] = 1;
        }
        if (fabs(u) > s->max_speed[i]) {
            u = nasmc_clamp(u, -s->max_speed[i], s->max_speed[i]);
            out->status |= NASMC_STATUS_SPEED_LIMITED;
            clipped[i] = 1;
        }
        out->u[i] = u;
    }
}

/* Weight of the newest d-sample prediction error in its running mean:
 * about 1 s of memory at T0 = 0.1 s, long against noise, short against a
 * load change. 0.03-1.0 gave the sweep's tuning seeds within a few percent
 * of each other; 0.1 suits pid best and the sliding laws as well. */
#define PREDICTION_BIAS_RATE 0.1
/* The memories of step k for step k+1, and the outputs of the context. */
static void remember_step(nasmc_controller *c, const nasmc_law *law, const nasmc_input *in,
                          const nasmc_step_context *ctx, const int clipped[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    int i, j;
    for (i = 0; i < 2; ++i) {
        /* Anti-windup: a clipped channel, or one whose robot does not
         * follow the model, does not integrate its error. */
        if (!law->own_integral && !clipped[i] && !nasmc_firmware_lagging(c, i))
            st->e_sum[i] += ctx->e_integrated[i] * s->t0;
        if (ctx->delay > 0 && st->x_ahead_sent_count >= ctx->delay)
            st->prediction_bias[i] +=
                PREDICTION_BIAS_RATE *
                (ctx->x_meas[i] - st->x_ahead_sent[ctx->delay - 1][i] - st->prediction_bias[i]);
        for (j = NASMC_MAX_DELAY_STEPS - 1; j > 0; --j)
            st->x_ahead_sent[j][i] = st->x_ahead_sent[j - 1][i];
        st->x_ahead_sent[0][i] = ctx->x[i];
        st->x_prev[i] = in->speed[i];
        st->u_prev[i] = out->u[i];
        st->clipped_prev[i] = clipped[i];
        st->x_ref_next_prev[i] = ctx->x_ref_next[i];
        out->x_ref[i] = ctx->x_ref[i];
        out->x_ref_next[i] = ctx->x_ref_next[i];
        out->e[i] = ctx->e[i];
    }
    if (st->x_ahead_sent_count < NASMC_MAX_DELAY_STEPS) st->x_ahead_sent_count++;
}

/* Reference governor: when the robot cannot keep up (commands clipped
 * while the pose error grows), the reference's clock slows to min_rate;
 * afterwards it runs at max_rate until the lag is made up. The lag never
 * exceeds max_lag and never goes below zero. */
#define GOVERNOR_ERROR 0.03 /* [m]: below this error nothing is slowed */
#define GOVERNOR_CONFIRM 3  /* samples of struggling before slowing */
#define GOVERNOR_SLEW 0.1   /* rate change per sample */
static void governor_step(nasmc_controller *c, int clipped, nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    const double error = hypot(out->pose_error[0], out->pose_error[1]);
    double rate = st->reference_rate;
    if (!s->governor_enabled) {
        st->reference_rate = 1.0;
        st->reference_lag = 0.0;
        return;
    }
    if (clipped && error > GOVERNOR_ERROR && error >= st->governor_error_prev)
        st->governor_count++;
    else
        st->governor_count = 0;
    st->governor_error_prev = error;
    if (st->governor_count >= GOVERNOR_CONFIRM)
        rate -= GOVERNOR_SLEW;
    else if (st->reference_lag > 0.0)
        rate += 0.5 * GOVERNOR_SLEW;
    else
        rate = 1.0;
    rate = nasmc_clamp(rate, s->governor_min_rate, s->governor_max_rate);
    if (st->reference_lag >= s->governor_max_lag && rate < 1.0) rate = 1.0;
    /* never ahead of time */
    if (rate > 1.0 + st->reference_lag / s->t0) rate = 1.0 + st->reference_lag / s->t0;
    st->reference_lag =
        nasmc_clamp(st->reference_lag + (1.0 - rate) * s->t0, 0.0, s->governor_max_lag);
    st->reference_rate = rate;
    if (rate != 1.0 || st->reference_lag > 0.0) out->status |= NASMC_STATUS_GOVERNOR_ACTIVE;
}

void nasmc_controller_step(nasmc_controller *c, const nasmc_input *in, nasmc_output *out)
{
    const nasmc_law *law;
    nasmc_step_context ctx;
    double x_ahead[2], u_raw[2] = {0.0, 0.0};
    int clipped[2], adapted;

    if (!out) return;
    memset(out, 0, sizeof(*out));
    if (!c || !in) {
        out->status = NASMC_STATUS_INPUT_REJECTED;
        return;
    }
    if (!input_plausible(c, in)) {
        reject(c, out);
        return;
    }
    law = nasmc_law_of(c->settings.type);

    nasmc_firmware_observe(c, in->speed, ctx.learn);
    predict(c, law, in, &ctx, x_ahead, out);
    ctx.x = x_ahead;
    nasmc_swing_guard_observe(c, ctx.x_ref, out->pose_error);
    speed_error(c, in, &ctx, out);

    adapted = law->adapt && c->state.have_prev && !ctx.freeze && law->adapt(c, &ctx, out);
    if (!adapted) out->status |= NASMC_STATUS_ADAPTATION_FROZEN;
    law->command(c, &ctx, u_raw, out);
    limit_command(c, &ctx, u_raw, clipped, out);
    if (law->after_limit) law->after_limit(c, &ctx, clipped);

    remember_step(c, law, in, &ctx, clipped, out);
    nasmc_firmware_commit(c, out->u);
    if (law->after_commit) law->after_commit(c, in->speed);
    if (!law->estimates) {
        out->g_hat[0] = c->state.w_g[0];
        out->g_hat[1] = c->state.w_g[1];
    }
    governor_step(c, clipped[0] || clipped[1], out);
    fill_firmware_outputs(c, out);
    out->surface_energy = 0.5 * (out->s[0] * out->s[0] + out->s[1] * out->s[1]);
    weight_norms(&c->state, out);
    c->state.have_prev = 1;
    c->state.steps++;
}
