/* Reference trajectories of the control point. */
#include "nasmc/trajectory.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NASMC_PI 3.14159265358979323846

static const char *const kTrajName[NASMC_TRAJ_TYPE_COUNT] = {"pentagon", "circle", "square",
                                                             "lemniscate", "waypoints"};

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
    default: return fail(message, message_len, "trajectory.type is unknown");
    }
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

static void evaluate(const nasmc_trajectory *t, double time, double p[2], double *heading)
{
    switch (t->type) {
    case NASMC_TRAJ_PENTAGON: polygon(t, 5, time, p, heading); return;
    case NASMC_TRAJ_SQUARE: polygon(t, 4, time, p, heading); return;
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
    case NASMC_TRAJ_WAYPOINTS: {
        const int n = t->waypoint_count;
        int i = 0;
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
        return;
    }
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
