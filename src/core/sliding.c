/* The sliding-mode laws: the NA-SMC, which learns f, g and delta, and SMC
 * and the oracle, which know them. doc/design.md derives each step. */
#include <math.h>
#include <string.h>

#include "internal.h"

/* ---- learned model: (17)-(19) ------------------------------------------ */

/* f_hat_i (17) at speed x_i with the features phi. */
static double f_hat_of(const nasmc_controller *c, int i, double x, const double *phi)
{
    const double net = nasmc_dot(c->state.w_f[i], phi, NASMC_NEURONS);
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
static void fill_xbar(const double x[2], const double x_prev[2], const double x_ref_next[2],
                      const double v_prev[2], double xbar[NASMC_RBF_INPUTS])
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
    nasmc_rbf_eval_cached(&c->settings.rbf_f, c->cache.inv_scale[0], c->cache.inv_width2[0], xbar,
                          phi);
}

static void predict_learned(const nasmc_controller *c, const nasmc_model_sample *m,
                            double x_next[2])
{
    double xbar[NASMC_RBF_INPUTS], phi[NASMC_NEURONS];
    int i;
    fill_xbar(m->x, m->x_prev, m->x_ref_next, m->v_prev, xbar);
    eval_phi(c, xbar, phi);
    /* delta_hat with the latest psi: the fit of W_f and g_hat saw it */
    for (i = 0; i < 2; ++i)
        x_next[i] = f_hat_of(c, i, m->x[i], phi) + c->state.w_g[i] * m->v[i] +
                    nasmc_dot(c->state.w_delta[i], c->state.psi_prev, NASMC_NEURONS);
}

static void speed_gain_learned(const nasmc_controller *c, double g[2])
{
    g[0] = c->state.w_g[0];
    g[1] = c->state.w_g[1];
}

/* x_hat(k+1) of the fit: the measured regressor of k and the applied v(k). */
static void remember_prediction(nasmc_controller *c, const double x[2])
{
    nasmc_state *st = &c->state;
    int i;
    for (i = 0; i < 2; ++i)
        st->x_pred[i] = f_hat_of(c, i, x[i], st->phi_prev) + st->w_g[i] * st->fw.applied[i] +
                        nasmc_dot(st->w_delta[i], st->psi_prev, NASMC_NEURONS);
}

/* ---- adaptation: (28)-(30) or least squares ---------------------------- */

/* A robot that changed (a load step) shows as an a priori error far
 * outside the fit's running spread, while a P that steady tracking has
 * shrunk along q (q^T P q of a few hundredths) would take seconds to
 * follow it. Widening P by beta q q^T to q^T P q = rls_change_covariance
 * lets this sample move [W_fi, g_hat_i] most of the way; q is mostly the
 * features phi, so that moves W_fi. A load changes g = T0/theta1 above
 * all, and the corners that would show it teach it slowly while P's
 * g_hat entry is small: that entry goes back to at least p0, as at the
 * start. Updates pq and den to the widened P; returns 1 if it widened. */
