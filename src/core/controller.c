/* The cascade step: kinematic controller (3), a dynamic law, limits. The
 * sliding-mode laws (NA-SMC, SMC, oracle) live here; the other baselines
 * in baselines.c. See controller.h for the causal order. */
#include "nasmc/controller.h"

#include <math.h>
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

double nasmc_clamp(double v, double lo, double hi)
{
    /* NaN compares false everywhere: it lands on lo, never passes through. */
    return v >= lo ? (v > hi ? hi : v) : lo;
}

static double dot(const double *a, const double *b, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
}

/* Projection onto ||w|| <= bound (Sec. 4.3): radial, keeps the direction.
 * A row that overflowed has no direction left: it restarts from zero. */
static int project_ball(double *w, int n, double bound)
{
    const double norm2 = dot(w, w, n);
    double norm;
    int i;
    if (norm2 <= bound * bound) return 0; /* the common case: no sqrt */
    norm = sqrt(norm2);
    for (i = 0; i < n; ++i) w[i] = isfinite(norm) ? w[i] * (bound / norm) : 0.0;
    return 1;
}

static void rls_reset(double p[NASMC_RLS_PARAMS][NASMC_RLS_PARAMS], double p0)
{
    int j, l;
    for (j = 0; j < NASMC_RLS_PARAMS; ++j)
        for (l = 0; l < NASMC_RLS_PARAMS; ++l) p[j][l] = j == l ? p0 : 0.0;
}

/* One exponentially weighted least squares step of both channels: channel
 * i has the regressor q_i = [phi(k-1), v_i(k-1)], the parameters
 * [W_fi, g_hat_i] and the a priori error err[i]. The channels are
 * independent; they share the loops so that their arithmetic overlaps.
 * pq_j pq_l is bitwise pq_l pq_j, so a symmetric P stays exactly
 * symmetric. A covariance that lost positivity or finiteness restarts
 * from p0 I. */
static void rls_update(const nasmc_settings *s, double inv_forgetting,
                       nasmc_state *st, const double v[2], const double err[2],
                       const int learn[2])
{
    enum { P = NASMC_RLS_PARAMS, N = NASMC_NEURONS };
    double q[2][P], pq[2][P], den[2], inv[2], trace[2] = {0.0, 0.0};
    int i, j, l, positive[2] = {1, 1};
    for (i = 0; i < 2; ++i) {
        for (j = 0; j < N; ++j) q[i][j] = st->phi_prev[j];
        q[i][N] = v[i];
        for (j = 0; j < P; ++j) pq[i][j] = 0.0;
        den[i] = s->rls_forgetting;
    }
    /* P q summed over l in order; row l of P is its column l */
    for (l = 0; l < P; ++l)
        for (i = 0; i < 2; ++i)
            for (j = 0; j < P; ++j) pq[i][j] += st->rls_cov[i][l][j] * q[i][l];
    for (i = 0; i < 2; ++i) {
        for (j = 0; j < P; ++j) den[i] += q[i][j] * pq[i][j];
        inv[i] = 1.0 / den[i];
    }
    for (i = 0; i < 2; ++i) {
        double(*p)[P] = st->rls_cov[i];
        double gain_err;
        if (!learn[i]) continue;
        if (!(den[i] >= s->rls_forgetting) || !isfinite(den[i])) {
            rls_reset(p, s->rls_initial_covariance);
            continue;
        }
        gain_err = err[i] * inv[i];
        for (j = 0; j < N; ++j) st->w_f[i][j] += pq[i][j] * gain_err;
        st->w_g[i] += pq[i][N] * gain_err;
        for (j = 0; j < P; ++j) {
            const double a = pq[i][j];
            for (l = 0; l < P; ++l)
                p[j][l] = (p[j][l] - (a * pq[i][l]) * inv[i]) * inv_forgetting;
            trace[i] += p[j][j];
            /* exact arithmetic keeps the diagonal positive; rounding with
             * extreme regressors may not */
            positive[i] &= p[j][j] > 0.0;
        }
        if (!positive[i] || !isfinite(trace[i])) {
            rls_reset(p, s->rls_initial_covariance);
            continue;
        }
        /* Without excitation P grows as mu^-k; the cap keeps the next
         * excitation from making a dead-beat jump of the weights. */
        if (trace[i] > s->rls_max_trace) {
            const double scale = s->rls_max_trace / trace[i];
            for (j = 0; j < P; ++j)
                for (l = 0; l < P; ++l) p[j][l] *= scale;
        }
    }
}

