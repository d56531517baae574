/* Simulated Pioneer on eqs. (1)-(2) with disturbances. */
#include "nasmc/plant.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

uint64_t nasmc_rng_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double nasmc_rng_uniform(uint64_t *state)
{
    return (double)(nasmc_rng_next(state) >> 11) * (1.0 / 9007199254740992.0);
}

double nasmc_rng_normal(uint64_t *state)
{
    /* Box-Muller; 1 - u keeps the log argument in (0, 1]. */
    const double u1 = 1.0 - nasmc_rng_uniform(state);
    const double u2 = nasmc_rng_uniform(state);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

int nasmc_plant_substeps(double t0)
{
    const double n = ceil(t0 / NASMC_PLANT_MAX_SUBSTEP - 1e-9);
    if (!(n > 1.0)) return 1;
    return n < NASMC_PLANT_MAX_SUBSTEPS ? (int)n : NASMC_PLANT_MAX_SUBSTEPS;
}

void nasmc_plant_settings_default(nasmc_plant_settings *s)
{
    memset(s, 0, sizeof(*s));
    s->theta = *nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
    s->t0 = 0.1;
    s->a = 0.2;
    s->max_speed[0] = 0.75;
    s->max_speed[1] = 1.745;
    s->max_accel[0] = 1.0;
    s->max_accel[1] = 5.0;
    s->seed = 1;
}

static int fail(char *message, int len, const char *text)
{
    if (message && len > 0) snprintf(message, (size_t)len, "%s", text);
    return -1;
}

int nasmc_plant_init(nasmc_plant *p, const nasmc_plant_settings *s, char *message, int message_len)
{
    int i, j;
    if (!p || !s) return fail(message, message_len, "plant or settings is NULL");
    for (i = 0; i < 6; ++i)
        if (!isfinite(s->theta.theta[i]))
            return fail(message, message_len, "plant.theta must be finite");
    if (!(s->theta.theta[0] > 0.0) || !(s->theta.theta[1] > 0.0))
        return fail(message, message_len, "plant.theta[0..1] (th1, th2) must be > 0");
    if (!(isfinite(s->t0) && s->t0 > 0.0))
        return fail(message, message_len, "sample_time must be > 0");
    if (!(isfinite(s->a) && s->a > 0.0)) return fail(message, message_len, "plant.a must be > 0");
    for (i = 0; i < 3; ++i)
        if (!isfinite(s->initial_pose[i]))
            return fail(message, message_len, "initial_pose must be finite");
    for (i = 0; i < 2; ++i) {
        if (!(isfinite(s->max_speed[i]) && s->max_speed[i] > 0.0))
            return fail(message, message_len, "plant.max_speed must be > 0");
        if (!(isfinite(s->max_accel[i]) && s->max_accel[i] > 0.0))
            return fail(message, message_len, "plant.max_accel must be > 0");
        if (!(isfinite(s->speed_noise_std[i]) && s->speed_noise_std[i] >= 0.0))
            return fail(message, message_len, "plant.speed_noise_std must be >= 0");
        if (!isfinite(s->speed_bias[i]))
            return fail(message, message_len, "plant.speed_bias must be finite");
    }
    for (i = 0; i < 3; ++i)
        if (!(isfinite(s->odometry_noise_std[i]) && s->odometry_noise_std[i] >= 0.0))
            return fail(message, message_len, "plant.odometry_noise_std must be >= 0");
    if (!(isfinite(s->slip_std) && s->slip_std >= 0.0))
        return fail(message, message_len, "plant.slip_std must be >= 0");
    if (s->delay_steps < 0 || s->delay_steps > NASMC_PLANT_MAX_DELAY)
        return fail(message, message_len, "plant.delay_steps must be in [0, 32]");
    if (s->load_change_count < 0 || s->load_change_count > NASMC_PLANT_MAX_LOAD_CHANGES)
        return fail(message, message_len, "plant.load_changes: at most 16");
    for (i = 0; i < s->load_change_count; ++i) {
        const nasmc_load_change *lc = &s->load_changes[i];
        if (!isfinite(lc->time) || lc->time < 0.0 ||
            (i > 0 && lc->time < s->load_changes[i - 1].time))
            return fail(message, message_len,
                        "plant.load_changes: times must be >= 0 and in order");
        for (j = 0; j < 6; ++j)
            if (!isfinite(lc->theta_scale[j]) || (j < 2 && !(lc->theta_scale[j] > 0.0)))
                return fail(message, message_len,
                            "plant.load_changes: theta_scale must be finite, "
                            "th1 and th2 scales > 0");
    }

    memset(p, 0, sizeof(*p));
    p->settings = *s;
    nasmc_base_to_control_point(s->initial_pose, s->a, p->point);
    p->theta_now = s->theta;
    p->substeps = nasmc_plant_substeps(s->t0);
    p->kappa_now = nasmc_kappa_from_theta(&s->theta, s->t0 / p->substeps);
    p->rng = s->seed;
    return 0;
}

double nasmc_plant_time(const nasmc_plant *p)
{
    return (double)p->step * p->settings.t0;
}

static void apply_load_changes(nasmc_plant *p)
{
    const nasmc_plant_settings *s = &p->settings;
    const double now = nasmc_plant_time(p);
    while (p->next_load_change < s->load_change_count &&
           s->load_changes[p->next_load_change].time <= now + 1e-9) {
        const nasmc_load_change *lc = &s->load_changes[p->next_load_change];
        int j;
        for (j = 0; j < 6; ++j) p->theta_now.theta[j] = s->theta.theta[j] * lc->theta_scale[j];
        p->kappa_now = nasmc_kappa_from_theta(&p->theta_now, s->t0 / p->substeps);
        p->next_load_change++;
    }
}

void nasmc_plant_step(nasmc_plant *p, const double command[2])
{
    const nasmc_plant_settings *s = &p->settings;
    const int n = s->delay_steps + 1;
    double cmd[2], dx[2], dr[2], speed_next[2], point_next[3];
    int i, j;

    /* 1. transport delay, then the firmware's clamps */
    p->queue[p->queue_head][0] = isfinite(command[0]) ? command[0] : 0.0;
    p->queue[p->queue_head][1] = isfinite(command[1]) ? command[1] : 0.0;
    p->queue_head = (p->queue_head + 1) % n;
    /* the slot after the newest is the oldest: written n-1 samples ago */
    cmd[0] = p->queue[p->queue_head % n][0];
    cmd[1] = p->queue[p->queue_head % n][1];
    for (i = 0; i < 2; ++i) {
        const double step = s->max_accel[i] * s->t0;
        double c = cmd[i];
        if (c > p->applied[i] + step) c = p->applied[i] + step;
        if (c < p->applied[i] - step) c = p->applied[i] - step;
        if (c > s->max_speed[i]) c = s->max_speed[i];
        if (c < -s->max_speed[i]) c = -s->max_speed[i];
        p->applied[i] = c;
    }

    /* 2. load changes due now */
    apply_load_changes(p);

    /* 3-4. eq. (2) and eq. (1) with the disturbances */
    for (i = 0; i < 2; ++i) {
        dx[i] = s->speed_bias[i];
        if (s->speed_noise_std[i] > 0.0) dx[i] += s->speed_noise_std[i] * nasmc_rng_normal(&p->rng);
        dr[i] = s->slip_std > 0.0 ? s->slip_std * nasmc_rng_normal(&p->rng) : 0.0;
    }
    /* the sample's disturbances enter once, with its last substep */
    for (j = 1; j <= p->substeps; ++j) {
        const int last = j == p->substeps;
        nasmc_dynamics_step(&p->kappa_now, p->speed, p->applied, last ? dx : NULL, speed_next);
        nasmc_kinematics_step(p->point, s->pose_from_new_speed ? speed_next : p->speed, s->a,
                              s->t0 / p->substeps, last ? dr : NULL, point_next);
        memcpy(p->point, point_next, sizeof(point_next));
        p->speed[0] = speed_next[0];
        p->speed[1] = speed_next[1];
    }
    p->step++;
}

void nasmc_plant_measure(nasmc_plant *p, nasmc_odometry *odom)
{
    const double *sd = p->settings.odometry_noise_std;
    int i;
    nasmc_control_point_to_base(p->point, p->settings.a, odom->pose);
    odom->speed[0] = p->speed[0];
    odom->speed[1] = p->speed[1];
    if (sd[0] > 0.0) {
        odom->pose[0] += sd[0] * nasmc_rng_normal(&p->rng);
        odom->pose[1] += sd[0] * nasmc_rng_normal(&p->rng);
    }
    if (sd[1] > 0.0) odom->pose[2] += sd[1] * nasmc_rng_normal(&p->rng);
    if (sd[2] > 0.0)
        for (i = 0; i < 2; ++i) odom->speed[i] += sd[2] * nasmc_rng_normal(&p->rng);
}