static int widen_on_change(nasmc_controller *c, int i, const double *q, double *pq, double *den,
                           double err)
{
    enum { P = NASMC_RLS_PARAMS };
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    const double threshold = s->rls_change_threshold[i];
    const double floor =
        i == 0 ? NASMC_RLS_CHANGE_ERROR_FLOOR_LINEAR : NASMC_RLS_CHANGE_ERROR_FLOOR_ANGULAR;
    const double floor2 = floor * floor;
    const double var = st->rls_error_var[i] > floor2 ? st->rls_error_var[i] : floor2;
    const double qpq = *den - s->rls_forgetting;
    const double e2 = err * err, cap = threshold * threshold * st->rls_error_var[i];
    double qq = 0.0;
    int j, l, widened = 0, delay_trusted;
    if (threshold <= 0.0) return 0;
    for (j = 0; j < P; ++j) qq += q[j] * q[j];
    /* a long estimated delay is the least sure; a configured one is trusted */
    delay_trusted = s->delay_steps != NASMC_DELAY_AUTO || st->fw.delay <= s->rls_change_max_delay;
    if (e2 > threshold * threshold * var && qpq < s->rls_change_covariance && qq > 0.0 &&
        delay_trusted) {
        const double beta = (s->rls_change_covariance - qpq) / (qq * qq);
        double(*p)[P] = st->rls_cov[i];
        for (j = 0; j < P; ++j) {
            for (l = j; l < P; ++l) {
                p[j][l] += beta * (q[j] * q[l]);
                p[l][j] = p[j][l];
            }
        }
        for (j = 0; j < P; ++j) pq[j] += (beta * qq) * q[j];
        *den = s->rls_forgetting + s->rls_change_covariance;
        /* P += beta_g e_g e_g^T keeps P positive definite */
        if (p[P - 1][P - 1] < s->rls_initial_covariance) {
            const double beta_g = s->rls_initial_covariance - p[P - 1][P - 1];
            p[P - 1][P - 1] = s->rls_initial_covariance;
            pq[P - 1] += beta_g * q[P - 1];
            *den += beta_g * (q[P - 1] * q[P - 1]);
        }
        widened = 1;
    }
    /* a jump enters the spread capped, so one outlier does not hide the next */
    st->rls_error_var[i] +=
        NASMC_RLS_CHANGE_ERROR_RATE * ((e2 < cap ? e2 : cap) - st->rls_error_var[i]);
    return widened;
}

/* One exponentially weighted least squares step of both channels: channel
 * i has the regressor q_i = [phi(k-1), v_i(k-1)], the parameters
 * [W_fi, g_hat_i] and the a priori error err[i]. The channels are
 * independent; they share the loops so that their arithmetic overlaps.
 * pq_j pq_l is bitwise pq_l pq_j, so a symmetric P stays exactly
 * symmetric. A covariance that lost positivity or finiteness restarts
 * from p0 I. Returns whether a channel's P was widened on a change. */
static int fit_least_squares(nasmc_controller *c, const double v[2], const double err[2],
                             const int learn[2])
{
    enum { P = NASMC_RLS_PARAMS, N = NASMC_NEURONS };
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    double q[2][P], pq[2][P], den[2], inv[2], trace[2] = {0.0, 0.0};
    int i, j, l, positive[2] = {1, 1}, widened = 0;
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
        if (learn[i] && isfinite(den[i]))
            widened |= widen_on_change(c, i, q[i], pq[i], &den[i], err[i]);
        inv[i] = 1.0 / den[i];
    }
    for (i = 0; i < 2; ++i) {
        double(*p)[P] = st->rls_cov[i];
        double gain_err;
        if (!learn[i]) continue;
        if (!(den[i] >= s->rls_forgetting) || !isfinite(den[i])) {
            nasmc_rls_reset(p, s->rls_initial_covariance);
            continue;
        }
        gain_err = err[i] * inv[i];
        for (j = 0; j < N; ++j) st->w_f[i][j] += pq[i][j] * gain_err;
        st->w_g[i] += pq[i][N] * gain_err;
        for (j = 0; j < P; ++j) {
            const double a = pq[i][j];
            for (l = 0; l < P; ++l)
                p[j][l] = (p[j][l] - (a * pq[i][l]) * inv[i]) * c->cache.inv_forgetting;
            trace[i] += p[j][j];
            /* exact arithmetic keeps the diagonal positive; rounding with
             * extreme regressors may not */
            positive[i] &= p[j][j] > 0.0;
        }
        if (!positive[i] || !isfinite(trace[i])) {
            nasmc_rls_reset(p, s->rls_initial_covariance);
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
    return widened;
}

/* (28)-(29): W_fi and g_hat_i along their regressors, driven by err. */
static void fit_gradient(nasmc_controller *c, const double g_reg[2], const double err[2],
                         const int learn[2])
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    int i, j;
    for (i = 0; i < 2; ++i) {
        if (!learn[i]) continue;
        for (j = 0; j < NASMC_NEURONS; ++j) st->w_f[i][j] += s->gamma_f * err[i] * st->phi_prev[j];
        st->w_g[i] += s->gamma_g * err[i] * g_reg[i];
    }
}