static void nasmc_cache_init(nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    const nasmc_rbf *rbf[2] = {&s->rbf_f, &s->rbf_delta};
    int n, i;
    for (i = 0; i < 2; ++i) c->cache.rho[i] = s->lambda[i] * s->t0 - 1.0;
    c->cache.inv_forgetting = 1.0 / s->rls_forgetting;
    for (n = 0; n < 2; ++n) {
        for (i = 0; i < NASMC_RBF_INPUTS; ++i)
            c->cache.inv_scale[n][i] = 1.0 / rbf[n]->scale[i];
        for (i = 0; i < NASMC_NEURONS; ++i)
            c->cache.inv_width2[n][i] = 1.0 / (rbf[n]->width[i] * rbf[n]->width[i]);
    }
}

nasmc_error nasmc_controller_init(nasmc_controller *c,
                                  const nasmc_settings *s,
                                  nasmc_error_info *info)
{
    nasmc_error err;
    if (!c) {
        if (info) {
            info->code = NASMC_ERR_NULL;
            strcpy(info->message, "controller is NULL");
        }
        return NASMC_ERR_NULL;
    }
    err = nasmc_settings_validate(s, info);
    if (err != NASMC_OK) return err;
    c->settings = *s;
    c->settings.kinematic.t0 = s->t0;
    c->settings.kinematic.a = s->a;
    nasmc_cache_init(c);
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
        project_ball(st->w_f[i], NASMC_NEURONS, s->bound_f);
        project_ball(st->w_delta[i], NASMC_NEURONS, s->bound_delta);
    }
    st->w_g[0] = s->g_init[0];
    st->w_g[1] = s->g_init[1];
    for (i = 0; i < 2; ++i) rls_reset(st->rls_cov[i], s->rls_initial_covariance);
    for (i = 0; i < 6; ++i) st->theta_hat[i] = s->adaptive_theta_init.theta[i];
    nasmc_firmware_reset(c);
    st->reference_rate = 1.0;
}

nasmc_error nasmc_controller_set_limits(nasmc_controller *c,
                                        const double max_speed[2],
                                        const double max_accel[2],
                                        nasmc_error_info *info)
{
    nasmc_settings s;
    nasmc_error err;
    if (!c || !max_speed || !max_accel) {
        if (info) {
            info->code = NASMC_ERR_NULL;
            strcpy(info->message, "controller or limits is NULL");
        }
        return NASMC_ERR_NULL;
    }
    s = c->settings;
    s.max_speed[0] = max_speed[0];
    s.max_speed[1] = max_speed[1];
    s.max_accel[0] = max_accel[0];
    s.max_accel[1] = max_accel[1];
    err = nasmc_settings_validate(&s, info);
    if (err != NASMC_OK) return err;
    c->settings = s;
    nasmc_firmware_limits_changed(c);
    return NASMC_OK;
}

void nasmc_controller_set_oracle_theta(nasmc_controller *c,
                                       const nasmc_theta *theta)
{
    c->settings.oracle_theta = *theta;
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
    return refs >= 3 && refs <= NASMC_REF_SAMPLES &&
           all_finite(in->pose, 3) && all_finite(in->speed, 2) &&
           all_finite(&in->ref[0][0], 2 * refs) &&
           all_within(in->pose, 3, NASMC_MAX_COORDINATE) &&
           all_within(&in->ref[0][0], 2 * refs, NASMC_MAX_COORDINATE) &&
           fabs(in->speed[0]) <= NASMC_SPEED_PLAUSIBILITY * s->max_speed[0] &&
           fabs(in->speed[1]) <= NASMC_SPEED_PLAUSIBILITY * s->max_speed[1];
}

