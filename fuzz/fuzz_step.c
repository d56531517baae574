/* libFuzzer harness: nasmc_settings_validate / nasmc_controller_init with
 * arbitrary settings, then nasmc_controller_step with an arbitrary input
 * sequence. Refused settings are fine, if refused by both without a crash.
 * Accepted ones must give finite commands within max_speed and within
 * max_accel*T0 of the previous command, weights inside chi_W, and a core
 * that a clean run afterwards brings back (fuzz_common.h).
 *
 * Input layout: byte 0 = controller type, byte 1 = number of setting
 * edits (0-7), each a field byte then a value; then steps until the data
 * runs out, each a mask byte (which inputs are fuzzed; the rest come from a
 * simulated robot on a straight line) followed by the fuzzed values. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_common.h"

/* Every numeric field of nasmc_settings, by index. */
static double *real_field(nasmc_settings *s, unsigned idx)
{
    double *const scalars[] = {&s->t0,
                               &s->a,
                               &s->robust_alpha0,
                               &s->gamma_f,
                               &s->gamma_g,
                               &s->gamma_delta,
                               &s->bound_f,
                               &s->bound_delta,
                               &s->g_min,
                               &s->g_max,
                               &s->weight_init_std,
                               &s->robust_gain,
                               &s->rls_forgetting,
                               &s->rls_initial_covariance,
                               &s->rls_max_trace,
                               &s->leakage};
    double *const pairs[] = {s->kinematic.gain,
                             s->kinematic.saturation,
                             s->max_speed,
                             s->max_accel,
                             s->lambda,
                             s->alpha,
                             s->eta,
                             s->boundary_layer,
                             s->robust_max,
                             s->g_init,
                             s->pid_kp,
                             s->pid_ki,
                             s->pid_kd,
                             s->adaptive_k};
    double *const sixes[] = {s->oracle_theta.theta, s->adaptive_theta_init.theta, s->adaptive_gamma,
                             s->adaptive_leak};
    const unsigned n_scalar = sizeof(scalars) / sizeof(scalars[0]);
    const unsigned n_pair = 2 * (sizeof(pairs) / sizeof(pairs[0]));
    const unsigned n_six = 6 * (sizeof(sixes) / sizeof(sixes[0]));
    const unsigned n_rbf = NASMC_RBF_INPUTS + NASMC_NEURONS + NASMC_NEURONS * NASMC_RBF_INPUTS;
    unsigned k = idx % (n_scalar + n_pair + n_six + 2 * n_rbf);
    nasmc_rbf *rbf;
    if (k < n_scalar) return scalars[k];
    k -= n_scalar;
    if (k < n_pair) return &pairs[k / 2][k % 2];
    k -= n_pair;
    if (k < n_six) return &sixes[k / 6][k % 6];
    k -= n_six;
    rbf = k < n_rbf ? &s->rbf_f : &s->rbf_delta;
    k %= n_rbf;
    if (k < NASMC_RBF_INPUTS) return &rbf->scale[k];
    k -= NASMC_RBF_INPUTS;
    if (k < NASMC_NEURONS) return &rbf->width[k];
    k -= NASMC_NEURONS;
    return &rbf->centre[k / NASMC_RBF_INPUTS][k % NASMC_RBF_INPUTS];
}