/* (30) with the leakage, then the projection onto chi_W and g_hat's range. */
static void fit_delta_and_project(nasmc_controller *c, int i, double err, nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    int j;
    /* the leakage is part of each update: W <- (1 - sigma) W + dW */
    for (j = 0; j < NASMC_NEURONS; ++j) {
        st->w_f[i][j] *= 1.0 - s->leakage;
        st->w_delta[i][j] =
            (1.0 - s->leakage) * st->w_delta[i][j] + s->gamma_delta * err * st->psi_prev[j];
    }
    if (nasmc_project_ball(st->w_f[i], NASMC_NEURONS, s->bound_f) |
        nasmc_project_ball(st->w_delta[i], NASMC_NEURONS, s->bound_delta))
        out->status |= NASMC_STATUS_WEIGHTS_PROJECTED;
    if (!(st->w_g[i] >= nasmc_settings_g_min(s) && st->w_g[i] <= s->g_max)) {
        st->w_g[i] = nasmc_clamp(st->w_g[i], nasmc_settings_g_min(s), s->g_max);
        out->status |= NASMC_STATUS_G_CLAMPED;
    }
}

/* Adaptation, practical form (doc/design.md, step 4): x(k) against the
 * regressors of step k-1 and the command the firmware applied, v(k-1). */
static int adapt_weights(nasmc_controller *c, const nasmc_step_context *ctx, nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    const int by_surface = s->adaptation_signal == NASMC_ADAPT_SURFACE;
    double prediction_error[2], g_reg[2], err[2];
    int i, adapted = 0;
    for (i = 0; i < 2; ++i) {
        g_reg[i] = g_regressor(s, ctx->v_meas_prev[i], ctx->x_meas_prev[i]);
        prediction_error[i] = ctx->x_meas[i] - c->state.x_pred[i];
        err[i] = by_surface ? ctx->s[i] : prediction_error[i];
    }
    if (s->adaptation_law == NASMC_LAW_RLS) {
        if (fit_least_squares(c, g_reg, prediction_error, ctx->learn))
            out->status |= NASMC_STATUS_MODEL_CHANGED;
    } else
        fit_gradient(c, g_reg, err, ctx->learn);
    for (i = 0; i < 2; ++i) {
        if (!ctx->learn[i]) continue;
        fit_delta_and_project(c, i, err[i], out);
        adapted = 1;
    }
    return adapted;
}

/* ---- the control law (16) ---------------------------------------------- */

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
static double robust_delta(double s, double alpha, double t0, double alpha0, double gain,
                           double cap)
{
    const double as = fabs(alpha * t0 * s);
    const double v2 = (as + alpha0) * (as + alpha0);
    const double v1 = 2.0 * as + 2.0 * alpha0 + 2.0 * fabs(s);
    const double disc = v1 * v1 - 4.0 * v2;
    const double delta = 0.5 * (sqrt(disc > 0.0 ? disc : 0.0) - v2);
    return nasmc_clamp(gain * delta, 0.0, cap);
}

/* (14) at the state the command will meet: phi(x_bar(k+d)), psi(S_bar(k+d)). */
static void features(const nasmc_controller *c, const nasmc_step_context *ctx,
                     double phi[NASMC_NEURONS], double psi[NASMC_NEURONS])
{
    double xbar[NASMC_RBF_INPUTS], sbar[NASMC_RBF_INPUTS];
    fill_xbar(ctx->x, ctx->x_prev, ctx->x_ref_next, ctx->v_prev, xbar);
    memcpy(sbar, xbar, sizeof(sbar));
    sbar[0] = ctx->s[0];
    sbar[1] = ctx->s[1];
    sbar[2] = c->state.s_prev[0];
    sbar[3] = c->state.s_prev[1];
    if (phi) eval_phi(c, xbar, phi);
    nasmc_rbf_eval_cached(&c->settings.rbf_delta, c->cache.inv_scale[1], c->cache.inv_width2[1],
                          sbar, psi);
}

