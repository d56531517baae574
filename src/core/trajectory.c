/* Reference trajectories of the control point. */
#include "nasmc/trajectory.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NASMC_PI 3.14159265358979323846

static const char *const kTrajName[NASMC_TRAJ_TYPE_COUNT] = {
    "pentagon", "circle", "square", "lemniscate", "waypoints", "identification"};

const char *nasmc_trajectory_type_name(nasmc_trajectory_type type)
{
    if ((int)type < 0 || type >= NASMC_TRAJ_TYPE_COUNT) return "unknown";
    return kTrajName[type];
}

nasmc_trajectory_type nasmc_trajectory_type_from_name(const char *name)
{
    int i;
    if (!name) return NASMC_TRAJ_TYPE_COUNT;
    for (i = 0; i < NASMC_TRAJ_TYPE_COUNT; ++i)
        if (strcmp(name, kTrajName[i]) == 0) return (nasmc_trajectory_type)i;
    return NASMC_TRAJ_TYPE_COUNT;
}

void nasmc_trajectory_default(nasmc_trajectory *t)
{
    memset(t, 0, sizeof(*t));
    t->type = NASMC_TRAJ_PENTAGON;
    t->size = 2.0;
    t->radius = 1.0;
    t->speed = 0.2;
    t->period = 60.0;
    /* the safe design limits of published Pioneer work */
    t->accel = 0.3;
    t->turn_rate = 1.745;
    t->turn_accel = 1.745;
}

/* Identification path center + h (sin 3p, sin 2p): peaks over a period
 * per unit of h and of the phase rate, from sampling the analytic
 * derivatives on 2e6 points (test_plant_trajectory.cpp checks them), each
 * rounded up: path speed (sqrt 13, at p = 0), path acceleration, heading
 * rate (independent of h) and heading acceleration per w^2. */
#define IDENT_AMPLITUDE 0.4
#define IDENT_PEAK_SPEED 3.6056
#define IDENT_PEAK_ACCEL 9.6568
#define IDENT_PEAK_TURN 10.3618
#define IDENT_PEAK_TURN_ACCEL 69.076
/* The steady peaks use 80 % of each acceleration limit. On the start ramp
 * the phase rate is w s(x), s the smoothstep, so an acceleration is at most
 * 0.8 s^2 of its limit plus (first-derivative peak) w s' / ramp; with ramp
 * = peak w / (0.35 limit) the sum 0.8 s^2 + 0.35 s' stays below 1 (the
 * least (1 - 0.8 s^2) / s' over the ramp is 0.37). */
#define IDENT_STEADY_SHARE 0.8
#define IDENT_RAMP_SHARE 0.35

double nasmc_identification_phase_rate(const nasmc_trajectory *t)
{
    const double h = IDENT_AMPLITUDE * t->size;
    double w = t->speed / (IDENT_PEAK_SPEED * h);
    const double w_turn = t->turn_rate / IDENT_PEAK_TURN;
    const double w_accel = sqrt(IDENT_STEADY_SHARE * t->accel / (IDENT_PEAK_ACCEL * h));
    const double w_turn_accel = sqrt(IDENT_STEADY_SHARE * t->turn_accel / IDENT_PEAK_TURN_ACCEL);
    if (w_turn < w) w = w_turn;
    if (w_accel < w) w = w_accel;
    if (w_turn_accel < w) w = w_turn_accel;
    return w;
}

double nasmc_identification_ramp_time(const nasmc_trajectory *t)
{
    const double h = IDENT_AMPLITUDE * t->size;
    const double w = nasmc_identification_phase_rate(t);
    const double linear = IDENT_PEAK_SPEED * h * w / (IDENT_RAMP_SHARE * t->accel);
    const double turn = IDENT_PEAK_TURN * w / (IDENT_RAMP_SHARE * t->turn_accel);
    return linear > turn ? linear : turn;
}

static int fail(char *message, int len, const char *text)
{
    if (message && len > 0) snprintf(message, (size_t)len, "%s", text);
    return -1;
}

