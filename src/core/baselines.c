/* Baselines behind the same step: PID per speed channel, the kinematic
 * controller alone and the adaptive dynamic compensator of Martins et al.
 * (2008). Each predicts across the delay with a model it knows. */
#include <math.h>
#include <string.h>

#include "internal.h"

nasmc_kappa nasmc_model_nominal(const nasmc_controller *c)
{
    return nasmc_kappa_from_theta(&c->settings.nominal_theta, c->settings.t0);
}

void nasmc_predict_known(const nasmc_controller *c, const nasmc_model_sample *m, double x_next[2])
{
    const nasmc_kappa kappa = nasmc_law_of(c->settings.type)->known_model(c);
    double f[2], g[2];
    int i;
    nasmc_dynamics_f(&kappa, m->x, f);
    nasmc_dynamics_g(&kappa, g);
    for (i = 0; i < 2; ++i) x_next[i] = f[i] + g[i] * m->v[i];
}

void nasmc_speed_gain_known(const nasmc_controller *c, double g[2])
{
    const nasmc_kappa kappa = nasmc_law_of(c->settings.type)->known_model(c);
    nasmc_dynamics_g(&kappa, g);
}

static void command_pid(nasmc_controller *c, const nasmc_step_context *ctx, double u_raw[2],
                        nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    int i;
    for (i = 0; i < 2; ++i) {
        /* e_p = x_ref - x; x_ref is also the feed-forward (static gain of
         * the nominal channel th4, th6 ~ 1). */
        const double ep = -ctx->e[i];
        const double dep = st->have_prev ? (ep - st->e_p_prev[i]) / s->t0 : 0.0;
        u_raw[i] =
            ctx->x_ref[i] + s->pid_kp[i] * ep + s->pid_ki[i] * st->e_sum[i] + s->pid_kd[i] * dep;
    }
    (void)out;
}

static void after_limit_pid(nasmc_controller *c, const nasmc_step_context *ctx,
                            const int clipped[2])
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    int i;
    for (i = 0; i < 2; ++i) {
        const double ep = -ctx->e[i];
        if (!clipped[i]) st->e_sum[i] -= ctx->e_integrated[i] * s->t0; /* anti-windup */
        st->e_p_prev[i] = ep;
    }
}

/* Regressor G = D(v, sigma) of v_ref = G theta, with
 * sigma = dv_c/dt + K (v_c - v) in place of the accelerations. */
static void adaptive_regressor(const nasmc_settings *s, const nasmc_step_context *ctx,
                               double g[2][6])
{
    const double u = ctx->x[0], w = ctx->x[1];
    double sigma[2];
    int i, j;
    for (i = 0; i < 2; ++i) {
        /* forward difference: x_ref(k+1) is known at k */
        const double dvc = (ctx->x_ref_next[i] - ctx->x_ref[i]) / s->t0;
        sigma[i] = dvc - s->adaptive_k[i] * ctx->e[i];
    }
    for (i = 0; i < 2; ++i)
        for (j = 0; j < 6; ++j) g[i][j] = 0.0;
    g[0][0] = sigma[0];
    g[0][2] = -w * w;
    g[0][3] = u;
    g[1][1] = sigma[1];
    g[1][4] = u * w;
    g[1][5] = w;
}

static nasmc_kappa model_adaptive(const nasmc_controller *c)
{
    nasmc_theta th;
    memcpy(th.theta, c->state.theta_hat, sizeof(th.theta));
    return nasmc_kappa_from_theta(&th, c->settings.t0);
}

static void command_adaptive(nasmc_controller *c, const nasmc_step_context *ctx, double u_raw[2],
                             nasmc_output *out)
{
    double g[2][6];
    int i, j;
    adaptive_regressor(&c->settings, ctx, g);
    for (i = 0; i < 2; ++i) {
        u_raw[i] = 0.0;
        for (j = 0; j < 6; ++j) u_raw[i] += g[i][j] * c->state.theta_hat[j];
    }
    (void)out;
}

static void after_limit_adaptive(nasmc_controller *c, const nasmc_step_context *ctx,
                                 const int clipped[2])
{
    const nasmc_settings *s = &c->settings;
    double *th = c->state.theta_hat;
    double g[2][6];
    int j;
    if (ctx->freeze || clipped[0] || clipped[1] || !ctx->learn[0] || !ctx->learn[1]) return;
    adaptive_regressor(s, ctx, g);
    /* d theta/dt = Gamma (G^T (v_c - v) - L theta), Euler over T0 */
    for (j = 0; j < 6; ++j) {
        const double grad = g[0][j] * -ctx->e[0] + g[1][j] * -ctx->e[1];
        th[j] += s->t0 * s->adaptive_gamma[j] * (grad - s->adaptive_leak[j] * th[j]);
    }
    /* An estimate that overflowed starts again from the prior. th1, th2
     * are time constants and th4, th6 the inverse static gains (about 1 on
     * every Pioneer): the discrete model (2) that predicts across the
     * delay is stable while th4 T0 / th1 < 2 (th6, th2 alike), and th1 >=
     * th4 T0 keeps it there without ringing. With th2 down to 0.01 s the
     * prediction ran to the speed clamp and the robot off the path (seed
     * 3 case 76 not told blended: 45 m). */
    for (j = 0; j < 6; ++j)
        if (!isfinite(th[j])) th[j] = s->adaptive_theta_init.theta[j];
    if (!(th[3] >= 0.0)) th[3] = 0.0;
    if (!(th[5] >= 0.0)) th[5] = 0.0;
    th[0] = fmax(th[0], fmax(th[3] * s->t0, 0.01));
    th[1] = fmax(th[1], fmax(th[5] * s->t0, 0.01));
}

/* x_ref sent to the robot as it is. */
static void command_kinematic(nasmc_controller *c, const nasmc_step_context *ctx, double u_raw[2],
                              nasmc_output *out)
{
    u_raw[0] = ctx->x_ref[0];
    u_raw[1] = ctx->x_ref[1];
    (void)c;
    (void)out;
}

/* The three predict with the model they know and learn nothing from x(k)
 * before the command. */
const nasmc_law nasmc_law_pid = {.known_model = nasmc_model_nominal,
                                 .predict = nasmc_predict_known,
                                 .speed_gain = nasmc_speed_gain_known,
                                 .command = command_pid,
                                 .after_limit = after_limit_pid,
                                 .own_integral = 1};
const nasmc_law nasmc_law_kinematic = {.known_model = nasmc_model_nominal,
                                       .predict = nasmc_predict_known,
                                       .speed_gain = nasmc_speed_gain_known,
                                       .command = command_kinematic};
const nasmc_law nasmc_law_adaptive = {.known_model = model_adaptive,
                                      .predict = nasmc_predict_known,
                                      .speed_gain = nasmc_speed_gain_known,
                                      .command = command_adaptive,
                                      .after_limit = after_limit_adaptive};
