/*
 * nasmc/plant.h - a simulated Pioneer on the discrete models (1) and (2),
 * with the disturbances the controller must survive. It is independent of
 * the controller: its own theta, limits and seeded randomness.
 *
 * One sample k -> k+1 of nasmc_plant_step(p, command):
 *  1. the command joins a FIFO of delay_steps samples; the command leaving
 *     it (the oldest) is clipped by the robot's firmware to max_speed and a
 *     rate of max_accel T0 per sample;
 *  2. load changes whose time has come scale theta (from the base theta);
 *  3. eq. (2) with delta_x = speed_bias + N(0, speed_noise_std);
 *  4. eq. (1) for the control point with the speeds of step k and
 *     delta_r = N(0, slip_std) on each axis.
 * nasmc_plant_measure() gives odometry: the base pose and speeds of now,
 * plus N(0, odometry_noise_std) on x, y (m), psi (rad) and speeds.
 */
#ifndef NASMC_PLANT_H
#define NASMC_PLANT_H

#include <stdint.h>

#include "nasmc/model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NASMC_PLANT_MAX_DELAY 32
#define NASMC_PLANT_MAX_LOAD_CHANGES 16
/* Eq. (2) is integrated in steps of at most this [s] within a sample: an
 * explicit step longer than twice a robot's time constant diverges by
 * itself (a light Pioneer 2, theta2 / theta6 = 0.1 s under a lighter load,
 * at T0 = 0.2 s: w(k+1) = -1.02 w(k)). T0 <= 0.1 s is one step. */
#define NASMC_PLANT_MAX_SUBSTEP 0.1
/* ... and in at most this many: a sample time beyond 10 s (no robot's) is
 * integrated in coarser steps rather than in unbounded time. */
#define NASMC_PLANT_MAX_SUBSTEPS 100

typedef struct {
    double time;           /* [s] from the start */
    double theta_scale[6]; /* theta = base theta * scale, from then on */
} nasmc_load_change;

typedef struct {
    nasmc_theta theta;      /* the true robot */
    double t0;              /* [s] */
    double a;               /* [m] */
    double initial_pose[3]; /* base [x, y, psi] */
    double max_speed[2];    /* firmware clamp [m/s, rad/s], > 0 */
    double max_accel[2];    /* firmware rate clamp, > 0 */
    int delay_steps;        /* 0 .. NASMC_PLANT_MAX_DELAY */
    /* 0: eq. (1) as the paper writes it, r(k+1) from x(k); 1: from x(k+1),
     * the speed over the same sample, as a Pioneer's encoder odometry and
     * Stage (AMRISim) give pose and speed */
    int pose_from_new_speed;
    double slip_std;              /* delta_r std per axis per sample [m] */
    double speed_noise_std[2];    /* delta_x std per sample [m/s, rad/s] */
    double speed_bias[2];         /* constant delta_x [m/s, rad/s] */
    double odometry_noise_std[3]; /* [m, rad, m/s and rad/s] */
    int load_change_count;
    nasmc_load_change load_changes[NASMC_PLANT_MAX_LOAD_CHANGES];
    uint64_t seed;
} nasmc_plant_settings;

typedef struct {
    nasmc_plant_settings settings;
    double point[3];   /* true control point pose [rx, ry, psi] */
    double speed[2];   /* true x(k) */
    double applied[2]; /* last command applied after firmware clamps */
    double queue[NASMC_PLANT_MAX_DELAY + 1][2];
    int queue_head;
    nasmc_theta theta_now; /* theta after load changes */
    nasmc_kappa kappa_now; /* of theta_now at the substep T0 / substeps */
    int substeps;          /* eq. (2) steps per sample */
    int next_load_change;
    uint64_t step;
    uint64_t rng;
} nasmc_plant;

typedef struct {
    double pose[3];  /* base pose, as odometry reports it */
    double speed[2]; /* measured speeds */
} nasmc_odometry;

/* Pioneer 2 with on-board computer, T0 0.1 s, a 0.2 m, speed limits
 * 0.75 m/s and 1.745 rad/s, acceleration limits 1 m/s^2 and 5 rad/s^2,
 * no disturbance, seed 1. */
void nasmc_plant_settings_default(nasmc_plant_settings *s);

/* 0 on success; otherwise -1 and a message naming the setting. */
int nasmc_plant_init(nasmc_plant *p, const nasmc_plant_settings *s, char *message, int message_len);

void nasmc_plant_step(nasmc_plant *p, const double command[2]);
void nasmc_plant_measure(nasmc_plant *p, nasmc_odometry *odom);

/* Simulated time of the current sample [s]. */
double nasmc_plant_time(const nasmc_plant *p);

/* Steps of eq. (2) per sample at sample time t0: ceil(t0 /
 * NASMC_PLANT_MAX_SUBSTEP), at least 1, at most NASMC_PLANT_MAX_SUBSTEPS. */
int nasmc_plant_substeps(double t0);

/* Seeded generator shared by the plant and the weight initialisation:
 * splitmix64, uniform in [0, 1) and standard normal (Box-Muller). */
uint64_t nasmc_rng_next(uint64_t *state);
double nasmc_rng_uniform(uint64_t *state);
double nasmc_rng_normal(uint64_t *state);

#ifdef __cplusplus
}
#endif
#endif /* NASMC_PLANT_H */