int nasmc_trajectory_validate(const nasmc_trajectory *t, char *message, int message_len)
{
    int i;
    if (!t) return fail(message, message_len, "trajectory is NULL");
    if (!(isfinite(t->corner_accel) && t->corner_accel >= 0.0))
        return fail(message, message_len, "trajectory.corner_accel must be >= 0 m/s^2 (0 = sharp)");
    if (!isfinite(t->center[0]) || !isfinite(t->center[1]) || !isfinite(t->start[0]) ||
        !isfinite(t->start[1]) || !isfinite(t->heading))
        return fail(message, message_len, "trajectory: center, start and heading must be finite");
    switch (t->type) {
    case NASMC_TRAJ_PENTAGON:
    case NASMC_TRAJ_SQUARE:
        if (!(isfinite(t->size) && t->size > 0.0))
            return fail(message, message_len, "trajectory.size must be > 0 m");
        if (!(isfinite(t->speed) && t->speed > 0.0))
            return fail(message, message_len, "trajectory.speed must be > 0 m/s");
        return 0;
    case NASMC_TRAJ_CIRCLE:
        if (!(isfinite(t->radius) && t->radius > 0.0))
            return fail(message, message_len, "trajectory.radius must be > 0 m");
        if (!(isfinite(t->speed) && t->speed > 0.0))
            return fail(message, message_len, "trajectory.speed must be > 0 m/s");
        return 0;
    case NASMC_TRAJ_LEMNISCATE:
        if (!(isfinite(t->size) && t->size > 0.0))
            return fail(message, message_len, "trajectory.size must be > 0 m");
        if (!(isfinite(t->period) && t->period > 0.0))
            return fail(message, message_len, "trajectory.period must be > 0 s");
        return 0;
    case NASMC_TRAJ_WAYPOINTS:
        if (t->waypoint_count < 1 || t->waypoint_count > NASMC_MAX_WAYPOINTS)
            return fail(message, message_len, "trajectory.points: 1 to 256 waypoints");
        for (i = 0; i < t->waypoint_count; ++i) {
            if (!isfinite(t->waypoint_time[i]) || !isfinite(t->waypoint[i][0]) ||
                !isfinite(t->waypoint[i][1]))
                return fail(message, message_len, "trajectory.points must be finite");
            if (i > 0 && !(t->waypoint_time[i] > t->waypoint_time[i - 1]))
                return fail(message, message_len,
                            "trajectory.points: times must increase strictly");
        }
        return 0;
    case NASMC_TRAJ_IDENTIFICATION:
        if (!(isfinite(t->size) && t->size > 0.0))
            return fail(message, message_len, "trajectory.size must be > 0 m");
        if (!(isfinite(t->speed) && t->speed > 0.0))
            return fail(message, message_len, "trajectory.speed must be > 0 m/s");
        if (!(isfinite(t->accel) && t->accel > 0.0))
            return fail(message, message_len, "trajectory.accel must be > 0 m/s^2");
        if (!(isfinite(t->turn_rate) && t->turn_rate > 0.0))
            return fail(message, message_len, "trajectory.turn_rate must be > 0 rad/s");
        if (!(isfinite(t->turn_accel) && t->turn_accel > 0.0))
            return fail(message, message_len, "trajectory.turn_accel must be > 0 rad/s^2");
        return 0;
    default: return fail(message, message_len, "trajectory.type is unknown");
    }
}

/* Corner blend: near a corner at time tc, where the velocity jumps from
 * v_in to v_out, the path's velocity instead ramps linearly between them
 * over [tc - tau, tc + tau], so the point accelerates at |dv| / (2 tau) and
 * rejoins the sharp path, on time, at both ends. Added to the sharp point:
 * dv (u^2 / (4 tau) - max(time - tc, 0)), u = time - tc + tau. */
static int blend(double time, double tc, double tau, const double v_in[2], const double v_out[2],
                 double p[2], double *heading)
{
    const double u = time - tc + tau;
    double dv[2], after, v[2];
    if (!(tau > 0.0) || u <= 0.0 || u >= 2.0 * tau) return 0;
    dv[0] = v_out[0] - v_in[0];
    dv[1] = v_out[1] - v_in[1];
    after = time > tc ? time - tc : 0.0;
    p[0] += dv[0] * (u * u / (4.0 * tau) - after);
    p[1] += dv[1] * (u * u / (4.0 * tau) - after);
    v[0] = v_in[0] + dv[0] * u / (2.0 * tau);
    v[1] = v_in[1] + dv[1] * u / (2.0 * tau);
    if (hypot(v[0], v[1]) > 1e-9) *heading = atan2(v[1], v[0]);
    return 1;
}

