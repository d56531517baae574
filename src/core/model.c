/* Discrete Pioneer models, eqs. (1) and (2). */
#include "nasmc/model.h"

#include <math.h>
#include <stddef.h>

static const nasmc_theta kRobotTheta[NASMC_ROBOT_COUNT] = {
    {{0.3037, 0.2768, -0.0004018, 0.9835, 0.003818, 1.0725}},
    {{0.1992, 0.13736, 0.001954, 0.9907, 0.01554, 0.9866}},
    {{0.2604, 0.2509, -0.000499, 0.9965, 0.00263, 1.0768}},
    {{0.5338, 0.2168, -0.0134, 0.9560, -0.0843, 1.0590}},
    {{0.2183, 0.1918, -0.0050, 0.9993, -0.0279, 1.0142}},
};

static const char *const kRobotName[NASMC_ROBOT_COUNT] = {"p2_with_computer", "p2_without_computer",
                                                          "p3dx_with_laser", "p3dx_without_laser",
                                                          "p3dx_second_id"};

const nasmc_theta *nasmc_robot_theta(nasmc_robot_id id)
{
    if ((int)id < 0 || id >= NASMC_ROBOT_COUNT) return NULL;
    return &kRobotTheta[id];
}

const char *nasmc_robot_name(nasmc_robot_id id)
{
    if ((int)id < 0 || id >= NASMC_ROBOT_COUNT) return NULL;
    return kRobotName[id];
}

nasmc_kappa nasmc_kappa_from_theta(const nasmc_theta *theta, double t0)
{
    const double *th = theta->theta;
    nasmc_kappa k;
    k.kappa[0] = th[0] / t0;
    k.kappa[1] = th[1] / t0;
    k.kappa[2] = th[2];
    k.kappa[3] = th[0] / t0 - th[3];
    k.kappa[4] = th[4];
    k.kappa[5] = th[1] / t0 - th[5];
    return k;
}

void nasmc_dynamics_f(const nasmc_kappa *kappa, const double x[2], double f_out[2])
{
    const double *k = kappa->kappa;
    f_out[0] = (k[2] * x[1] * x[1] + k[3] * x[0]) / k[0];
    f_out[1] = (-k[4] * x[0] * x[1] + k[5] * x[1]) / k[1];
}

void nasmc_dynamics_g(const nasmc_kappa *kappa, double g_out[2])
{
    g_out[0] = 1.0 / kappa->kappa[0];
    g_out[1] = 1.0 / kappa->kappa[1];
}

void nasmc_dynamics_step(const nasmc_kappa *kappa, const double x[2], const double u[2],
                         const double delta_x[2], double x_next[2])
{
    double f[2], g[2];
    nasmc_dynamics_f(kappa, x, f);
    nasmc_dynamics_g(kappa, g);
    x_next[0] = f[0] + g[0] * u[0] + (delta_x ? delta_x[0] : 0.0);
    x_next[1] = f[1] + g[1] * u[1] + (delta_x ? delta_x[1] : 0.0);
}

void nasmc_kinematics_step(const double pose[3], const double x[2], double a, double t0,
                           const double delta_r[2], double pose_next[3])
{
    const double c = cos(pose[2]), s = sin(pose[2]);
    const double psi = pose[2];
    pose_next[0] = pose[0] + t0 * (c * x[0] - a * s * x[1]) + (delta_r ? delta_r[0] : 0.0);
    pose_next[1] = pose[1] + t0 * (s * x[0] + a * c * x[1]) + (delta_r ? delta_r[1] : 0.0);
    pose_next[2] = psi + t0 * x[1];
}

void nasmc_base_to_control_point(const double base[3], double a, double point[3])
{
    const double psi = base[2];
    point[0] = base[0] + a * cos(psi);
    point[1] = base[1] + a * sin(psi);
    point[2] = psi;
}

void nasmc_control_point_to_base(const double point[3], double a, double base[3])
{
    const double psi = point[2];
    base[0] = point[0] - a * cos(psi);
    base[1] = point[1] - a * sin(psi);
    base[2] = psi;
}