/* alpha_i of (11) in effect: near the surface the loop takes a faster
 * reaching rate (a load step is then met within a few samples), while a
 * corner's large S keeps alpha. A loop with d samples of delay stands a
 * gain per sample of at most 2 sin(pi / (2 (2d + 1))) where the prediction
 * across the delay is wrong (just after a load step): the faster rate
 * stays within half of that (a gain margin of 2), and never below alpha. */
#define NEAR_MARGIN 0.5
static double reaching_rate(const nasmc_settings *set, int delay, int i, double s)
{
    static const double kDelayGain[NASMC_MAX_DELAY_STEPS + 1] = {2.0, 1.0, 0.618033989, 0.445041868,
                                                                 0.347296355};
    const double r = s / set->alpha_near_width[i];
    const double alpha = set->alpha[i] * (1.0 + (set->alpha_near_gain[i] - 1.0) / (1.0 + r * r));
    /* at d = 0 this is 1/T0: alpha T0 = 1 already reaches S = 0 in one sample */
    double most = NEAR_MARGIN * kDelayGain[delay] / set->t0;
    if (most < set->alpha[i]) most = set->alpha[i];
    return alpha < most ? alpha : most;
}

/* The g that (16) divides by: g_hat near the surface, at least
 * far_g_floor far from it. A sluggish robot (g_hat small) asked for a
 * large change, at a corner or after a load step, would be sent 1/g_hat
 * times it, into the rate and speed limits, and the loop would cycle
 * between them; pushed as if it were as fast as the floor, it closes the
 * gap a little later and without that. v - g_hat x is the change asked
 * for where the model is x(k+1) = (1 - g) x + g u + ...: the relative
 * f_hat and the known models; the other forms of f_hat keep (16).
 * The linear channel waits until the limit detector has put the limit in
 * effect to the test: a hidden firmware limit shows in the full ramps of
 * (16), and a softer push hid the P2's 0.3 m/s^2 while g_hat, learning
 * through the wrong limit, fell to a third of the robot's. The floor is
 * at most far_g_max_ratio g_hat: a loaded robot at g 0.05 pushed as if at
 * 0.3 closes S too slowly (seed 3 case 54 of the sweep: 16 mm at 1.5 g_hat,
 * 21 at 3, 38 without the cap). */
static double command_gain(const nasmc_controller *c, int i, double surface, double g)
{
    const nasmc_settings *s = &c->settings;
    const double r = surface / s->far_width[i];
    double g_floor = s->far_g_floor[i] * nasmc_per_sample(s);
    if (s->type == NASMC_NASMC && s->f_structure != NASMC_F_RELATIVE) return g;
    if (i == 0 && s->detect_limits && !nasmc_firmware_limit_judged(c, i)) return g;
    if (s->far_g_max_ratio[i] > 0.0 && g_floor > s->far_g_max_ratio[i] * g)
        g_floor = s->far_g_max_ratio[i] * g;
    if (!(g_floor > g)) return g;
    return g + (g_floor - g) * (r * r / (1.0 + r * r));
}

/* (16) with the estimates f_hat, g_hat, delta_hat of (17)-(19) (or the
 * known ones) and u_Delta of (46). */
