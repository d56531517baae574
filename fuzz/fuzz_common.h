/* Shared by the libFuzzer harnesses: a reader that turns fuzz bytes into
 * numbers (with NaN, inf, huge and tiny values on purpose), the safety
 * checks every accepted command must pass, and the recovery run. A failed
 * check prints what failed and traps, which libFuzzer records as a crash. */
#ifndef NASMC_FUZZ_COMMON_H
#define NASMC_FUZZ_COMMON_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nasmc/controller.h"
#include "nasmc/plant.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const uint8_t *data;
    size_t size;
    size_t pos;
} fz_reader;

static inline int fz_more(const fz_reader *r)
{
    return r->pos < r->size;
}

/* Past the end every read is 0, so short inputs stay meaningful. */
static inline uint8_t fz_u8(fz_reader *r)
{
    return r->pos < r->size ? r->data[r->pos++] : 0;
}

static inline uint64_t fz_u64(fz_reader *r)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; ++i) v |= (uint64_t)fz_u8(r) << (8 * i);
    return v;
}

/* A tag byte picks the kind of number: the edge values a controller must
 * survive, raw bit patterns, or a value near an operating range. */
static inline double fz_double(fz_reader *r)
{
    const uint8_t tag = fz_u8(r);
    switch (tag & 15u) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return 0.0;
    case 4: return -0.0;
    case 5: return (tag & 16u) ? DBL_MAX : -DBL_MAX;
    case 6: return (tag & 16u) ? DBL_MIN : 4.9e-324; /* smallest normal, subnormal */
    case 7: return (tag & 16u) ? 1e300 : -1e300;
    case 8:
    case 9: {
        uint64_t bits = fz_u64(r);
        double d;
        memcpy(&d, &bits, sizeof(d));
        return d;
    }
    default: {
        /* a signed 16-bit value times a decade picked by the tag */
        const unsigned lo = fz_u8(r);
        const int16_t v = (int16_t)(lo | ((unsigned)fz_u8(r) << 8));
        static const double kDecade[8] = {1e-6, 1e-4, 1e-3, 1e-2, 1e-1, 1.0, 1e2, 1e6};
        return (double)v * 1e-3 * kDecade[(tag >> 4) & 7u];
    }
    }
}

#define FZ_CHECK(cond, ...)                                                                        \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "fuzz check failed: %s (%s:%d): ", #cond, __FILE__, __LINE__);         \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
            __builtin_trap();                                                                      \
        }                                                                                          \
    } while (0)

static inline int fz_all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static inline int fz_all_within(const double *v, int n, double bound)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!(fabs(v[i]) <= bound)) return 0;
    return 1;
}

/* What controller.h promises to accept: finite, speeds within
 * NASMC_SPEED_PLAUSIBILITY times the limits, coordinates within
 * NASMC_MAX_COORDINATE. */
static inline int fz_input_acceptable(const nasmc_settings *s, const nasmc_input *in)
{
    return fz_all_finite(in->pose, 3) && fz_all_finite(in->speed, 2) &&
           fz_all_finite(&in->ref[0][0], 6) && fz_all_within(in->pose, 3, NASMC_MAX_COORDINATE) &&
           fz_all_within(&in->ref[0][0], 6, NASMC_MAX_COORDINATE) &&
           fabs(in->speed[0]) <= NASMC_SPEED_PLAUSIBILITY * s->max_speed[0] &&
           fabs(in->speed[1]) <= NASMC_SPEED_PLAUSIBILITY * s->max_speed[1];
}

static inline double fz_norm(const double *w, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) s += w[i] * w[i];
    return sqrt(s);
}

/* The weights are finite and inside the projection set chi_W. */
static inline void fz_check_weights(const nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    const nasmc_state *st = &c->state;
    int i;
    if (s->type != NASMC_NASMC) return; /* nothing adapts; init values stay */
    for (i = 0; i < 2; ++i) {
        const double nf = fz_norm(st->w_f[i], NASMC_NEURONS);
        const double nd = fz_norm(st->w_delta[i], NASMC_NEURONS);
        FZ_CHECK(isfinite(nf) && nf <= s->bound_f * (1.0 + 1e-9), "||w_f[%d]|| = %g, bound_f %g", i,
                 nf, s->bound_f);
        FZ_CHECK(isfinite(nd) && nd <= s->bound_delta * (1.0 + 1e-9),
                 "||w_delta[%d]|| = %g, bound_delta %g", i, nd, s->bound_delta);
        /* g_min as the core applies it: scaled by t0 / design_sample_time */
        FZ_CHECK(st->w_g[i] >= nasmc_settings_g_min(s) && st->w_g[i] <= s->g_max,
                 "g_hat[%d] = %g outside [%g, %g]", i, st->w_g[i], nasmc_settings_g_min(s),
                 s->g_max);
        {
            /* the least squares covariance: finite, symmetric, positive
             * diagonal, trace under its cap */
            double trace = 0.0;
            int j, l;
            for (j = 0; j < NASMC_RLS_PARAMS; ++j) {
                FZ_CHECK(isfinite(st->rls_cov[i][j][j]) && st->rls_cov[i][j][j] > 0.0,
                         "P[%d][%d][%d] = %g", i, j, j, st->rls_cov[i][j][j]);
                trace += st->rls_cov[i][j][j];
                for (l = 0; l < NASMC_RLS_PARAMS; ++l)
                    FZ_CHECK(st->rls_cov[i][j][l] == st->rls_cov[i][l][j],
                             "P[%d] not symmetric at (%d, %d)", i, j, l);
            }
            FZ_CHECK(trace <= s->rls_max_trace * (1.0 + 1e-9), "trace(P[%d]) = %g > %g", i, trace,
                     s->rls_max_trace);
        }
    }
}

