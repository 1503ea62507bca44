/*
 * test_tailfit.c - the sensitivity machinery of the tail fits
 * on synthetic data: samples drawn with a fixed seed from a symmetric
 * density f(x) = exp(-g(|x|)) / Z, histogrammed into the bins the runs use
 * (width 0.05, +-12) with P = count / (N w / Z), i.e. P(0) = 1 exactly.
 *
 * Drifting law: g(x) = x^2 / (2 (1 + x/c)), whose local exponent
 * d ln g / d ln x = 2 - x / (c + x) falls from 1.73 at x = 1.5 to 1.5 at
 * x = c = 4. Constant law: g(x) = gamma x^alpha (alpha 1.6, gamma 0.5).
 *
 * The truth of a window is not a number the code printed: it is the same
 * fit of the noise-free expected counts of each bin (the density
 * integrated over the bin by 16-point Gauss-Legendre, Z by Simpson's rule
 * on +-40), a fit that recovers the law's own exponent when the law is a
 * stretched exponential (checked). The samples' windows must agree with
 * the truth within errors, their drift with x_min must come out (drifting
 * law) or be absent (constant law), and the local exponent must follow
 * 2 - x/(c + x) point by point within its counting errors.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "rng.h"
#include "tailfit.h"

#define NBIN 480
#define WIDTH 0.05
#define NSAMP 2000000
#define C_DRIFT 4.0
#define G_CONST 0.5
#define A_CONST 1.6

static const double XMIN[5] = {1.5, 2.0, 2.5, 3.0, 3.5};

static double g_drift(double x) { return x * x / (2 * (1 + x / C_DRIFT)); }
static double g_const(double x) { return G_CONST * pow(x, A_CONST); }

/* Z = integral of exp(-g(|x|)) over the line (Simpson, +-40) */
static double norm_of(double (*g)(double))
{
    int n = 80000;
    double h = 40.0 / n, s = 1.0; /* exp(-g(0)) */
    for (int i = 1; i <= n; i++)
        s += (i == n ? 1 : (i % 2 ? 4 : 2)) * exp(-g(i * h));
    return 2 * s * h / 3;
}

static void make_bins(rga_vdf_bin *b)
{
    for (int j = 0; j < NBIN; j++) {
        memset(&b[j], 0, sizeof b[j]);
        b[j].x_lo = (j - NBIN / 2) * WIDTH;
        b[j].x_hi = (j - NBIN / 2 + 1) * WIDTH;
        b[j].x = 0.5 * (b[j].x_lo + b[j].x_hi);
    }
}

/* The expected counts of n samples (non-integer), norm = n w / Z. */
static void expected_bins(double (*g)(double), double n, rga_vdf_bin *b)
{
    static const double X[8] = {0.0950125098376374, 0.2816035507792589,
                                0.4580167776572274, 0.6178762444026438,
                                0.7554044083550030, 0.8656312023878318,
                                0.9445750230732326, 0.9894009349916499};
    static const double W[8] = {0.1894506104550685, 0.1826034150449236,
                                0.1691565193950025, 0.1495959888165767,
                                0.1246289712555339, 0.0951585116824928,
                                0.0622535239386479, 0.0271524594117541};
    double Z = norm_of(g);
    make_bins(b);
    for (int j = 0; j < NBIN; j++) {
        double m = b[j].x, h = 0.5 * WIDTH, s = 0;
        for (int q = 0; q < 8; q++)
            s += W[q] * (exp(-g(fabs(m + h * X[q]))) + exp(-g(fabs(m - h * X[q]))));
        b[j].count = n * s * h / Z;
        b[j].norm = n * WIDTH / Z;
    }
}

/* n samples by rejection from a Laplace density exp(-|x|) (g(x) >= x -
 * lnM for both laws), counted into b with norm = n w / Z. */
