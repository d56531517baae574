/*
 * nasmc/kinematic.h - kinematic controller, eq. (3).
 *
 *   x_ref(k) = (T0 J(psi))^-1 [ r_ref(k+1) - r_ref(k) + b tanh(k r~(k) / b) ]
 *   J(psi)   = [cos psi, -a sin psi; sin psi, a cos psi],  r~ = r_ref - r
 *
 * Eq. (3) as printed applies (T0 J)^-1 to r_ref(k+1) + b tanh(.), which
 * leaves out the current position. Derivation of the form used here: with
 * perfect speed tracking, eq. (1) gives r(k+1) = r(k) + T0 J x_ref(k), so
 *   r(k+1) = r(k) + r_ref(k+1) - r_ref(k) + b tanh(k r~(k)/b)
 *   r~(k+1) = r_ref(k+1) - r(k+1) = r~(k) - b tanh(k r~(k)/b).
 * Per axis this is r~ <- r~ - b tanh(k r~/b): for |r~| << b it contracts
 * by (1 - k) per sample, for large |r~| it closes at most b per sample
 * (the saturation), and since 0 < b tanh(k s/b) <= k s for s > 0, the
 * error never changes sign when 0 < k <= 1.
 */
#ifndef NASMC_KINEMATIC_H
#define NASMC_KINEMATIC_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double gain[2];       /* k_x, k_y of (3) [-], per sample, in (0, 1] */
    double saturation[2]; /* b_x, b_y of (3) [m], > 0 */
    double a;             /* control point offset a [m], > 0 */
    double t0;            /* sample time T0 [s], > 0 */
} nasmc_kinematic_params;

/* Eq. (3). point = control point pose [rx, ry, psi] at k; ref_now and
 * ref_next = r_ref(k), r_ref(k+1) [m]. Writes x_ref [m/s, rad/s] and,
 * if pose_error is not NULL, r~(k) [m]. No limits applied here. */
void nasmc_kinematic_control(const nasmc_kinematic_params *p, const double point[3],
                             const double ref_now[2], const double ref_next[2], double x_ref[2],
                             double pose_error[2]);

#ifdef __cplusplus
}
#endif
#endif /* NASMC_KINEMATIC_H */
