/* Kinematic controller, eq. (3) in the form derived in kinematic.h. */
#include "nasmc/kinematic.h"

#include <math.h>

#include "internal.h"

/* tanh(x) = expm1(2x) / (expm1(2x) + 2): one libm call instead of tanh's
 * own, which calls expm1 too. Exact limits +-1; beyond |x| = 20 tanh is 1
 * to double precision, and expm1 would overflow past |x| ~ 355. */
static double fast_tanh(double x)
{
    double t;
    if (x > 20.0) return 1.0;
    if (x < -20.0) return -1.0;
    t = expm1(2.0 * x);
    return t / (t + 2.0);
}

void nasmc_kinematic_control_cs(const nasmc_kinematic_params *p, const double point[3], double c,
                                double s, const double ref_now[2], const double ref_next[2],
                                double x_ref[2], double pose_error[2])
{
    double err[2], v[2];
    int i;
    for (i = 0; i < 2; ++i) {
        const double b = p->saturation[i];
        err[i] = ref_now[i] - point[i];
        /* reference increment plus saturated feedback, per sample */
        v[i] = ref_next[i] - ref_now[i] + b * fast_tanh(p->gain[i] * err[i] / b);
    }
    /* (T0 J)^-1 with J^-1 = [c, s; -s/a, c/a] */
    x_ref[0] = (c * v[0] + s * v[1]) / p->t0;
    x_ref[1] = (-s * v[0] + c * v[1]) / (p->a * p->t0);
    if (pose_error) {
        pose_error[0] = err[0];
        pose_error[1] = err[1];
    }
}

void nasmc_kinematic_control(const nasmc_kinematic_params *p, const double point[3],
                             const double ref_now[2], const double ref_next[2], double x_ref[2],
                             double pose_error[2])
{
    nasmc_kinematic_control_cs(p, point, cos(point[2]), sin(point[2]), ref_now, ref_next, x_ref,
                               pose_error);
}
