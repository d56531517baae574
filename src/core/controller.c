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
 * i has the regressor q_i = [phi(k-1), u_i(k-1)], the parameters
 * [W_fi, g_hat_i] and the a priori error err[i]. The channels are
 * independent; they share the loops so that their arithmetic overlaps.
 * pq_j pq_l is bitwise pq_l pq_j, so a symmetric P stays exactly
 * symmetric. A covariance that lost positivity or finiteness restarts
 * from p0 I. */
static void rls_update(const nasmc_settings *s, double inv_forgetting,
                       nasmc_state *st, const double err[2])
{
    enum { P = NASMC_RLS_PARAMS, N = NASMC_NEURONS };
    double q[2][P], pq[2][P], den[2], inv[2], trace[2] = {0.0, 0.0};
    int i, j, l, positive[2] = {1, 1};
    for (i = 0; i < 2; ++i) {
        for (j = 0; j < N; ++j) q[i][j] = st->phi_prev[j];
        q[i][N] = st->u_prev[i];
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
    return all_finite(in->pose, 3) && all_finite(in->speed, 2) &&
           all_finite(&in->ref[0][0], 6) &&
           all_within(in->pose, 3, NASMC_MAX_COORDINATE) &&
           all_within(&in->ref[0][0], 6, NASMC_MAX_COORDINATE) &&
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

void nasmc_law_sliding(nasmc_controller *c, const nasmc_step_context *ctx,
                       double u_raw[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    const double *x = ctx->x;
    const int is_oracle = s->type == NASMC_ORACLE;
    const int learns = s->type == NASMC_NASMC;
    double sv[2], xbar[NASMC_RBF_INPUTS], sbar[NASMC_RBF_INPUTS];
    double phi[NASMC_NEURONS], psi[NASMC_NEURONS];
    double f_true[2], g_true[2];
    int i, adapted = 0;

    /* (6): S(k) = e(k) + lambda sum_{i<k} e(i) T0 */
    for (i = 0; i < 2; ++i) sv[i] = ctx->e[i] + s->lambda[i] * st->e_sum[i];

    /* Adaptation, practical form: the errors of step k with the
     * regressors of step k-1 (controller.h, step 4). */
    if (learns && st->have_prev && !ctx->freeze) {
        const int by_surface = s->adaptation_signal == NASMC_ADAPT_SURFACE;
        const double prediction_error[2] = {x[0] - st->x_pred[0], x[1] - st->x_pred[1]};
        if (s->adaptation_law == NASMC_LAW_RLS)
            rls_update(s, c->cache.inv_forgetting, st, prediction_error);
        for (i = 0; i < 2; ++i) {
            const double err = by_surface ? sv[i] : prediction_error[i];
            const int gradient_ok = !(by_surface && st->clipped_prev[i]);
            int j;
            if (s->adaptation_law == NASMC_LAW_RLS) {
                /* fitted above */
            } else if (gradient_ok) {
                for (j = 0; j < NASMC_NEURONS; ++j)
                    st->w_f[i][j] += s->gamma_f * err * st->phi_prev[j];
                st->w_g[i] += s->gamma_g * err * st->u_prev[i];
            }
            if (!gradient_ok && s->adaptation_law != NASMC_LAW_RLS) continue;
            /* the leakage is part of each update: W <- (1 - sigma) W + dW */
            for (j = 0; j < NASMC_NEURONS; ++j) st->w_f[i][j] *= 1.0 - s->leakage;
            if (gradient_ok)
                for (j = 0; j < NASMC_NEURONS; ++j)
                    st->w_delta[i][j] = (1.0 - s->leakage) * st->w_delta[i][j] +
                                        s->gamma_delta * err * st->psi_prev[j];
            if (project_ball(st->w_f[i], NASMC_NEURONS, s->bound_f) |
                project_ball(st->w_delta[i], NASMC_NEURONS, s->bound_delta))
                out->status |= NASMC_STATUS_WEIGHTS_PROJECTED;
            if (!(st->w_g[i] >= s->g_min && st->w_g[i] <= s->g_max)) {
                st->w_g[i] = nasmc_clamp(st->w_g[i], s->g_min, s->g_max);
                out->status |= NASMC_STATUS_G_CLAMPED;
            }
            adapted = 1;
        }
    }
    if (!adapted) out->status |= NASMC_STATUS_ADAPTATION_FROZEN;

    /* (14): x_bar(k) and S_bar(k) */
    xbar[0] = x[0];
    xbar[1] = x[1];
    xbar[2] = st->x_prev[0];
    xbar[3] = st->x_prev[1];
    xbar[4] = ctx->x_ref_next[0];
    xbar[5] = ctx->x_ref_next[1];
    xbar[6] = st->u_prev[0];
    xbar[7] = st->u_prev[1];
    memcpy(sbar, xbar, sizeof(sbar));
    sbar[0] = sv[0];
    sbar[1] = sv[1];
    sbar[2] = st->s_prev[0];
    sbar[3] = st->s_prev[1];
    nasmc_rbf_eval_cached(&s->rbf_f, c->cache.inv_scale[0], c->cache.inv_width2[0],
                          xbar, phi);
    nasmc_rbf_eval_cached(&s->rbf_delta, c->cache.inv_scale[1], c->cache.inv_width2[1],
                          sbar, psi);

    if (is_oracle) {
        const nasmc_kappa kappa = nasmc_kappa_from_theta(&s->oracle_theta, s->t0);
        nasmc_dynamics_f(&kappa, x, f_true);
        nasmc_dynamics_g(&kappa, g_true);
    }

    for (i = 0; i < 2; ++i) {
        double f_hat, g_hat, delta_hat, u_delta = 0.0, v;
        const double sw = switching(sv[i], s->boundary_layer[i]);
        if (is_oracle) {
            f_hat = f_true[i];
            g_hat = g_true[i];
            delta_hat = 0.0;
        } else {
            /* (17)-(19) */
            f_hat = dot(st->w_f[i], phi, NASMC_NEURONS) +
                    (s->f_structure == NASMC_F_INCREMENT ? x[i] : 0.0);
            g_hat = st->w_g[i];
            delta_hat = dot(st->w_delta[i], psi, NASMC_NEURONS);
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
    memcpy(st->phi_prev, phi, sizeof(phi));
    memcpy(st->psi_prev, psi, sizeof(psi));
    st->s_prev[0] = sv[0];
    st->s_prev[1] = sv[1];
}

void nasmc_controller_notify_stopped(nasmc_controller *c)
{
    nasmc_state *st = &c->state;
    /* The rate limit resumes from zero, and the next step has no valid
     * regressor to learn from. */
    st->u_prev[0] = st->u_prev[1] = 0.0;
    st->clipped_prev[0] = st->clipped_prev[1] = 0;
    st->have_prev = 0;
}

static void reject(nasmc_controller *c, nasmc_output *out)
{
    nasmc_state *st = &c->state;
    out->status = NASMC_STATUS_INPUT_REJECTED | NASMC_STATUS_ADAPTATION_FROZEN;
    out->g_hat[0] = st->w_g[0];
    out->g_hat[1] = st->w_g[1];
    weight_norms(st, out);
    nasmc_controller_notify_stopped(c);
}

void nasmc_controller_step(nasmc_controller *c, const nasmc_input *in,
                           nasmc_output *out)
{
    const nasmc_settings *s;
    nasmc_state *st;
    nasmc_step_context ctx;
    double point[3], point_next[3], u_raw[2] = {0.0, 0.0};
    int clipped[2], i;

    memset(out, 0, sizeof(*out));
    if (!c || !in) {
        if (out) out->status = NASMC_STATUS_INPUT_REJECTED;
        return;
    }
    s = &c->settings;
    st = &c->state;
    if (!input_plausible(c, in)) {
        reject(c, out);
        return;
    }

    /* 1-2: x_ref(k) at the measured pose, x_ref(k+1) at the pose (1)
     * predicts with the measured speeds. */
    {
        /* cos/sin of psi(k) and of the predicted psi(k+1), once each */
        const double cs = cos(in->pose[2]), sn = sin(in->pose[2]);
        double c1, s1;
        point[0] = in->pose[0] + s->a * cs;
        point[1] = in->pose[1] + s->a * sn;
        point[2] = in->pose[2];
        nasmc_kinematic_control_cs(&s->kinematic, point, cs, sn, in->ref[0],
                                   in->ref[1], ctx.x_ref, out->pose_error);
        /* eq. (1) without slip */
        point_next[0] = point[0] + s->t0 * (cs * in->speed[0] - s->a * sn * in->speed[1]);
        point_next[1] = point[1] + s->t0 * (sn * in->speed[0] + s->a * cs * in->speed[1]);
        point_next[2] = point[2] + s->t0 * in->speed[1];
        c1 = cos(point_next[2]);
        s1 = sin(point_next[2]);
        nasmc_kinematic_control_cs(&s->kinematic, point_next, c1, s1, in->ref[1],
                                   in->ref[2], ctx.x_ref_next, NULL);
    }
    for (i = 0; i < 2; ++i) {
        const double lim = s->max_speed[i];
        if (fabs(ctx.x_ref[i]) > lim || fabs(ctx.x_ref_next[i]) > lim)
            out->status |= NASMC_STATUS_REF_LIMITED;
        ctx.x_ref[i] = nasmc_clamp(ctx.x_ref[i], -lim, lim);
        ctx.x_ref_next[i] = nasmc_clamp(ctx.x_ref_next[i], -lim, lim);
        ctx.e[i] = in->speed[i] - ctx.x_ref[i];
    }
    ctx.x = in->speed;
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

    /* 7: rate limit, then magnitude limit. A non-finite law output (it
     * cannot happen with validated settings) is answered with a stop. */
    for (i = 0; i < 2; ++i) {
        const double step = s->max_accel[i] * s->t0;
        double u = u_raw[i];
        clipped[i] = 0;
        if (!isfinite(u)) {
            u = 0.0;
            out->status |= NASMC_STATUS_OUTPUT_GUARDED;
        }
        if (u > st->u_prev[i] + step || u < st->u_prev[i] - step) {
            u = nasmc_clamp(u, st->u_prev[i] - step, st->u_prev[i] + step);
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

    if (s->type == NASMC_NASMC || s->type == NASMC_SMC || s->type == NASMC_ORACLE)
        for (i = 0; i < 2; ++i)
            st->x_pred[i] = out->f_hat[i] + out->g_hat[i] * out->u[i] + out->delta_hat[i];
    if (s->type == NASMC_PID) nasmc_after_limit_pid(c, &ctx, clipped);
    if (s->type == NASMC_ADAPTIVE) nasmc_after_limit_adaptive(c, &ctx, clipped);

    for (i = 0; i < 2; ++i) {
        /* Anti-windup: a clipped channel does not integrate its error. */
        if (s->type != NASMC_PID && !clipped[i]) st->e_sum[i] += ctx.e[i] * s->t0;
        st->x_prev[i] = in->speed[i];
        st->u_prev[i] = out->u[i];
        st->clipped_prev[i] = clipped[i];
        out->x_ref[i] = ctx.x_ref[i];
        out->x_ref_next[i] = ctx.x_ref_next[i];
        out->e[i] = ctx.e[i];
    }
    if (s->type != NASMC_NASMC && s->type != NASMC_SMC && s->type != NASMC_ORACLE) {
        out->g_hat[0] = st->w_g[0];
        out->g_hat[1] = st->w_g[1];
    }
    out->surface_energy = 0.5 * (out->s[0] * out->s[0] + out->s[1] * out->s[1]);
    weight_norms(st, out);
    st->have_prev = 1;
    st->steps++;
}
