/*
 * nasmc/model.h - discrete Pioneer models, eqs. (1) and (2).
 *
 * Velocity-input model of a differential-drive robot. x = [x1, x2] is the
 * measured speed (x1 linear [m/s], x2 angular [rad/s]); u = [u1, u2] the
 * speed command sent to the robot; r = [rx, ry] the control point, a [m]
 * ahead of the wheel axle on the robot's heading psi [rad].
 *
 * Identified parameters theta of the velocity-input model (De La Cruz and
 * Carelli 2008; Martins et al. 2008):
 *   du/dt = (th3/th1) w^2 - (th4/th1) u + u_ref/th1
 *   dw/dt = -(th5/th2) u w - (th6/th2) w + w_ref/th2
 * Euler at T0 gives eq. (2) with
 *   kappa1 = th1/T0, kappa2 = th2/T0, kappa3 = th3,
 *   kappa4 = th1/T0 - th4, kappa5 = th5, kappa6 = th2/T0 - th6.
 *
 * Eq. (2) in compact form (4): x(k+1) = f(x(k)) + g u(k) + delta(k), with
 *   f1 = (kappa3 x2^2 + kappa4 x1) / kappa1,  g1 = 1/kappa1,
 *   f2 = (-kappa5 x1 x2 + kappa6 x2) / kappa2, g2 = 1/kappa2.
 */
#ifndef NASMC_MODEL_H
#define NASMC_MODEL_H

#ifdef __cplusplus
extern "C" {
#endif

/* theta[0..5] = th1..th6 (th1, th2 [s]; th3 [s m/rad^2]; th4, th6 [-];
 * th5 [s/m]). */
typedef struct {
    double theta[6];
} nasmc_theta;

/* kappa[0..5] = kappa1..kappa6 of eq. (2). */
typedef struct {
    double kappa[6];
} nasmc_kappa;

/* Robots identified in De La Cruz and Carelli (2008) and Martins et al.
 * (2008); theta in the units of nasmc_theta. */
typedef enum {
    NASMC_ROBOT_P2_WITH_COMPUTER = 0, /* default robot */
    NASMC_ROBOT_P2_WITHOUT_COMPUTER,
    NASMC_ROBOT_P3DX_WITH_LASER,
    NASMC_ROBOT_P3DX_WITHOUT_LASER,
    NASMC_ROBOT_P3DX_SECOND_ID,
    NASMC_ROBOT_COUNT
} nasmc_robot_id;

/* Identified theta of a robot; NULL name for an unknown id. */
const nasmc_theta *nasmc_robot_theta(nasmc_robot_id id);
/* Short stable name ("p2_with_computer", ...), used in YAML files. */
const char *nasmc_robot_name(nasmc_robot_id id);

/* Euler map theta -> kappa at sample time t0 [s]. */
nasmc_kappa nasmc_kappa_from_theta(const nasmc_theta *theta, double t0);

/* f(x) and diag(g) of eq. (4) for the given kappa. */
void nasmc_dynamics_f(const nasmc_kappa *kappa, const double x[2], double f_out[2]);
void nasmc_dynamics_g(const nasmc_kappa *kappa, double g_out[2]);

/* Eq. (2): x_next = f(x) + g u + delta_x (delta_x may be NULL). */
void nasmc_dynamics_step(const nasmc_kappa *kappa, const double x[2], const double u[2],
                         const double delta_x[2], double x_next[2]);

/* Eq. (1): control point pose [rx, ry, psi] one sample ahead, driven by
 * speeds x over t0, plus slip delta_r = [dr1, dr2] (may be NULL). */
void nasmc_kinematics_step(const double pose[3], const double x[2], double a, double t0,
                           const double delta_r[2], double pose_next[3]);

/* Control point r = base + a [cos psi, sin psi] and back. */
void nasmc_base_to_control_point(const double base[3], double a, double point[3]);
void nasmc_control_point_to_base(const double point[3], double a, double base[3]);

#ifdef __cplusplus
}
#endif
#endif /* NASMC_MODEL_H */
