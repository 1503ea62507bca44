/*
 * test_stats.c - the blocking error estimator (stats.h) against series of
 * known correlation.
 *
 * An AR(1) series x_k = a x_{k-1} + sqrt(1 - a^2) e_k (e_k independent
 * standard normal, x_0 drawn from the stationary law) has unit variance,
 * autocorrelation a^|k| and integrated autocorrelation time
 * tau = (1 + a) / (1 - a); the exact variance of the mean of n values is
 *   Var = (1/n) [tau - 2 a (1 - a^n) / (n (1 - a)^2)].
 * Over many independent series the blocking error must match sqrt(Var) on
 * average (not the naive sqrt(1/n), too small by sqrt(tau)), and the true
 * mean 0 must lie within two error bars about as often as for a Gaussian.
 * Also: the ratio estimator, NaN entries, the line fit. Fixed seeds; the
 * generator is the test's own (splitmix64), not the library's.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "harness.h"
#include "stats.h"


static void ar1(double *x, size_t n, double a, uint64_t *g)
{
    double c = sqrt(1.0 - a * a);
    x[0] = mix_normal(g);
    for (size_t k = 1; k < n; k++) x[k] = a * x[k - 1] + c * mix_normal(g);
}

static double var_mean_ar1(double a, size_t n)
{
    double dn = (double)n, tau = (1.0 + a) / (1.0 - a);
    return (tau - 2.0 * a * (1.0 - pow(a, dn)) / (dn * (1.0 - a) * (1.0 - a))) /
           dn;
}

/* Many series of n values at each a: the mean error bar over sqrt(Var)
 * within [lo, hi], the coverage of two error bars within [cov_lo, cov_hi],
 * and the spread of the means themselves agreeing with sqrt(Var). */
static void ar1_case(double a, size_t n, int nser, uint64_t seed)
{
    double *x = malloc(n * sizeof *x);
    if (!x) {
        CHECK(0, "out of memory");
        return;
    }
    uint64_t g = seed;
    double sd = sqrt(var_mean_ar1(a, n));
    double sum_err = 0.0, sum_m2 = 0.0;
    int covered = 0;
    for (int k = 0; k < nser; k++) {
        ar1(x, n, a, &g);
        rg_estimate e = rgst_block_mean(x, n);
        CHECK(e.n == n && isfinite(e.err) && e.err > 0.0, "series %d: n %zu "
              "err %g", k, e.n, e.err);
        sum_err += e.err;
        sum_m2 += e.mean * e.mean;
        if (fabs(e.mean) <= 2.0 * e.err) covered++;
    }
    double ratio = sum_err / nser / sd;
    double spread = sqrt(sum_m2 / nser) / sd; /* 1 within ~1/sqrt(2 nser) */
    double cover = (double)covered / nser;
    double tau = (1.0 + a) / (1.0 - a);
    fprintf(stderr,
            "  a %.2f (tau %.1f), n %zu, %d series: <err> / sqrt(Var) = "
            "%.3f (naive would be %.3f), rms mean / sqrt(Var) = %.3f, "
            "|mean| <= 2 err in %.1f %%\n",
            a, tau, n, nser, ratio, sqrt(1.0 / (double)n) / sd, spread,
            100.0 * cover);
    /* the means spread as the exact formula says (the generator and the
     * formula agree): 4 standard errors of an rms over nser values */
    CHECK_NEAR(spread, 1.0, 4.0 / sqrt(2.0 * nser), "rms of the means");
    /* the error bar: honest (not too small) and not inflated. The estimate
     * at the plateau has a relative scatter of about 1/sqrt(2 * 8) with 8
     * blocks, and the maximum over levels leans high: within 15 % below,
     * 30 % above */
    CHECK(ratio >= 0.85 && ratio <= 1.30, "a %g: <err> / sqrt(Var) = %.3f",
          a, ratio);
    /* two error bars cover the truth in 95 % of series for exact errors;
     * a scattered error bar covers a little less, the ratio bound above
     * keeps it from covering by being wide */
    CHECK(cover >= 0.90, "a %g: coverage %.3f", a, cover);
    free(x);
}

static void t_ar1_white(void) { ar1_case(0.0, 1u << 14, 400, 11); }
static void t_ar1_09(void) { ar1_case(0.9, 1u << 14, 400, 12); }
static void t_ar1_099(void) { ar1_case(0.99, 1u << 16, 200, 13); }

/* The naive standard error of a correlated series is too small by about
 * sqrt(tau): the blocking estimate is not. */