/* Half-width of the blend of a jump dv between legs of durations before and after [s]. */
static double blend_half_width(double accel, const double dv[2], double before, double after)
{
    double tau = 0.5 * hypot(dv[0], dv[1]) / accel;
    if (tau > 0.5 * before) tau = 0.5 * before;
    if (tau > 0.5 * after) tau = 0.5 * after;
    return tau;
}

/* Regular polygon of n sides, left turns of 2 pi / n. */
static void polygon(const nasmc_trajectory *t, int n, double time, double p[2], double *heading)
{
    const double perimeter = n * t->size;
    double s = fmod(t->speed * (time > 0.0 ? time : 0.0), perimeter);
    double x = t->start[0], y = t->start[1];
    double h = t->heading;
    int side = (int)floor(s / t->size);
    int i;
    if (side >= n) side = n - 1;
    for (i = 0; i < side; ++i) {
        x += t->size * cos(h);
        y += t->size * sin(h);
        h += 2.0 * NASMC_PI / n;
    }
    s -= side * t->size;
    p[0] = x + s * cos(h);
    p[1] = y + s * sin(h);
    *heading = h;
}

/* The polygon with its corners (after the start) blended at corner_accel. */
static void polygon_blended(const nasmc_trajectory *t, int n, double time, double p[2],
                            double *heading)
{
    const double side_time = t->size / t->speed;
    const double turn = 2.0 * NASMC_PI / n;
    double k, tc, h_in, v_in[2], v_out[2], dv[2], tau;
    polygon(t, n, time, p, heading);
    if (!(t->corner_accel > 0.0) || time <= 0.0) return;
    k = floor(time / side_time + 0.5);
    if (k < 1.0) return;
    tc = k * side_time;
    /* the side before the corner: heading of side k-1 */
    h_in = t->heading + fmod(k - 1.0, (double)n) * turn;
    v_in[0] = t->speed * cos(h_in);
    v_in[1] = t->speed * sin(h_in);
    v_out[0] = t->speed * cos(h_in + turn);
    v_out[1] = t->speed * sin(h_in + turn);
    dv[0] = v_out[0] - v_in[0];
    dv[1] = v_out[1] - v_in[1];
    tau = blend_half_width(t->corner_accel, dv, side_time, side_time);
    blend(time, tc, tau, v_in, v_out, p, heading);
}

/* Waypoints, linear in between; held before the first and after the last. */
static void waypoints_sharp(const nasmc_trajectory *t, double time, double p[2], double *heading,
                            int *segment)
{
    const int n = t->waypoint_count;
    int i = 0;
    *segment = -1;
    if (n <= 0) {
        p[0] = p[1] = 0.0;
        *heading = 0.0;
        return;
    }
    if (n == 1 || time <= t->waypoint_time[0]) {
        p[0] = t->waypoint[0][0];
        p[1] = t->waypoint[0][1];
        *heading = n > 1 ? atan2(t->waypoint[1][1] - p[1], t->waypoint[1][0] - p[0]) : 0.0;
        return;
    }
    if (time >= t->waypoint_time[n - 1]) {
        p[0] = t->waypoint[n - 1][0];
        p[1] = t->waypoint[n - 1][1];
        *heading = atan2(p[1] - t->waypoint[n - 2][1], p[0] - t->waypoint[n - 2][0]);
        return;
    }
    while (i + 1 < n && t->waypoint_time[i + 1] <= time) ++i;
    {
        const double span = t->waypoint_time[i + 1] - t->waypoint_time[i];
        const double f = (time - t->waypoint_time[i]) / span;
        const double dx = t->waypoint[i + 1][0] - t->waypoint[i][0];
        const double dy = t->waypoint[i + 1][1] - t->waypoint[i][1];
        p[0] = t->waypoint[i][0] + f * dx;
        p[1] = t->waypoint[i][1] + f * dy;
        *heading = atan2(dy, dx);
    }
    *segment = i;
}

/* Velocity of the leg from waypoint j to j + 1 [m/s]. */
static void leg_velocity(const nasmc_trajectory *t, int j, double v[2])
{
    const double span = t->waypoint_time[j + 1] - t->waypoint_time[j];
    v[0] = (t->waypoint[j + 1][0] - t->waypoint[j][0]) / span;
    v[1] = (t->waypoint[j + 1][1] - t->waypoint[j][1]) / span;
}

