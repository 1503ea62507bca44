/*
 * abfit.c - the fit of alpha(e) across runs (see abfit.h).
 *
 * No memory is obtained.
 */
#include "abfit.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "lsq.h"

rg_status rga_ab_fit(int n, const double *e, const double *alpha,
                      const double *alpha_err, rga_abfit *out)
{
    assert(out && (n == 0 || (e && alpha)));
    memset(out, 0, sizeof *out);
    out->A = out->A_err = out->B = out->B_err = out->cov_lnA_B = (double)NAN;
    out->chi2 = (double)NAN;
    rglsq s;
    memset(&s, 0, sizeof s);
    for (int k = 0; k < n; k++) {
        if (!isfinite(e[k]) || !isfinite(alpha[k])) continue;
        if (!(e[k] >= 0.0 && e[k] < 1.0) || !(alpha[k] < 2.0)) continue;
        double w = 1.0;
        if (alpha_err) {
            if (!(alpha_err[k] > 0.0) || !isfinite(alpha_err[k])) continue;
            w = (2.0 - alpha[k]) / alpha_err[k];
            w *= w;
        }
        double f[2] = {1.0, log(1.0 - e[k] * e[k])};
        rglsq_add(&s, 2, f, log(2.0 - alpha[k]), w);
    }
    out->nused = s.n;
    out->dof = s.n - 2;
    if (s.n < (alpha_err ? 2 : 3)) return RG_ERR_DATA;
    double p[2], cov[3][3];
    if (rglsq_solve(&s, 2, p, cov)) return RG_ERR_FIT;
    double chi = 0.0;
    for (int k = 0; k < n; k++) {
        if (!isfinite(e[k]) || !isfinite(alpha[k])) continue;
        if (!(e[k] >= 0.0 && e[k] < 1.0) || !(alpha[k] < 2.0)) continue;
        double w = 1.0;
        if (alpha_err) {
            if (!(alpha_err[k] > 0.0) || !isfinite(alpha_err[k])) continue;
            w = (2.0 - alpha[k]) / alpha_err[k];
            w *= w;
        }
        double res = log(2.0 - alpha[k]) - p[0] - p[1] * log(1.0 - e[k] * e[k]);
        chi += w * res * res;
    }
    double f = 1.0;
    if (!alpha_err) f = out->dof > 0 ? chi / out->dof : (double)NAN;
    out->chi2 = chi;
    out->A = exp(p[0]);
    out->A_err = out->A * sqrt(f * cov[0][0]);
    out->B = p[1];
    out->B_err = sqrt(f * cov[1][1]);
    out->cov_lnA_B = f * cov[0][1];
    return RG_OK;
}