static void t_not_naive(void)
{
    size_t n = 1u << 15;
    double *x = malloc(n * sizeof *x);
    if (!x) return;
    uint64_t g = 21;
    ar1(x, n, 0.95, &g);
    rg_estimate e = rgst_block_mean(x, n);
    double m = 0.0, v = 0.0;
    for (size_t k = 0; k < n; k++) m += x[k];
    m /= (double)n;
    for (size_t k = 0; k < n; k++) v += (x[k] - m) * (x[k] - m);
    double naive = sqrt(v / ((double)n * (double)(n - 1)));
    fprintf(stderr, "  a 0.95: blocking %.4g, naive %.4g, sqrt(Var) %.4g\n",
            e.err, naive, sqrt(var_mean_ar1(0.95, n)));
    CHECK_NEAR(e.mean, m, 1e-12, "mean");
    CHECK(e.err > 3.0 * naive, "blocking %g vs naive %g (sqrt(tau) = 6.2)",
          e.err, naive);
    free(x);
}

/* <a>/<b> with b = 2 + AR(1) noise and a = 3 b + independent noise: the
 * ratio 3 within its error, the error against the spread over series. */
static void t_ratio(void)
{
    size_t n = 1u << 13;
    int nser = 200;
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    if (!a || !b) {
        free(a);
        free(b);
        return;
    }
    uint64_t g = 31;
    double sum_err = 0.0, sum_d2 = 0.0;
    for (int k = 0; k < nser; k++) {
        ar1(b, n, 0.8, &g);
        for (size_t m = 0; m < n; m++) {
            b[m] = 2.0 + 0.2 * b[m];
            a[m] = 3.0 * b[m] + 0.1 * mix_normal(&g);
        }
        rg_estimate r = rgst_block_ratio(a, b, n);
        sum_err += r.err;
        sum_d2 += (r.mean - 3.0) * (r.mean - 3.0);
    }
    /* the ratio fluctuates only through the independent noise: exactly
     * Var = (0.1 / 2)^2 / n to leading order */
    double sd = 0.05 / sqrt((double)n);
    double rms = sqrt(sum_d2 / nser), merr = sum_err / nser;
    fprintf(stderr, "  ratio: rms deviation / theory %.3f, <err> / theory "
            "%.3f\n", rms / sd, merr / sd);
    CHECK_NEAR(rms / sd, 1.0, 4.0 / sqrt(2.0 * nser), "rms of the ratios");
    CHECK(merr / sd >= 0.85 && merr / sd <= 1.3, "<err> / sd = %g", merr / sd);
    free(a);
    free(b);
}

/* NaN entries are skipped; too few values give a NaN error, no crash. */
static void t_nan_and_short(void)
{
    double x[20];
    for (int k = 0; k < 20; k++) x[k] = (k % 3 == 0) ? (double)NAN : (double)k;
    rg_estimate e = rgst_block_mean(x, 20);
    double s = 0.0;
    int m = 0;
    for (int k = 0; k < 20; k++)
        if (k % 3 != 0) s += k, m++;
    CHECK(e.n == (size_t)m, "n %zu, want %d", e.n, m);
    CHECK_NEAR(e.mean, s / m, 1e-12, "mean without NaN");
    rg_estimate z = rgst_block_mean(x, 0);
    CHECK(z.n == 0 && isnan(z.mean) && isnan(z.err), "empty: %g %g", z.mean,
          z.err);
    double few[5] = {1, 2, 3, 4, 5};
    rg_estimate f = rgst_block_mean(few, 5);
    CHECK(f.mean == 3.0 && isnan(f.err), "5 values: mean %g err %g (fewer "
          "than 8 blocks cannot tell)", f.mean, f.err);
}

static void t_line_fit(void)
{
    double x[50], y[50], slope = 0, icpt = 0;
    for (int k = 0; k < 50; k++) {
        x[k] = 0.5 * k - 3.0;
        y[k] = -1.25 * x[k] + 7.0;
    }
    CHECK(rgst_line_fit(x, y, 50, &slope, &icpt) == 0, "fit failed");
    CHECK_NEAR(slope, -1.25, 1e-12, "slope");
    CHECK_NEAR(icpt, 7.0, 1e-12, "intercept");
    CHECK(rgst_line_fit(x, y, 1, &slope, &icpt) != 0, "one point fitted");
    double cx[3] = {1, 1, 1};
    CHECK(rgst_line_fit(cx, y, 3, &slope, &icpt) != 0, "vertical line fitted");
}

static const rgt_case cases[] = {
    {"ar1_white", t_ar1_white},   {"ar1_0.9", t_ar1_09},
    {"ar1_0.99", t_ar1_099},      {"not_naive", t_not_naive},
    {"ratio", t_ratio},           {"nan_and_short", t_nan_and_short},
    {"line_fit", t_line_fit},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