static void edit_setting(nasmc_settings *s, fz_reader *r)
{
    const uint8_t field = fz_u8(r);
    /* the top values of the field byte edit the enums, flags and seed */
    switch (field) {
    case 255: s->type = (nasmc_controller_type)(int8_t)fz_u8(r); return;
    case 254: s->robust_enabled = (int8_t)fz_u8(r); return;
    case 253: s->f_structure = (nasmc_f_structure)(int8_t)fz_u8(r); return;
    case 252: s->adaptation_signal = (nasmc_adaptation_signal)(int8_t)fz_u8(r); return;
    case 251: s->seed = fz_u64(r); return;
    case 250: s->adaptation_law = (nasmc_adaptation_law)(int8_t)fz_u8(r); return;
    default: {
        double *f = real_field(s, field);
        *f = fz_double(r);
        if (fz_trace())
            fprintf(stderr, "setting at offset %td = %g\n", (const char *)f - (const char *)s, *f);
        return;
    }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size, 0};
    nasmc_settings s;
    nasmc_error_info info, info_init;
    nasmc_controller c;
    fz_monitor m;
    fz_robot robot;
    nasmc_output out;
    int edits, i, k = 0;

    nasmc_settings_default(&s);
    /* the controller type first: most inputs should reach every law */
    s.type = (nasmc_controller_type)(fz_u8(&r) % NASMC_CONTROLLER_TYPE_COUNT);
    edits = fz_u8(&r) % 8;
    for (i = 0; i < edits; ++i) edit_setting(&s, &r);

    if (fz_trace()) fprintf(stderr, "type %d\n", (int)s.type);
    {
        const nasmc_error v = nasmc_settings_validate(&s, &info);
        const nasmc_error e = nasmc_controller_init(&c, &s, &info_init);
        FZ_CHECK(v == e, "validate says %d, init says %d", (int)v, (int)e);
        if (v != NASMC_OK) {
            FZ_CHECK(info.code == v && info.message[0] != '\0' &&
                         memchr(info.message, '\0', sizeof(info.message)) != NULL,
                     "refused without a message");
            FZ_CHECK(strcmp(info.message, info_init.message) == 0,
                     "validate and init disagree: '%s' vs '%s'", info.message, info_init.message);
            return 0;
        }
    }

    if (fz_skip_known() && fz_known_bad_settings(&c)) return 0;
    memset(&m, 0, sizeof(m));
    memset(&robot, 0, sizeof(robot));
    memset(&out, 0, sizeof(out));
    while (fz_more(&r)) {
        const uint8_t mask = fz_u8(&r);
        nasmc_input in;
        memset(&in, 0, sizeof(in));
        memcpy(in.pose, robot.pose, sizeof(in.pose));
        memcpy(in.speed, robot.speed, sizeof(in.speed));
        for (i = 0; i < 3; ++i) {
            in.ref[i][0] = s.a + 0.2 * (k + i) * s.t0;
            in.ref[i][1] = 0.0;
        }
        if (mask & 1u) in.pose[fz_u8(&r) % 3] = fz_double(&r);
        if (mask & 2u) in.speed[fz_u8(&r) % 2] = fz_double(&r);
        if (mask & 4u) {
            const uint8_t which = fz_u8(&r);
            in.ref[which % 3][(which / 3) % 2] = fz_double(&r);
        }
        if (mask & 8u) {
            /* a jump of the whole reference, as at a path corner or a
             * restarted trajectory */
            const double dx = fz_double(&r), dy = fz_double(&r);
            for (i = 0; i < 3; ++i) {
                in.ref[i][0] += dx;
                in.ref[i][1] += dy;
            }
        }
        in.freeze_adaptation = (mask & 16u) != 0;
        if (mask & 32u) {
            /* odometry reset: the robot is elsewhere now */
            robot.pose[0] = fz_double(&r);
            robot.pose[1] = fz_double(&r);
            if (!isfinite(robot.pose[0]) || !isfinite(robot.pose[1]))
                robot.pose[0] = robot.pose[1] = 0.0;
        }
        if (mask & 64u) {
            /* reset clears u_prev too: the rate limit restarts from zero */
            nasmc_controller_reset(&c);
            m.u_last[0] = m.u_last[1] = 0.0;
        }
        if (fz_skip_known() && fz_huge(&in)) return 0;
        fz_step_checked(&c, &m, &in, &out);
        fz_robot_step(&robot, out.u, s.t0);
        ++k;
    }
    fz_check_recovery(&c, &m);
    return 0;
}