static void weight_norms(const nasmc_state *st, nasmc_output *out)
{
    out->weight_norm_f =
        sqrt(dot(st->w_f[0], st->w_f[0], 2 * NASMC_NEURONS));
    out->weight_norm_g = sqrt(dot(st->w_g, st->w_g, 2));
    out->weight_norm_delta =
        sqrt(dot(st->w_delta[0], st->w_delta[0], 2 * NASMC_NEURONS));
}

/* sign(S) of (11), or S/phi saturated inside a boundary layer phi. */
static double switching(double s, double layer)
{
    if (layer > 0.0) return nasmc_clamp(s / layer, -1.0, 1.0);
    return (s > 0.0) - (s < 0.0);
}

/* Delta_i of (46): 2 S u_Delta = -(-v2 + sqrt(v1^2 - 4 v2)) |S| with
 * v2 = (|alpha T0 S| + alpha0)^2 and v1 = 2|alpha T0 S| + 2 alpha0 + 2|S|.
 * v1^2 - 4 v2 = 4|S|(2(|alpha T0 S| + alpha0) + |S|) >= 0, so the root is
 * real; Delta is kept in [0, robust_max] so u_Delta never pushes S away. */
static double robust_delta(double s, double alpha, double t0, double alpha0,
                           double gain, double cap)
{
    const double as = fabs(alpha * t0 * s);
    const double v2 = (as + alpha0) * (as + alpha0);
    const double v1 = 2.0 * as + 2.0 * alpha0 + 2.0 * fabs(s);
    const double disc = v1 * v1 - 4.0 * v2;
    const double delta = 0.5 * (sqrt(disc > 0.0 ? disc : 0.0) - v2);
    return nasmc_clamp(gain * delta, 0.0, cap);
}

/* f and g of the robot model this controller knows: the true one for the
 * oracle, the adaptive estimate, or the nominal robot. */
static nasmc_kappa known_kappa(const nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    if (s->type == NASMC_ORACLE) return nasmc_kappa_from_theta(&s->oracle_theta, s->t0);
    if (s->type == NASMC_ADAPTIVE) {
        nasmc_theta th;
        memcpy(th.theta, c->state.theta_hat, sizeof(th.theta));
        return nasmc_kappa_from_theta(&th, s->t0);
    }
    return nasmc_kappa_from_theta(&s->nominal_theta, s->t0);
}

/* f_hat_i (17) at speed x_i with the features phi. */
static double f_hat_of(const nasmc_controller *c, int i, double x, const double *phi)
{
    const double net = dot(c->state.w_f[i], phi, NASMC_NEURONS);
    switch (c->settings.f_structure) {
    case NASMC_F_PLAIN: return net;
    case NASMC_F_RELATIVE: return (1.0 - c->state.w_g[i]) * x + net;
    case NASMC_F_INCREMENT:
    default: return x + net;
    }
}

/* The regressor of g_hat_i in x(k+1) = f_hat + g_hat v: v itself, or
 * v - x with the relative structure (f_hat then holds (1 - g_hat) x). */
static double g_regressor(const nasmc_settings *s, double v, double x)
{
    return s->f_structure == NASMC_F_RELATIVE ? v - x : v;
}

/* x_bar of (14): [x, x(-1), x_ref(k+1), v(-1)]. */
static void fill_xbar(const double x[2], const double x_prev[2],
                      const double x_ref_next[2], const double v_prev[2],
                      double xbar[NASMC_RBF_INPUTS])
{
    xbar[0] = x[0];
    xbar[1] = x[1];
    xbar[2] = x_prev[0];
    xbar[3] = x_prev[1];
    xbar[4] = x_ref_next[0];
    xbar[5] = x_ref_next[1];
    xbar[6] = v_prev[0];
    xbar[7] = v_prev[1];
}

static void eval_phi(const nasmc_controller *c, const double xbar[NASMC_RBF_INPUTS],
                     double phi[NASMC_NEURONS])
{
    nasmc_rbf_eval_cached(&c->settings.rbf_f, c->cache.inv_scale[0],
                          c->cache.inv_width2[0], xbar, phi);
}