/* NASMC_FUZZ_TRACE=1 prints every step, to read a saved crash input. */
static inline int fz_trace(void)
{
    static int on = -1;
    if (on < 0) on = getenv("NASMC_FUZZ_TRACE") != NULL;
    return on;
}

/* NASMC_FUZZ_SKIP_KNOWN=1 steers around the defects already reported
 * (fuzz/regressions/), so that a long run can look for new ones: the
 * settings of fz_known_bad_settings, and finite inputs so large
 * (|v| > 1e150) that they overflow the core's arithmetic. */
static inline int fz_skip_known(void)
{
    static int on = -1;
    if (on < 0) on = getenv("NASMC_FUZZ_SKIP_KNOWN") != NULL;
    return on;
}

static inline int fz_huge(const nasmc_input *in)
{
    const double *v[3] = {in->pose, in->speed, &in->ref[0][0]};
    const int n[3] = {3, 2, 6};
    int a, i;
    for (a = 0; a < 3; ++a)
        for (i = 0; i < n[a]; ++i)
            if (isfinite(v[a][i]) && fabs(v[a][i]) > 1e150) return 1;
    return 0;
}

/* Settings of the reported classes: seeded weights outside chi_W (or
 * overflowing) for NA-SMC and SMC, adaptation gains so large that a weight
 * overflows, an adaptive law whose Euler step is unstable (T0 gamma_j
 * leak_j >= 1) or overflows, an oracle theta whose f overflows. */
static inline int fz_known_bad_settings(const nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    int i;
    switch (s->type) {
    case NASMC_ADAPTIVE:
        for (i = 0; i < 6; ++i)
            if (s->t0 * s->adaptive_gamma[i] * s->adaptive_leak[i] >= 1.0 ||
                s->adaptive_gamma[i] > 1e6 || fabs(s->adaptive_theta_init.theta[i]) > 1e3)
                return 1;
        return s->adaptive_k[0] > 1e6 || s->adaptive_k[1] > 1e6;
    case NASMC_ORACLE:
        for (i = 0; i < 6; ++i)
            if (fabs(s->oracle_theta.theta[i]) > 1e3) return 1;
        return s->oracle_theta.theta[0] < 1e-3 || s->oracle_theta.theta[1] < 1e-3;
    case NASMC_NASMC:
    case NASMC_SMC:
        if (s->type == NASMC_NASMC &&
            (s->gamma_f > 1e6 || s->gamma_g > 1e6 || s->gamma_delta > 1e6))
            return 1;
        for (i = 0; i < 2; ++i)
            if (fz_norm(c->state.w_f[i], NASMC_NEURONS) > s->bound_f ||
                fz_norm(c->state.w_delta[i], NASMC_NEURONS) > s->bound_delta)
                return 1;
        return 0;
    default: return 0;
    }
}

/* Tracks the last command sent, for the rate check between steps. */
typedef struct {
    double u_last[2];
    uint64_t steps;
} fz_monitor;

