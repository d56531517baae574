/*
 * nasmc/trajectory.h - reference trajectories r_ref(t) of the control
 * point, evaluated at any time without allocation.
 *
 *   PENTAGON   the paper's: starts at `start`, first side along `heading`,
 *              turning left 72 deg at each corner; side `size` [m] at
 *              `speed` [m/s], repeating.
 *   SQUARE     the same with 4 sides and 90 deg turns.
 *   CIRCLE     radius [m] about `center`, counter-clockwise at `speed`;
 *              starts at center - (0, radius), heading +x.
 *   LEMNISCATE figure eight of Gerono: center + (s sin wt, (s/2) sin 2wt)
 *              with s = size, w = 2 pi / period.
 *   WAYPOINTS  time-stamped points, linear in between, held after the last.
 *   IDENTIFICATION  a path that excites both speed channels for
 *              identifying the robot (nasmc_identify): the Lissajous curve
 *              center + h (sin 3p, sin 2p), h = 0.4 size, so the reference
 *              stays in the middle 80 % of the square of side `size` about
 *              `center`. The phase rate w (dp/dt) is the largest that keeps
 *              the path speed <= `speed`, its acceleration <= `accel`, its
 *              heading rate <= `turn_rate` and the heading's acceleration
 *              <= `turn_accel`; it starts from rest at `center`, the phase
 *              rate rising smoothly from 0 to w over the ramp time
 *              nasmc_identification_ramp_time().
 *
 * corner_accel > 0 blends the corners of polygons (after the start) and
 * the inner waypoints: the velocity ramps from one leg's to the next over
 * [tc - tau, tc + tau], tau = |jump| / (2 corner_accel) capped at half of
 * either leg; the point is back on the sharp path, on time, at both ends
 * and cuts the corner by at most |jump|^2 / (8 corner_accel).
 */
#ifndef NASMC_TRAJECTORY_H
#define NASMC_TRAJECTORY_H

#ifdef __cplusplus
extern "C" {
#endif

#define NASMC_MAX_WAYPOINTS 256

typedef enum {
    NASMC_TRAJ_PENTAGON = 0,
    NASMC_TRAJ_CIRCLE,
    NASMC_TRAJ_SQUARE,
    NASMC_TRAJ_LEMNISCATE,
    NASMC_TRAJ_WAYPOINTS,
    NASMC_TRAJ_IDENTIFICATION,
    NASMC_TRAJ_TYPE_COUNT
} nasmc_trajectory_type;

typedef struct {
    nasmc_trajectory_type type;
    double size;      /* polygon side, lemniscate half-width, identification square [m] */
    double radius;    /* circle [m] */
    double speed;     /* path speed [m/s] (polygons, circle); identification: peak */
    double period;    /* lemniscate period [s] */
    double center[2]; /* circle, lemniscate, identification [m] */
    /* identification: peak path acceleration [m/s^2], heading rate [rad/s]
     * and heading acceleration [rad/s^2] */
    double accel;
    double turn_rate;
    double turn_accel;
    double start[2];     /* polygons [m] */
    double heading;      /* polygons: first side [rad] */
    double corner_accel; /* polygons, waypoints: corner blend [m/s^2]; 0 = sharp */
    int waypoint_count;
    double waypoint_time[NASMC_MAX_WAYPOINTS]; /* strictly increasing [s] */
    double waypoint[NASMC_MAX_WAYPOINTS][2];   /* [m] */
} nasmc_trajectory;

/* Pentagon of 2 m sides at 0.2 m/s from (0, 0). */
void nasmc_trajectory_default(nasmc_trajectory *t);

/* 0 if usable; otherwise -1 and a message naming the field. */
int nasmc_trajectory_validate(const nasmc_trajectory *t, char *message, int message_len);

/* r_ref(time) [m]. */
void nasmc_trajectory_eval(const nasmc_trajectory *t, double time, double point[2]);

/* r_ref at time, time + t0 and time + 2 t0: the three samples the
 * controller's input needs (nasmc_input.ref). */
void nasmc_trajectory_references(const nasmc_trajectory *t, double time, double t0,
                                 double ref[3][2]);

/* r_ref at time + j t0 for j = 0 .. count-1: with a command delay the
 * controller reads further ahead (nasmc_input.ref, ref_count). */
void nasmc_trajectory_samples(const nasmc_trajectory *t, double time, double t0, double ref[][2],
                              int count);

/* The heading of the path at time [rad]: where the robot should face. */
double nasmc_trajectory_heading(const nasmc_trajectory *t, double time);

/* Identification path: its phase rate w [rad/s] (the largest within the
 * four limits) and the time over which it rises from 0 to w [s]. */
double nasmc_identification_phase_rate(const nasmc_trajectory *t);
double nasmc_identification_ramp_time(const nasmc_trajectory *t);

const char *nasmc_trajectory_type_name(nasmc_trajectory_type type);
/* NASMC_TRAJ_TYPE_COUNT for an unknown name. */
nasmc_trajectory_type nasmc_trajectory_type_from_name(const char *name);

#ifdef __cplusplus
}
#endif
#endif /* NASMC_TRAJECTORY_H */