/* One sample of the controller's own model: x(k+1) from x(k) and v(k). */
static void model_step(const nasmc_controller *c, const double x[2],
                       const double x_prev[2], const double v_prev[2],
                       const double v[2], const double x_ref_next[2],
                       double x_next[2])
{
    const nasmc_settings *s = &c->settings;
    int i;
    if (s->type == NASMC_NASMC) {
        double xbar[NASMC_RBF_INPUTS], phi[NASMC_NEURONS];
        fill_xbar(x, x_prev, x_ref_next, v_prev, xbar);
        eval_phi(c, xbar, phi);
        /* delta_hat with the latest psi: the fit of W_f and g_hat saw it */
        for (i = 0; i < 2; ++i)
            x_next[i] = f_hat_of(c, i, x[i], phi) + c->state.w_g[i] * v[i] +
                        dot(c->state.w_delta[i], c->state.psi_prev, NASMC_NEURONS);
    } else {
        const nasmc_kappa kappa = known_kappa(c);
        double f[2], g[2];
        nasmc_dynamics_f(&kappa, x, f);
        nasmc_dynamics_g(&kappa, g);
        for (i = 0; i < 2; ++i) x_next[i] = f[i] + g[i] * v[i];
    }
}

/* Adaptation, practical form (controller.h, step 4): x(k) against the
 * regressors of step k-1 and the command the firmware applied, v(k-1). */