static void sampled_bins(double (*g)(double), double lnM, int n,
                         unsigned long long seed, rga_vdf_bin *b)
{
    rg_rng r;
    rgrng_seed(&r, seed);
    double Z = norm_of(g);
    make_bins(b);
    for (int k = 0; k < n;) {
        double u = rgrng_uniform(&r), x = -log(1 - rgrng_uniform(&r));
        /* accept with exp(-g(x)) / (M exp(-x)) <= 1 */
        double a = exp(-g(x) + x - lnM);
        CHECK(a <= 1.0, "rejection bound broken at x = %g", x);
        if (rgrng_uniform(&r) >= a) continue;
        if (u < 0.5) x = -x;
        int j = (int)floor(x / WIDTH) + NBIN / 2;
        if (j >= 0 && j < NBIN) b[j].count += 1;
        k++;
    }
    for (int j = 0; j < NBIN; j++) b[j].norm = n * WIDTH / Z;
}

/* Window fits of b at every x_min with the cut of min_count counts taken
 * from cutbins (the samples', so that truth and samples share the range). */
static void windows(const rga_vdf_bin *b, const rga_vdf_bin *cutbins,
                    double min_count, rga_tail *t)
{
    for (int k = 0; k < 5; k++) {
        double cut = rga_tail_cut(cutbins, NBIN, XMIN[k], min_count);
        CHECK(isfinite(cut) && cut > XMIN[k] + 0.5, "cut %g at x_min %g", cut,
              XMIN[k]);
        rg_status st = rga_tail_fit_range(b, NBIN, XMIN[k], cut, &t[k]);
        CHECK(st == RG_OK, "window x_min %g: status %d", XMIN[k], (int)st);
    }
}

/* The cut rule and the fixed range agree with rga_tail_fit's own range. */
static void range_rule(void)
{
    static rga_vdf_bin b[NBIN];
    sampled_bins(g_drift, 0.7, 200000, 7, b);
    rga_tail_opts o;
    rga_tail_defaults(&o);
    rga_tail t0, t1;
    CHECK(rga_tail_fit(b, NBIN, &o, &t0) == RG_OK, "default fit");
    double cut = rga_tail_cut(b, NBIN, o.x_min, o.min_count);
    CHECK_NEAR(cut, t0.x_hi, 1e-12, "cut = the default fit's x_hi");
    CHECK(rga_tail_fit_range(b, NBIN, o.x_min, cut, &t1) == RG_OK, "range fit");
    CHECK_NEAR(t1.alpha, t0.alpha, 1e-9, "the same range, the same alpha");
    CHECK(t1.nbin == t0.nbin && t1.x_lo == t0.x_lo, "same bins");
    /* a fixed range also fits bins without counts (Poisson zeros) */
    rga_tail t2;
    CHECK(rga_tail_fit_range(b, NBIN, 2.0, 8.0, &t2) == RG_OK &&
              t2.x_hi > t0.x_hi,
          "range through empty bins: status, x_hi %g", t2.x_hi);
    CHECK(rga_tail_fit_range(b, NBIN, 3.0, 2.0, &t2) == RG_ERR_PARAM,
          "x_max below x_min is refused");
    CHECK(!isfinite(rga_tail_cut(b, NBIN, 2.0, 0.5)), "min_count < 1 refused");
}

/* The truth of a stretched exponential is its own exponent: the fit of
 * the noise-free bins recovers alpha in every window (the Gauss-Legendre
 * integration of the model over each bin removes the bin-width bias). */
static void truth_is_exact(void)
{
    static rga_vdf_bin e[NBIN];
    expected_bins(g_const, NSAMP, e);
    rga_tail t[5];
    windows(e, e, 20.0, t);
    for (int k = 0; k < 5; k++) {
        CHECK_NEAR(t[k].alpha, A_CONST, 1e-4, "alpha of the exact bins");
        CHECK_NEAR(t[k].gamma, G_CONST, 1e-4, "gamma of the exact bins");
    }
}

/* Drifting law: every window agrees with its truth within 3 sigma, and
 * alpha falls with x_min as the truth does. */