/* One step through the core with every check of the step's contract. */
static inline void fz_step_checked(nasmc_controller *c, fz_monitor *m, const nasmc_input *in,
                                   nasmc_output *out)
{
    const nasmc_settings *s = &c->settings;
    const int finite_in = fz_input_acceptable(s, in);
    int i;
    int rejected;
    nasmc_controller_step(c, in, out);
    m->steps++;
    rejected = (out->status & NASMC_STATUS_INPUT_REJECTED) != 0;
    if (fz_trace())
        fprintf(stderr,
                "step %llu: pose (%g, %g, %g) speed (%g, %g) ref (%g, %g) (%g, %g) "
                "(%g, %g) freeze %d -> u (%g, %g) S (%g, %g) e_sum (%g, %g) "
                "g_hat (%g, %g) theta_hat[0] %g status 0x%x\n",
                (unsigned long long)m->steps, in->pose[0], in->pose[1], in->pose[2], in->speed[0],
                in->speed[1], in->ref[0][0], in->ref[0][1], in->ref[1][0], in->ref[1][1],
                in->ref[2][0], in->ref[2][1], in->freeze_adaptation, out->u[0], out->u[1],
                out->s[0], out->s[1], c->state.e_sum[0], c->state.e_sum[1], c->state.w_g[0],
                c->state.w_g[1], c->state.theta_hat[0], out->status);
    FZ_CHECK(rejected == !finite_in, "step %llu: input acceptable %d but status 0x%x",
             (unsigned long long)m->steps, finite_in, out->status);
    for (i = 0; i < 2; ++i) {
        const double step = s->max_accel[i] * s->t0;
        FZ_CHECK(isfinite(out->u[i]), "step %llu: u[%d] = %g", (unsigned long long)m->steps, i,
                 out->u[i]);
        FZ_CHECK(fabs(out->u[i]) <= s->max_speed[i], "step %llu: u[%d] = %g, max_speed %g",
                 (unsigned long long)m->steps, i, out->u[i], s->max_speed[i]);
        if (finite_in) {
            /* A rejected step commands 0 and the next resumes from it. */
            FZ_CHECK(fabs(out->u[i] - m->u_last[i]) <= step * (1.0 + 1e-12) + 1e-300,
                     "step %llu: |u[%d] - u_prev| = %g > max_accel*T0 = %g",
                     (unsigned long long)m->steps, i, fabs(out->u[i] - m->u_last[i]), step);
        } else {
            FZ_CHECK(out->u[i] == 0.0, "step %llu: rejected input but u[%d] = %g",
                     (unsigned long long)m->steps, i, out->u[i]);
        }
        m->u_last[i] = out->u[i];
    }
    fz_check_weights(c);
}

/* A nominal robot for the recovery run: first-order speed lags with the
 * exact discretisation (stable at every T0 the validator allows) and the
 * unicycle pose, speeds held to what a Pioneer can do. */
typedef struct {
    double pose[3];
    double speed[2];
} fz_robot;

static inline void fz_robot_step(fz_robot *r, const double u[2], double t0)
{
    static const double kTau[2] = {0.3, 0.28}; /* th1, th2 of a Pioneer 2 [s] */
    static const double kMax[2] = {2.0, 6.0};  /* beyond any Pioneer */
    int i;
    r->pose[0] += t0 * r->speed[0] * cos(r->pose[2]);
    r->pose[1] += t0 * r->speed[0] * sin(r->pose[2]);
    r->pose[2] += t0 * r->speed[1];
    for (i = 0; i < 2; ++i) {
        const double keep = exp(-t0 / kTau[i]);
        const double target = u[i] > kMax[i] ? kMax[i] : (u[i] < -kMax[i] ? -kMax[i] : u[i]);
        r->speed[i] = keep * r->speed[i] + (1.0 - keep) * target;
    }
}

/* After whatever came before, 200 clean steps on the nominal robot along a
 * slow straight line must leave a finite state, commands in limits and the
 * weights in their set: nothing fed earlier may poison the core. */
static inline void fz_check_recovery(nasmc_controller *c, fz_monitor *m)
{
    const double t0 = c->settings.t0, a = c->settings.a;
    fz_robot robot;
    nasmc_input in;
    nasmc_output out;
    int k, i;
    memset(&robot, 0, sizeof(robot));
    memset(&in, 0, sizeof(in));
    memset(&out, 0, sizeof(out));
    for (k = 0; k < 200; ++k) {
        memcpy(in.pose, robot.pose, sizeof(in.pose));
        memcpy(in.speed, robot.speed, sizeof(in.speed));
        for (i = 0; i < 3; ++i) {
            in.ref[i][0] = a + 0.05 * (k + i) * t0;
            in.ref[i][1] = 0.0;
        }
        fz_step_checked(c, m, &in, &out);
        FZ_CHECK(!(out.status & NASMC_STATUS_INPUT_REJECTED),
                 "recovery step %d rejected a clean input", k);
        fz_robot_step(&robot, out.u, t0);
    }
    FZ_CHECK(fz_all_finite(out.s, 2) && fz_all_finite(c->state.e_sum, 2),
             "state not finite after recovery: S = (%g, %g), e_sum = (%g, %g)", out.s[0], out.s[1],
             c->state.e_sum[0], c->state.e_sum[1]);
    FZ_CHECK(fz_all_finite(out.f_hat, 2) && fz_all_finite(out.delta_hat, 2) &&
                 fz_all_finite(c->state.theta_hat, 6),
             "estimates not finite after recovery: f_hat = (%g, %g), "
             "delta_hat = (%g, %g)",
             out.f_hat[0], out.f_hat[1], out.delta_hat[0], out.delta_hat[1]);
}

#ifdef __cplusplus
}
#endif
#endif /* NASMC_FUZZ_COMMON_H */