static int adapt(nasmc_controller *c, const nasmc_step_context *ctx,
                 const double sv[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    const int by_surface = s->adaptation_signal == NASMC_ADAPT_SURFACE;
    double prediction_error[2], g_reg[2];
    int i, j, adapted = 0;
    for (i = 0; i < 2; ++i) {
        g_reg[i] = g_regressor(s, ctx->v_meas_prev[i], ctx->x_meas_prev[i]);
        prediction_error[i] = ctx->x_meas[i] - st->x_pred[i];
    }
    if (s->adaptation_law == NASMC_LAW_RLS)
        rls_update(s, c->cache.inv_forgetting, st, g_reg, prediction_error, ctx->learn);
    for (i = 0; i < 2; ++i) {
        const double err = by_surface ? sv[i] : prediction_error[i];
        if (!ctx->learn[i]) continue;
        if (s->adaptation_law == NASMC_LAW_GRADIENT) {
            for (j = 0; j < NASMC_NEURONS; ++j)
                st->w_f[i][j] += s->gamma_f * err * st->phi_prev[j];
            st->w_g[i] += s->gamma_g * err * g_reg[i];
        }
        /* the leakage is part of each update: W <- (1 - sigma) W + dW */
        for (j = 0; j < NASMC_NEURONS; ++j) {
            st->w_f[i][j] *= 1.0 - s->leakage;
            st->w_delta[i][j] = (1.0 - s->leakage) * st->w_delta[i][j] +
                                s->gamma_delta * err * st->psi_prev[j];
        }
        if (project_ball(st->w_f[i], NASMC_NEURONS, s->bound_f) |
            project_ball(st->w_delta[i], NASMC_NEURONS, s->bound_delta))
            out->status |= NASMC_STATUS_WEIGHTS_PROJECTED;
        if (!(st->w_g[i] >= s->g_min && st->w_g[i] <= s->g_max)) {
            st->w_g[i] = nasmc_clamp(st->w_g[i], s->g_min, s->g_max);
            out->status |= NASMC_STATUS_G_CLAMPED;
        }
        adapted = 1;
    }
    return adapted;
}

void nasmc_law_sliding(nasmc_controller *c, const nasmc_step_context *ctx,
                       double u_raw[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    const double *x = ctx->x;
    const int learns = s->type == NASMC_NASMC;
    double sv[2], xbar[NASMC_RBF_INPUTS], sbar[NASMC_RBF_INPUTS];
    double phi[NASMC_NEURONS], psi[NASMC_NEURONS];
    double f_known[2], g_known[2];
    int i, adapted = 0;

    /* (6): S(k) = e(k) + lambda sum_{i<k} e(i) T0 */
    for (i = 0; i < 2; ++i) sv[i] = ctx->e[i] + s->lambda[i] * st->e_sum[i];

    if (learns && st->have_prev && !ctx->freeze) adapted = adapt(c, ctx, sv, out);
    if (!adapted) out->status |= NASMC_STATUS_ADAPTATION_FROZEN;

    /* (14) at the state the command will meet: x_bar(k+d), S_bar(k+d) */
    fill_xbar(x, ctx->x_prev, ctx->x_ref_next, ctx->v_prev, xbar);
    memcpy(sbar, xbar, sizeof(sbar));
    sbar[0] = sv[0];
    sbar[1] = sv[1];
    sbar[2] = st->s_prev[0];
    sbar[3] = st->s_prev[1];
    eval_phi(c, xbar, phi);
    nasmc_rbf_eval_cached(&s->rbf_delta, c->cache.inv_scale[1], c->cache.inv_width2[1],
                          sbar, psi);

    if (!learns) {
        const nasmc_kappa kappa = known_kappa(c);
        nasmc_dynamics_f(&kappa, x, f_known);
        nasmc_dynamics_g(&kappa, g_known);
    }

    for (i = 0; i < 2; ++i) {
        double f_hat, g_hat, delta_hat = 0.0, u_delta = 0.0, v;
        const double sw = switching(sv[i], s->boundary_layer[i]);
        if (learns) {
            /* (17)-(19) */
            f_hat = f_hat_of(c, i, x[i], phi);
            g_hat = st->w_g[i];
            delta_hat = dot(st->w_delta[i], psi, NASMC_NEURONS);
        } else {
            f_hat = f_known[i];
            g_hat = g_known[i];
        }
        if (s->robust_enabled)
            u_delta = -robust_delta(sv[i], s->alpha[i], s->t0, s->robust_alpha0,
                                    s->robust_gain, s->robust_max[i]) * sw;
        /* (16) */
        v = -f_hat - delta_hat + ctx->x_ref_next[i] - c->cache.rho[i] * ctx->e[i] -
            s->alpha[i] * sv[i] * s->t0 - s->eta[i] * s->t0 * sw + u_delta;
        u_raw[i] = v / g_hat;
        out->s[i] = sv[i];
        out->f_hat[i] = f_hat;
        out->g_hat[i] = g_hat;
        out->delta_hat[i] = delta_hat;
        out->u_delta[i] = u_delta;
    }
    if (learns) {
        /* the next update pairs x(k+1) with the measured regressor of k */
        double xbar_meas[NASMC_RBF_INPUTS];
        fill_xbar(ctx->x_meas, ctx->x_meas_prev, ctx->x_ref_next, ctx->v_meas_prev,
                  xbar_meas);
        eval_phi(c, xbar_meas, st->phi_prev);
    }
    memcpy(st->psi_prev, psi, sizeof(psi));
    st->s_prev[0] = sv[0];
    st->s_prev[1] = sv[1];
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
static void point_step(double a, double t0, const double p[3], const double x[2],
                       double next[3])
{
    const double cs = cos(p[2]), sn = sin(p[2]);
    next[0] = p[0] + t0 * (cs * x[0] - a * sn * x[1]);
    next[1] = p[1] + t0 * (sn * x[0] + a * cs * x[1]);
    next[2] = p[2] + t0 * x[1];
}

/* Steps 1-2 with the delay: the speeds and the control point d samples
 * ahead, from the measurement and the commands in flight; x_ref there and
 * one sample later. */
static void predict(nasmc_controller *c, const nasmc_input *in,
                    nasmc_step_context *ctx, double x_ahead[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    double v[NASMC_MAX_DELAY_STEPS][2], point[3], point_next[3], r0[2], r1[2], r2[2];
    double x[2], x_prev[2], v_prev[2];
    const int d = nasmc_firmware_in_flight(c, v);
    nasmc_kinematic_params kin = s->kinematic;
    double ratio = 1.0;
    int i, j;
    for (i = 0; i < 2; ++i) {
        const double r = st->fw.accel_limit[i] / s->kinematic_design_accel[i];
        if (r < ratio) ratio = r;
    }
    {
        /* a sluggish robot (a small g = T0/theta1, or a heavy load) needs a
         * slower pose loop too: the same scaling by g / design_gain */
        double g[2];
        if (s->type == NASMC_NASMC) {
            g[0] = st->w_g[0];
            g[1] = st->w_g[1];
        } else {
            const nasmc_kappa kappa = known_kappa(c);
            nasmc_dynamics_g(&kappa, g);
        }
        for (i = 0; i < 2; ++i) {
            const double r = g[i] / s->kinematic_design_gain;
            if (r < ratio) ratio = r;
        }
    }
    if (ratio < 1.0) {
        const double scale = sqrt(ratio);
        for (i = 0; i < 2; ++i) {
            kin.gain[i] *= scale;
            kin.saturation[i] *= scale;
        }
    }
    point[0] = in->pose[0] + s->a * cos(in->pose[2]);
    point[1] = in->pose[1] + s->a * sin(in->pose[2]);
    point[2] = in->pose[2];
    /* the error the user sees is r~(k), measured now, whatever d is */
    for (i = 0; i < 2; ++i) out->pose_error[i] = in->ref[0][i] - point[i];
    for (i = 0; i < 2; ++i) {
        x[i] = in->speed[i];
        x_prev[i] = st->x_prev[i];
        v_prev[i] = st->fw.applied[i];
    }
    /* x_ref(k+1) is only an RBF input in the rollout: the one of k-1 */
    for (j = 0; j < d; ++j) {
        double x_next[2];
        model_step(c, x, x_prev, v_prev, v[j], st->x_ref_next_prev, x_next);
        point_step(s->a, s->t0, point, x, point_next);
        memcpy(point, point_next, sizeof(point));
        for (i = 0; i < 2; ++i) {
            x_prev[i] = x[i];
            x[i] = nasmc_clamp(x_next[i], -NASMC_SPEED_PLAUSIBILITY * s->max_speed[i],
                               NASMC_SPEED_PLAUSIBILITY * s->max_speed[i]);
            v_prev[i] = v[j][i];
        }
    }
    reference_ahead(in, d, r0);
    reference_ahead(in, d + 1, r1);
    reference_ahead(in, d + 2, r2);
    nasmc_kinematic_control_cs(&kin, point, cos(point[2]), sin(point[2]), r0, r1,
                               ctx->x_ref, NULL);
    point_step(s->a, s->t0, point, x, point_next);
    nasmc_kinematic_control_cs(&kin, point_next, cos(point_next[2]),
                               sin(point_next[2]), r1, r2, ctx->x_ref_next, NULL);
    for (i = 0; i < 2; ++i) {
        x_ahead[i] = x[i];
        ctx->x_prev[i] = x_prev[i];
        ctx->v_prev[i] = v_prev[i];
        ctx->x_meas[i] = in->speed[i];
        ctx->x_meas_prev[i] = st->x_prev[i];
        ctx->v_meas_prev[i] = st->fw.applied[i];
    }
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
    st->reference_lag = nasmc_clamp(st->reference_lag + (1.0 - rate) * s->t0, 0.0,
                                    s->governor_max_lag);
    st->reference_rate = rate;
    if (rate != 1.0 || st->reference_lag > 0.0) out->status |= NASMC_STATUS_GOVERNOR_ACTIVE;
}

void nasmc_controller_step(nasmc_controller *c, const nasmc_input *in,
                           nasmc_output *out)
{
    const nasmc_settings *s;
    nasmc_state *st;
    nasmc_step_context ctx;
    double x_ahead[2], u_raw[2] = {0.0, 0.0};
    int clipped[2], i;

    if (!out) return;
    memset(out, 0, sizeof(*out));
    if (!c || !in) {
        out->status = NASMC_STATUS_INPUT_REJECTED;
        return;
    }
    s = &c->settings;
    st = &c->state;
    if (!input_plausible(c, in)) {
        reject(c, out);
        return;
    }

    nasmc_firmware_observe(c, in->speed, ctx.learn);
    predict(c, in, &ctx, x_ahead, out);
    for (i = 0; i < 2; ++i) {
        const double lim = s->max_speed[i];
        if (fabs(ctx.x_ref[i]) > lim || fabs(ctx.x_ref_next[i]) > lim)
            out->status |= NASMC_STATUS_REF_LIMITED;
        ctx.x_ref[i] = nasmc_clamp(ctx.x_ref[i], -lim, lim);
        ctx.x_ref_next[i] = nasmc_clamp(ctx.x_ref_next[i], -lim, lim);
        ctx.e[i] = x_ahead[i] - ctx.x_ref[i];
        ctx.learn[i] = ctx.learn[i] && !in->freeze_adaptation;
    }
    ctx.x = x_ahead;
    ctx.freeze = in->freeze_adaptation;

    switch (s->type) {
    case NASMC_NASMC:
    case NASMC_SMC:
    case NASMC_ORACLE:
        nasmc_law_sliding(c, &ctx, u_raw, out);
        break;
    case NASMC_PID:
        nasmc_law_pid(c, &ctx, u_raw);
        break;
    case NASMC_ADAPTIVE:
        nasmc_law_adaptive(c, &ctx, u_raw);
        break;
    case NASMC_KINEMATIC:
    default:
        u_raw[0] = ctx.x_ref[0];
        u_raw[1] = ctx.x_ref[1];
        break;
    }
    if (s->type != NASMC_NASMC) out->status |= NASMC_STATUS_ADAPTATION_FROZEN;

    /* 7: rate limit from the command the firmware will be applying when
     * this one arrives, at the limit in effect; then magnitude. A
     * non-finite law output (it cannot happen with validated settings) is
     * answered with a stop. */
    for (i = 0; i < 2; ++i) {
        const double step = st->fw.accel_limit[i] * s->t0;
        const double hard_step = s->max_accel[i] * s->t0;
        const double base = ctx.v_prev[i];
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
        /* The configured limit binds the commands as sent, whatever the
         * model says the firmware is doing (after a stop: from zero). */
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

    if (s->type == NASMC_PID) nasmc_after_limit_pid(c, &ctx, clipped);
    if (s->type == NASMC_ADAPTIVE) nasmc_after_limit_adaptive(c, &ctx, clipped);

    for (i = 0; i < 2; ++i) {
        /* Anti-windup: a clipped channel, or one whose robot does not
         * follow the model, does not integrate its error. */
        if (s->type != NASMC_PID && !clipped[i] && !nasmc_firmware_lagging(c, i))
            st->e_sum[i] += ctx.e[i] * s->t0;
        st->x_prev[i] = in->speed[i];
        st->u_prev[i] = out->u[i];
        st->clipped_prev[i] = clipped[i];
        st->x_ref_next_prev[i] = ctx.x_ref_next[i];
        out->x_ref[i] = ctx.x_ref[i];
        out->x_ref_next[i] = ctx.x_ref_next[i];
        out->e[i] = ctx.e[i];
    }
    nasmc_firmware_commit(c, out->u);
    if (s->type == NASMC_NASMC) {
        /* x_hat(k+1) of the fit: measured regressor, the applied v(k) */
        for (i = 0; i < 2; ++i)
            st->x_pred[i] = f_hat_of(c, i, in->speed[i], st->phi_prev) +
                            st->w_g[i] * st->fw.applied[i] +
                            dot(st->w_delta[i], st->psi_prev, NASMC_NEURONS);
    }
    if (s->type != NASMC_NASMC && s->type != NASMC_SMC && s->type != NASMC_ORACLE) {
        out->g_hat[0] = st->w_g[0];
        out->g_hat[1] = st->w_g[1];
    }
    governor_step(c, clipped[0] || clipped[1], out);
    fill_firmware_outputs(c, out);
    out->surface_energy = 0.5 * (out->s[0] * out->s[0] + out->s[1] * out->s[1]);
    weight_norms(st, out);
    st->have_prev = 1;
    st->steps++;
}