/* Waypoints with the inner ones (not the first, not the last) blended. */
static void waypoints(const nasmc_trajectory *t, double time, double p[2], double *heading)
{
    const int n = t->waypoint_count;
    int segment, j;
    waypoints_sharp(t, time, p, heading, &segment);
    if (!(t->corner_accel > 0.0) || segment < 0) return;
    for (j = segment; j <= segment + 1; ++j) {
        double v_in[2], v_out[2], dv[2], tau;
        if (j < 1 || j > n - 2) continue;
        leg_velocity(t, j - 1, v_in);
        leg_velocity(t, j, v_out);
        dv[0] = v_out[0] - v_in[0];
        dv[1] = v_out[1] - v_in[1];
        tau = blend_half_width(t->corner_accel, dv, t->waypoint_time[j] - t->waypoint_time[j - 1],
                               t->waypoint_time[j + 1] - t->waypoint_time[j]);
        if (blend(time, t->waypoint_time[j], tau, v_in, v_out, p, heading)) return;
    }
}

/* Phase of the identification path at time: the rate rises as the
 * smoothstep 3x^2 - 2x^3 of x = time / ramp, whose integral is
 * ramp (x^3 - x^4 / 2), then stays at w. */
static void identification(const nasmc_trajectory *t, double time, double p[2], double *heading)
{
    const double h = IDENT_AMPLITUDE * t->size;
    const double w = nasmc_identification_phase_rate(t);
    const double ramp = nasmc_identification_ramp_time(t);
    double phase;
    if (time <= 0.0)
        phase = 0.0;
    else if (time < ramp) {
        const double x = time / ramp;
        phase = w * ramp * (x * x * x - 0.5 * x * x * x * x);
    } else
        phase = w * (time - 0.5 * ramp);
    p[0] = t->center[0] + h * sin(3.0 * phase);
    p[1] = t->center[1] + h * sin(2.0 * phase);
    /* the path's direction, defined at rest too (the speed never vanishes) */
    *heading = atan2(2.0 * cos(2.0 * phase), 3.0 * cos(3.0 * phase));
}

static void evaluate(const nasmc_trajectory *t, double time, double p[2], double *heading)
{
    switch (t->type) {
    case NASMC_TRAJ_PENTAGON: polygon_blended(t, 5, time, p, heading); return;
    case NASMC_TRAJ_SQUARE: polygon_blended(t, 4, time, p, heading); return;
    case NASMC_TRAJ_CIRCLE: {
        const double ang = t->speed / t->radius * time - 0.5 * NASMC_PI;
        p[0] = t->center[0] + t->radius * cos(ang);
        p[1] = t->center[1] + t->radius * sin(ang);
        *heading = ang + 0.5 * NASMC_PI;
        return;
    }
    case NASMC_TRAJ_LEMNISCATE: {
        const double w = 2.0 * NASMC_PI / t->period;
        p[0] = t->center[0] + t->size * sin(w * time);
        p[1] = t->center[1] + 0.5 * t->size * sin(2.0 * w * time);
        *heading = atan2(t->size * w * cos(2.0 * w * time), t->size * w * cos(w * time));
        return;
    }
    case NASMC_TRAJ_WAYPOINTS: waypoints(t, time, p, heading); return;
    case NASMC_TRAJ_IDENTIFICATION: identification(t, time, p, heading); return;
    default:
        p[0] = p[1] = 0.0;
        *heading = 0.0;
        return;
    }
}

void nasmc_trajectory_eval(const nasmc_trajectory *t, double time, double point[2])
{
    double heading;
    evaluate(t, time, point, &heading);
}

void nasmc_trajectory_references(const nasmc_trajectory *t, double time, double t0,
                                 double ref[3][2])
{
    nasmc_trajectory_samples(t, time, t0, ref, 3);
}

void nasmc_trajectory_samples(const nasmc_trajectory *t, double time, double t0, double ref[][2],
                              int count)
{
    int j;
    for (j = 0; j < count; ++j) nasmc_trajectory_eval(t, time + j * t0, ref[j]);
}

double nasmc_trajectory_heading(const nasmc_trajectory *t, double time)
{
    double p[2], heading;
    evaluate(t, time, p, &heading);
    return heading;
}