static void reaching_law(const nasmc_controller *c, const nasmc_step_context *ctx,
                         const double f_hat[2], const double g_hat[2], const double delta_hat[2],
                         double u_raw[2], nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    int i;
    for (i = 0; i < 2; ++i) {
        const double sv = ctx->s[i];
        const double sw = switching(sv, s->boundary_layer[i]);
        const double alpha = reaching_rate(s, c->state.fw.delay, i, sv);
        double u_delta = 0.0, v;
        if (s->robust_enabled)
            u_delta = -robust_delta(sv, alpha, s->t0, s->robust_alpha0, s->robust_gain,
                                    s->robust_max[i]) *
                      sw;
        v = -f_hat[i] - delta_hat[i] + ctx->x_ref_next[i] - c->cache.rho[i] * ctx->e[i] -
            alpha * sv * s->t0 - s->eta[i] * s->t0 * sw + u_delta;
        {
            const double g_cmd = command_gain(c, i, sv, g_hat[i]);
            /* v - g_hat x is the change of speed (16) asks for */
            u_raw[i] =
                g_cmd > g_hat[i] ? ctx->x[i] + (v - g_hat[i] * ctx->x[i]) / g_cmd : v / g_hat[i];
        }
        out->s[i] = sv;
        out->f_hat[i] = f_hat[i];
        out->g_hat[i] = g_hat[i];
        out->delta_hat[i] = delta_hat[i];
        out->u_delta[i] = u_delta;
    }
}

/* What the next step's surface and features need of this one. */
static void remember_surface(nasmc_controller *c, const nasmc_step_context *ctx,
                             const double psi[NASMC_NEURONS])
{
    memcpy(c->state.psi_prev, psi, sizeof(c->state.psi_prev));
    c->state.s_prev[0] = ctx->s[0];
    c->state.s_prev[1] = ctx->s[1];
}

static void command_learned(nasmc_controller *c, const nasmc_step_context *ctx, double u_raw[2],
                            nasmc_output *out)
{
    nasmc_state *st = &c->state;
    double phi[NASMC_NEURONS], psi[NASMC_NEURONS], f_hat[2], g_hat[2], delta_hat[2];
    double xbar_meas[NASMC_RBF_INPUTS];
    int i;
    features(c, ctx, phi, psi);
    for (i = 0; i < 2; ++i) {
        f_hat[i] = f_hat_of(c, i, ctx->x[i], phi);
        g_hat[i] = st->w_g[i];
        delta_hat[i] = nasmc_dot(st->w_delta[i], psi, NASMC_NEURONS);
    }
    reaching_law(c, ctx, f_hat, g_hat, delta_hat, u_raw, out);
    /* the next update pairs x(k+1) with the measured regressor of k */
    fill_xbar(ctx->x_meas, ctx->x_meas_prev, ctx->x_ref_next, ctx->v_meas_prev, xbar_meas);
    eval_phi(c, xbar_meas, st->phi_prev);
    remember_surface(c, ctx, psi);
}

static void command_known(nasmc_controller *c, const nasmc_step_context *ctx, double u_raw[2],
                          nasmc_output *out)
{
    const nasmc_kappa kappa = nasmc_law_of(c->settings.type)->known_model(c);
    static const double kNoDisturbance[2] = {0.0, 0.0};
    double psi[NASMC_NEURONS], f[2], g[2];
    features(c, ctx, NULL, psi);
    nasmc_dynamics_f(&kappa, ctx->x, f);
    nasmc_dynamics_g(&kappa, g);
    reaching_law(c, ctx, f, g, kNoDisturbance, u_raw, out);
    remember_surface(c, ctx, psi);
}

static nasmc_kappa model_oracle(const nasmc_controller *c)
{
    return nasmc_kappa_from_theta(&c->settings.oracle_theta, c->settings.t0);
}

const nasmc_law nasmc_law_nasmc = {.predict = predict_learned,
                                   .speed_gain = speed_gain_learned,
                                   .adapt = adapt_weights,
                                   .command = command_learned,
                                   .after_commit = remember_prediction,
                                   .estimates = 1};
const nasmc_law nasmc_law_smc = {.known_model = nasmc_model_nominal,
                                 .predict = nasmc_predict_known,
                                 .speed_gain = nasmc_speed_gain_known,
                                 .command = command_known,
                                 .estimates = 1};
const nasmc_law nasmc_law_oracle = {.known_model = model_oracle,
                                    .predict = nasmc_predict_known,
                                    .speed_gain = nasmc_speed_gain_known,
                                    .command = command_known,
                                    .estimates = 1};
