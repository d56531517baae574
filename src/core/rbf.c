/* RBF layer, eq. (14). */
#include <math.h>

#include "internal.h"

void nasmc_rbf_eval_cached(const nasmc_rbf *rbf, const double inv_scale[NASMC_RBF_INPUTS],
                           const double inv_width2[NASMC_NEURONS],
                           const double in[NASMC_RBF_INPUTS], double out[NASMC_NEURONS])
{
    double z[NASMC_RBF_INPUTS];
    int i, j;
    for (i = 0; i < NASMC_RBF_INPUTS; ++i) z[i] = in[i] * inv_scale[i];
    for (j = 0; j < NASMC_NEURONS; ++j) {
        double d2 = 0.0, arg;
        for (i = 0; i < NASMC_RBF_INPUTS; ++i) {
            const double d = z[i] - rbf->centre[j][i];
            d2 += d * d;
        }
        arg = d2 * inv_width2[j];
        /* exp below -60 is under 1e-26: take it as 0 rather than pay for
         * the slow path of subnormal results. */
        out[j] = arg < 60.0 ? exp(-arg) : 0.0;
    }
}

void nasmc_rbf_eval(const nasmc_rbf *rbf, const double in[NASMC_RBF_INPUTS],
                    double out[NASMC_NEURONS])
{
    double inv_scale[NASMC_RBF_INPUTS], inv_width2[NASMC_NEURONS];
    int i;
    for (i = 0; i < NASMC_RBF_INPUTS; ++i) inv_scale[i] = 1.0 / rbf->scale[i];
    for (i = 0; i < NASMC_NEURONS; ++i) inv_width2[i] = 1.0 / (rbf->width[i] * rbf->width[i]);
    nasmc_rbf_eval_cached(rbf, inv_scale, inv_width2, in, out);
}