static void drift_comes_out(void)
{
    static rga_vdf_bin s[NBIN], e[NBIN];
    sampled_bins(g_drift, 0.7, NSAMP, 20260101, s);
    expected_bins(g_drift, NSAMP, e);
    for (int c = 0; c < 2; c++) {
        double mc = c ? 100.0 : 20.0;
        rga_tail ts[5], te[5];
        windows(s, s, mc, ts);
        windows(e, s, mc, te);
        for (int k = 0; k < 5; k++) {
            char what[64];
            snprintf(what, sizeof what, "alpha, x_min %g, cut %g", XMIN[k], mc);
            CHECK_SIGMA(ts[k].alpha, te[k].alpha, 3.0, ts[k].alpha_err, 0.1, what);
            /* the truth lies between the local exponents at the window's ends */
            double lo = 2 - te[k].x_hi / (C_DRIFT + te[k].x_hi),
                   hi = 2 - te[k].x_lo / (C_DRIFT + te[k].x_lo);
            CHECK(te[k].alpha > lo && te[k].alpha < hi,
                  "truth %g outside the local exponents [%g, %g]", te[k].alpha,
                  lo, hi);
        }
        /* the drift from x_min 1.5 to 3: the truth's, and significant */
        double ds = ts[3].alpha - ts[0].alpha, dt = te[3].alpha - te[0].alpha;
        double err = hypot(ts[3].alpha_err, ts[0].alpha_err);
        CHECK(dt < -0.05, "the law drifts: %g", dt);
        CHECK(ds < -5 * err, "drift %g +- %g not significant", ds, err);
        CHECK_SIGMA(ds, dt, 3.0, err, 0.1, "drift alpha(3) - alpha(1.5)");
    }
}

/* Constant law: alpha the same in every window within errors. */
static void no_drift(void)
{
    static rga_vdf_bin s[NBIN];
    sampled_bins(g_const, 0.6, NSAMP, 42, s);
    for (int c = 0; c < 2; c++) {
        rga_tail ts[5];
        windows(s, s, c ? 100.0 : 20.0, ts);
        for (int k = 0; k < 5; k++)
            CHECK_SIGMA(ts[k].alpha, A_CONST, 3.0, ts[k].alpha_err, 0.1,
                        "constant alpha in a window");
        double ds = ts[3].alpha - ts[0].alpha;
        CHECK(fabs(ds) < 3 * hypot(ts[3].alpha_err, ts[0].alpha_err),
              "no drift: %g", ds);
    }
}

/* The local exponent follows 2 - x/(c + x), and is flat at 1.6 for the
 * constant law. */
static void local_exponent(void)
{
    static rga_vdf_bin s[NBIN];
    rga_tail_local_pt pt[64];
    for (int law = 0; law < 2; law++) {
        sampled_bins(law ? g_const : g_drift, law ? 0.6 : 0.7, NSAMP,
                     law ? 5 : 6, s);
        int n = rga_tail_local(s, NBIN, 0.25, 100.0, pt, 64);
        CHECK(n >= 12, "points: %d", n);
        int used = 0, bad = 0;
        double chi2 = 0;
        for (int k = 0; k < n; k++) {
            if (pt[k].x < 1.0) continue; /* ln(-ln P) is steep near 0 */
            double want = law ? A_CONST : 2 - pt[k].x / (C_DRIFT + pt[k].x);
            double z = (pt[k].slope - want) / pt[k].err;
            chi2 += z * z;
            used++;
            bad += fabs(z) > 4;
        }
        CHECK(used >= 10 && bad == 0, "law %d: %d of %d points beyond 4 sigma",
              law, bad, used);
        CHECK(chi2 / used < 2.0, "law %d: chi2/point %g", law, chi2 / used);
        /* the coarse bins reach x = 5 at 2e6 samples */
        CHECK(pt[n - 1].x > 4.5, "last point at %g", pt[n - 1].x);
    }
    CHECK(rga_tail_local(s, NBIN, 0.0, 100.0, pt, 64) == -1, "width 0 refused");
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"range_rule", range_rule},
        {"truth_is_exact", truth_is_exact},
        {"drift_comes_out", drift_comes_out},
        {"no_drift", no_drift},
        {"local_exponent", local_exponent},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}
