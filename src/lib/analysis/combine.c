/*
 * combine.c - estimates combined over blocks or seeds (see combine.h).
 *
 * No memory is obtained.
 */
#include "combine.h"

#include <math.h>

rga_combined rga_combine(int n, const double *x, const double *err)
{
    const double none = (double)NAN;
    rga_combined c = {0, none, none, none, none, none, none};
    double s = 0.0, sw = 0.0, swx = 0.0;
    for (int k = 0; k < n; k++) {
        if (!isfinite(x[k])) continue;
        if (err && !(err[k] > 0.0 && isfinite(err[k]))) continue;
        c.n++;
        s += x[k];
        if (err) {
            double w = 1.0 / (err[k] * err[k]);
            sw += w;
            swx += w * x[k];
        }
    }
    if (c.n == 0) return c;
    c.mean = s / c.n;
    if (err) {
        c.wmean = swx / sw;
        c.werr = 1.0 / sqrt(sw);
    }
    double ss = 0.0, chi = 0.0;
    for (int k = 0; k < n; k++) {
        if (!isfinite(x[k])) continue;
        if (err && !(err[k] > 0.0 && isfinite(err[k]))) continue;
        ss += (x[k] - c.mean) * (x[k] - c.mean);
        if (err) chi += (x[k] - c.wmean) * (x[k] - c.wmean) / (err[k] * err[k]);
    }
    if (c.n >= 2) {
        c.sd = sqrt(ss / (c.n - 1));
        c.err = c.sd / sqrt((double)c.n);
        if (err) c.chi2_dof = chi / (c.n - 1);
    }
    return c;
}
