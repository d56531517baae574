/* Private helpers shared by the core's translation units. */
#ifndef NASMC_INTERNAL_H
#define NASMC_INTERNAL_H

#include "nasmc/controller.h"

/* What every law gets: the state d samples ahead (the measured one when
 * d = 0) and both speed references. */
typedef struct {
    const double *x;    /* x(k+d), predicted */
    double x_prev[2];   /* x(k+d-1) */
    double v_prev[2];   /* v(k+d-1): the command applied just before u(k) */
    double x_ref[2];    /* x_ref(k), within max_speed */
    double x_ref_next[2]; /* x_ref(k+1), within max_speed */
    double e[2];        /* x(k) - x_ref(k) */
    int freeze;         /* no adaptation this step */
    int learn[2];       /* the sample x(k) may teach that channel */
    double x_meas[2];   /* x(k) as measured */
    double x_meas_prev[2]; /* x(k-1) */
    double v_meas_prev[2]; /* v(k-1): the command that produced x(k) */
} nasmc_step_context;

/* Laws write the unlimited command; the caller limits it. */
void nasmc_law_sliding(nasmc_controller *c, const nasmc_step_context *ctx,
                       double u_raw[2], nasmc_output *out);
void nasmc_law_pid(nasmc_controller *c, const nasmc_step_context *ctx,
                   double u_raw[2]);
void nasmc_law_adaptive(nasmc_controller *c, const nasmc_step_context *ctx,
                        double u_raw[2]);
/* Learning updates that need the limited command (PID integral, adaptive
 * estimate) run after limiting. */
void nasmc_after_limit_pid(nasmc_controller *c, const nasmc_step_context *ctx,
                           const int clipped[2]);
void nasmc_after_limit_adaptive(nasmc_controller *c,
                                const nasmc_step_context *ctx,
                                const int clipped[2]);

double nasmc_clamp(double v, double lo, double hi);

/* Firmware model (firmware.c). */
void nasmc_firmware_reset(nasmc_controller *c);
void nasmc_firmware_limits_changed(nasmc_controller *c);
/* Step k, x(k) measured: updates the limit detector and the delay
 * estimate; learn[i] says whether x(k) may teach channel i. */
void nasmc_firmware_observe(nasmc_controller *c, const double x[2], int learn[2]);
/* v(k+j), j = 0..d-1: the commands in flight as the firmware will apply
 * them. Returns d. */
int nasmc_firmware_in_flight(const nasmc_controller *c,
                             double v[NASMC_MAX_DELAY_STEPS][2]);
/* u(k) was sent: advances the model to v(k). */
void nasmc_firmware_commit(nasmc_controller *c, const double u[2]);
/* The robot was sent zero for an unknown time. */
void nasmc_firmware_stopped(nasmc_controller *c);
/* A channel's lag run is on: the robot does not follow the model. */
int nasmc_firmware_lagging(const nasmc_controller *c, int channel);

/* (14) with the reciprocals of scale and sigma^2 precomputed. */
void nasmc_rbf_eval_cached(const nasmc_rbf *rbf,
                           const double inv_scale[NASMC_RBF_INPUTS],
                           const double inv_width2[NASMC_NEURONS],
                           const double in[NASMC_RBF_INPUTS],
                           double out[NASMC_NEURONS]);

/* (3) with cos and sin of the heading already known (the step needs them
 * several times per sample). */
void nasmc_kinematic_control_cs(const nasmc_kinematic_params *p,
                                const double point[3], double c, double s,
                                const double ref_now[2],
                                const double ref_next[2], double x_ref[2],
                                double pose_error[2]);

#endif /* NASMC_INTERNAL_H */
