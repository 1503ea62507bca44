/*
 * stats.c - blocking error estimates and a line fit (see stats.h).
 */
#include "stats.h"

#include <math.h>
#include <stdlib.h>

#define MIN_BLOCKS 8

rg_estimate rgst_block_mean(const double *x, size_t n)
{
    rg_estimate est = {NAN, NAN, 0};
    double *b = malloc((n ? n : 1) * sizeof *b);
    if (!b) return est;
    size_t m = 0;
    double sum = 0.0;
    for (size_t k = 0; k < n; k++)
        if (!isnan(x[k])) {
            b[m++] = x[k];
            sum += x[k];
        }
    est.n = m;
    if (m == 0) {
        free(b);
        return est;
    }
    est.mean = sum / (double)m;
    double best = NAN;
    while (m >= MIN_BLOCKS) {
        double var = 0.0;
        for (size_t k = 0; k < m; k++) var += (b[k] - est.mean) * (b[k] - est.mean);
        double se = sqrt(var / ((double)m * (double)(m - 1)));
        if (isnan(best) || se > best) best = se;
        size_t h = m / 2;
        for (size_t k = 0; k < h; k++) b[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
        m = h;
    }
    est.err = best;
    free(b);
    return est;
}

rg_estimate rgst_block_ratio(const double *a, const double *b, size_t n)
{
    rg_estimate ea = rgst_block_mean(a, n), eb = rgst_block_mean(b, n);
    rg_estimate out = {NAN, NAN, ea.n};
    if (ea.n == 0 || eb.n == 0 || eb.mean == 0.0) return out;
    double R = ea.mean / eb.mean;
    double *lin = malloc(n * sizeof *lin);
    if (!lin) return out;
    for (size_t k = 0; k < n; k++) lin[k] = (a[k] - R * b[k]) / eb.mean;
    rg_estimate el = rgst_block_mean(lin, n);
    free(lin);
    out.mean = R;
    out.err = el.err;
    return out;
}

rg_status rgst_line_fit(const double *x, const double *y, size_t n,
                        double *slope, double *intercept)
{
    if (n < 2) return RG_ERR_DATA;
    double sx = 0, sy = 0;
    for (size_t k = 0; k < n; k++) sx += x[k], sy += y[k];
    double mx = sx / (double)n, my = sy / (double)n, sxx = 0, sxy = 0;
    for (size_t k = 0; k < n; k++) {
        sxx += (x[k] - mx) * (x[k] - mx);
        sxy += (x[k] - mx) * (y[k] - my);
    }
    if (sxx == 0.0) return RG_ERR_FIT;
    *slope = sxy / sxx;
    *intercept = my - *slope * mx;
    return RG_OK;
}
