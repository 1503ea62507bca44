/*
 * test_hcsstat.c - the cooling state's estimators (hcsstat.h) on samples
 * whose answers are exact:
 *   - Maxwellian velocities and spins, independent: a20 = a02 = a11 = 0,
 *     <cos^2 Psi> = 1/3, <P_2> = <P_4> = 0, within 4 standard errors over
 *     independent configurations;
 *   - components uniform on [-1, 1] (kurtosis 9/5): a20 = (9/5 - 3)/5 =
 *     -0.24;
 *   - spins w = s c with s a Gaussian scalar: cos^2 Psi = 1, a11 = 5/3 - 1
 *     = 2/3, a02 = (3/5) 3 (5/3) - 1 = 2;
 *   - spins of Maxwellian size whose direction about C has the density
 *     (1 + g P_2(x))/2, x = cos Psi: <P_2> = g/5, <P_4> = 0, <cos^2 Psi> =
 *     1/3 + 2g/15, a11 = 0, and the histogram of cos Psi is that density;
 *   - the settling index of a step (exact) and of a noisy exponential
 *     relaxation (where its window means come within 4 sigma);
 *   - the closure: the root satisfies its quadratic and makes T and theta
 *     cool at one rate, equipartition for elastic perfectly rough spheres,
 *     the white-noise ratio equal to the shear one of collide.h, theta/T
 *     relaxing at the stated rate in an integration of the closure's
 *     equations, and the first Sonine values at e = 1, 1/sqrt 2 and 1/2;
 *   - the observer's row (cellobs_hcs.c): in a gas without shear its
 *     results are the means over the second half of the configurations of
 *     the snapshots' own values, they survive a saved state exactly, and a
 *     sheared gas has none.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cellobs.h"
#include "collide.h"
#include "harness.h"
#include "hcsstat.h"
#include "rng.h"

static rg_vec3 gauss3(rg_rng *g)
{
    double x = rgrng_normal(g), y = rgrng_normal(g);
    return rgv_make(x, y, rgrng_normal(g));
}

/* mean and standard error of x[0..n) (independent samples) */
static void mean_se(const double *x, int n, double *m, double *se)
{
    double s = 0, ss = 0;
    for (int i = 0; i < n; i++) s += x[i];
    *m = s / n;
    for (int i = 0; i < n; i++) ss += (x[i] - *m) * (x[i] - *m);
    *se = sqrt(ss / (n - 1) / n);
}

enum { N = 20000, CONF = 60 };

/* the snapshot's values over CONF configurations made by fill */
static void over_configs(void (*fill)(rg_rng *, rg_vec3 *, rg_vec3 *),
                         rga_hist *h, double m[7], double se[7])
{
    static rg_vec3 v[N], w[N];
    static double x[7][CONF];
    rg_rng g;
    rgrng_seed(&g, 2385);
    for (int c = 0; c < CONF; c++) {
        fill(&g, v, w);
        rga_hcs_snap s;
        rga_hcs_snapshot(N, v, w, 0.4, h, &s);
        double row[7] = {s.a20, s.a02, s.a11, s.cos2, s.P2, s.P4,
                         s.theta / s.T};
        for (int k = 0; k < 7; k++) x[k][c] = row[k];
    }
    for (int k = 0; k < 7; k++) mean_se(x[k], CONF, &m[k], &se[k]);
}

static void fill_maxwell(rg_rng *g, rg_vec3 *v, rg_vec3 *w)
{
    /* a drift on both, which the estimators take off */
    for (int i = 0; i < N; i++) {
        v[i] = rgv_add(rgv_scale(gauss3(g), 1.7), rgv_make(0.3, -0.2, 5));
        w[i] = rgv_add(rgv_scale(gauss3(g), 4.1), rgv_make(-2, 0, 1));
    }
}

static void t_maxwellian(void)
{
    double m[7], se[7];
    over_configs(fill_maxwell, NULL, m, se);
    const char *name[6] = {"a20", "a02", "a11", "cos2", "P2", "P4"};
    double want[6] = {0, 0, 0, 1.0 / 3, 0, 0};
    for (int k = 0; k < 6; k++)
        CHECK_SIGMA(m[k], want[k], 4, se[k], 0.01, name[k]);
    /* theta/T = (kappa/4) <w^2> / <v^2> = 0.1 (4.1/1.7)^2 */
    CHECK_SIGMA(m[6], 0.1 * (4.1 / 1.7) * (4.1 / 1.7), 4, se[6], 0.01,
                "theta/T");
}

static void fill_uniform(rg_rng *g, rg_vec3 *v, rg_vec3 *w)
{
    for (int i = 0; i < N; i++) {
        v[i] = rgv_make(2 * rgrng_uniform(g) - 1, 2 * rgrng_uniform(g) - 1,
                        2 * rgrng_uniform(g) - 1);
        w[i] = gauss3(g);
    }
}

static void t_uniform(void)
{
    double m[7], se[7];
    over_configs(fill_uniform, NULL, m, se);
    CHECK_SIGMA(m[0], -0.24, 4, se[0], 0.01, "a20 of uniform components");
    CHECK_SIGMA(m[1], 0, 4, se[1], 0.01, "a02 of Maxwellian spins");
}

/* in pairs (v, w) and (-v, -w): both means are zero, so C and Omega are
 * v and w exactly */
static void fill_parallel(rg_rng *g, rg_vec3 *v, rg_vec3 *w)
{
    for (int i = 0; i < N; i += 2) {
        v[i] = gauss3(g);
        w[i] = rgv_scale(v[i], rgrng_normal(g));
        v[i + 1] = rgv_scale(v[i], -1);
        w[i + 1] = rgv_scale(w[i], -1);
    }
}

static void t_parallel(void)
{
    double m[7], se[7];
    over_configs(fill_parallel, NULL, m, se);
    CHECK_NEAR(m[3], 1, 1e-12, "cos^2 of parallel vectors");
    CHECK_NEAR(m[4], 1, 1e-12, "P2 of parallel vectors");
    CHECK_NEAR(m[5], 1, 1e-12, "P4 of parallel vectors");
    CHECK_SIGMA(m[2], 2.0 / 3, 4, se[2], 0.02, "a11 of w = s c");
    CHECK_SIGMA(m[1], 2, 4, se[1], 0.1, "a02 of w = s c");
}

#define G_ANG 1.5 /* the density (1 + G P2(x)) / 2 of cos Psi */

static double p2(double x) { return 1.5 * x * x - 0.5; }

/* a unit vector at cos Psi = x from the unit vector a, azimuth phi */
static rg_vec3 at_angle(rg_vec3 a, double x, double phi)
{
    rg_vec3 t = fabs(a.x) < 0.9 ? rgv_make(1, 0, 0) : rgv_make(0, 1, 0);
    rg_vec3 e1 = rgv_cross(a, t);
    e1 = rgv_scale(e1, 1 / sqrt(rgv_norm2(e1)));
    rg_vec3 e2 = rgv_cross(a, e1);
    double s = sqrt(1 - x * x);
    return rgv_add(rgv_scale(a, x),
                   rgv_add(rgv_scale(e1, s * cos(phi)),
                           rgv_scale(e2, s * sin(phi))));
}

static void fill_angular(rg_rng *g, rg_vec3 *v, rg_vec3 *w)
{
    for (int i = 0; i < N; i++) {
        v[i] = gauss3(g);
        double x;
        do x = 2 * rgrng_uniform(g) - 1; /* rejection from the density */
        while (rgrng_uniform(g) * (1 + G_ANG) > 1 + G_ANG * p2(x));
        rg_vec3 a = rgv_scale(v[i], 1 / sqrt(rgv_norm2(v[i])));
        double size = sqrt(rgv_norm2(gauss3(g)));
        w[i] = rgv_scale(at_angle(a, x, 2 * M_PI * rgrng_uniform(g)), size);
    }
}

static void t_angular(void)
{
    double m[7], se[7];
    rga_hist *h;
    CHECK(rga_hist_create(-1, 1, 20, &h) == RG_OK, "histogram");
    over_configs(fill_angular, h, m, se);
    CHECK_SIGMA(m[4], G_ANG / 5, 4, se[4], 0.01, "<P2>");
    CHECK_SIGMA(m[5], 0, 4, se[5], 0.01, "<P4>");
    CHECK_SIGMA(m[3], 1.0 / 3 + 2 * G_ANG / 15, 4, se[3], 0.01, "<cos^2>");
    CHECK_SIGMA(m[2], 0, 4, se[2], 0.01, "a11 of independent sizes");
    CHECK_SIGMA(m[1], 0, 4, se[1], 0.01, "a02 of Maxwellian sizes");
    /* each bin of 0.1 holds (the integral of the density over it) of the
     * N CONF samples, to its counting error */
    double tot = (double)N * CONF;
    for (int b = 0; b < 20; b++) {
        double lo = -1 + 0.1 * b, hi = lo + 0.1;
        /* integral of (1 + G P2)/2: (x + G (x^3 - x)/2) / 2 */
        double F = ((hi + G_ANG * (hi * hi * hi - hi) / 2) -
                    (lo + G_ANG * (lo * lo * lo - lo) / 2)) / 2;
        double cnt = h->count[b];
        CHECK(fabs(cnt - F * tot) <= 4 * sqrt(F * tot),
              "bin %d: %g counts, expected %g", b, cnt, F * tot);
    }
    CHECK_NEAR(h->total, tot, 0, "every cos Psi counted");
    rga_hist_destroy(h);
}

static void t_settle(void)
{
    /* a step from 1 to 0 at sample 100: windows of 10 settle there */
    static double x[2000];
    for (int k = 0; k < 400; k++) x[k] = k < 100 ? 1.0 : 0.0;
    CHECK(rga_hcs_settle(x, 400, 10, 0, 1e-3, 3) == 100, "step: %zu",
          rga_hcs_settle(x, 400, 10, 0, 1e-3, 3));
    CHECK(rga_hcs_settle(x + 100, 300, 10, 0, 1e-3, 3) == 0, "settled");
    CHECK(rga_hcs_settle(x, 100, 10, 0, 1e-3, 3) == 100, "never settled");
    /* x = A exp(-k / tau) + sigma noise, windows of 20: the window means
     * come within k sqrt(sigma^2/20 + err^2) of 0 near tau ln(A / that) */
    rg_rng g;
    rgrng_seed(&g, 77);
    double tau = 50, A = 1, sig = 0.01;
    for (int k = 0; k < 2000; k++)
        x[k] = A * exp(-k / tau) + sig * rgrng_normal(&g);
    double err = sig / sqrt(1000.0);
    double want = tau * log(A / (4 * sqrt(sig * sig / 20 + err * err))) - 10;
    size_t s = rga_hcs_settle(x, 2000, 20, 0, err, 4);
    CHECK(fabs((double)s - want) <= 40, "exponential: settles at %zu, "
          "expected about %.0f", s, want);
}

static void t_theory(void)
{
    double kap = 0.4;
    for (int ie = 0; ie < 3; ie++) {
        double e = 0.9 - 0.2 * ie;
        for (double b = -0.99; b <= 1.0; b += 0.2173) {
            double r = rga_hcs_theta_over_T(kap, e, b);
            double zT = rga_hcs_cooling_rate(kap, e, b, r);
            /* theta cools at (4/3) (C - B / r) */
            double eta = kap * (1 + b) / (2 * (1 + kap)), q = eta / kap;
            double zth = 4.0 / 3 * (q * (1 - q) - eta * eta / kap / r);
            CHECK(r > 0 && fabs(zT - zth) <= 1e-12 * fabs(zT),
                  "e %g beta %g: r %g, rates %g %g", e, b, r, zT, zth);
            /* the closure integrated from theta/T = 1.001 r*: r - r*
             * decays as exp(-rate s) */
            double A = (1 - e * e) / 4 + eta * (1 - eta), B = eta * eta / kap,
                   C = q * (1 - q), lam = rga_hcs_relax_rate(kap, e, b);
            double T = 1, th = 1.001 * r, ds = 1e-4 / lam;
            for (int k = 0; k < 20000; k++) {
                double dT = 4.0 / 3 * (-A * T + B * th),
                       dth = 4.0 / 3 * (B * T - C * th);
                T += ds * dT, th += ds * dth;
                th /= T, T = 1; /* keep T = 1: the ratio is all */
            }
            double rate = log(0.001 * r / (th - r)) / (20000 * ds);
            CHECK_NEAR(rate, lam, 2e-3 * lam, "relaxation rate");
        }
    }
    CHECK_NEAR(rga_hcs_theta_over_T(kap, 1, 1), 1, 1e-14,
               "elastic perfectly rough: equipartition");
    CHECK(isinf(rga_hcs_theta_over_T(kap, 0.9, -1)),
          "smooth: theta never cools");
    for (double b = -1; b <= 1; b += 0.125)
        CHECK_NEAR(rga_hcs_white_theta_over_T(kap, b),
                   rgc_theta_over_T_theory(kap, b), 1e-14,
                   "white noise = shear (the spins' balance)");
    CHECK_NEAR(rga_hcs_a2_cooling(1), 0, 0, "a2(1)");
    CHECK_NEAR(rga_hcs_a2_cooling(sqrt(0.5)), 0, 1e-15, "a2(1/sqrt2)");
    CHECK_NEAR(rga_hcs_a2_cooling(0.5), 4 / 76.25, 1e-15, "a2(0.5)");
    CHECK_NEAR(rga_hcs_a2_white(0.5), 4 / 156.25, 1e-15, "white a2(0.5)");
}

/* named result key of res, NaN when absent */
static double value_of(const rgco_summary *res, const char *key)
{
    for (int k = 0; k < res->nvalues; k++)
        if (strcmp(res->values[k].key, key) == 0) return res->values[k].value;
    return (double)NAN;
}

static void t_observer(void)
{
    enum { M = 400, K = 20 };
    static rg_vec3 r[M], v[M], w[M];
    double L = 40, want_r = 0, want_a = 0;
    rgco_config cc;
    rgco_config_default(&cc);
    cc.cells = 3;
    cc.corr_every = 0;
    rgco *o, *sh;
    char err[256];
    CHECK(rgco_create(&cc, M, RGT_CUBE(L), 0.0, 0.4, K, &o, err,
                      sizeof err) == RG_OK,
          "%s", err);
    CHECK(rgco_create(&cc, M, RGT_CUBE(L), 1.0, 0.4, K, &sh, err,
                      sizeof err) == RG_OK,
          "%s", err);
    rg_rng g;
    rgrng_seed(&g, 4411);
    for (int k = 0; k < K; k++) {
        /* spins twice as hot as translations in the first half, half as hot
         * in the second */
        double sw = k < K / 2 ? sqrt(2 / 0.1) : sqrt(0.5 / 0.1);
        for (int i = 0; i < M; i++) {
            r[i] = rgv_make(L * (rgrng_uniform(&g) - 0.5),
                            L * (rgrng_uniform(&g) - 0.5),
                            L * (rgrng_uniform(&g) - 0.5));
            v[i] = gauss3(&g);
            w[i] = rgv_scale(gauss3(&g), sw);
        }
        rga_hcs_snap s;
        rga_hcs_snapshot(M, v, w, 0.4, NULL, &s);
        if (k >= K / 2) {
            want_r += s.theta / s.T / (K / 2);
            want_a += s.a20 / (K / 2);
        }
        CHECK(rgco_add(o, r, v, w, 0, k, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgco_add(sh, r, v, w, 0, k, err, sizeof err) == RG_OK, "%s", err);
    }
    rgco_summary res;
    rgco_result(o, &res);
    CHECK_NEAR(value_of(&res, "hcs_theta_over_T"), want_r, 1e-12 * want_r,
               "theta/T over the second half");
    CHECK_NEAR(value_of(&res, "hcs_a20"), want_a, 1e-12,
               "a20 over the second half");
    CHECK(value_of(&res, "hcs_a20_err") > 0, "a20 has an error");
    /* a saved state gives the same results */
    rgw_out cnt = {NULL, 0};
    rgco_state_put(o, &cnt);
    unsigned char *buf = malloc(cnt.pos);
    rgw_out wr = {buf, 0};
    rgco_state_put(o, &wr);
    rgco *o2;
    CHECK(rgco_create(&cc, M, RGT_CUBE(L), 0.0, 0.4, K, &o2, err,
                      sizeof err) == RG_OK,
          "%s", err);
    rgw_in in = {buf, wr.pos, 0, 0};
    CHECK(rgco_state_get(o2, &in, err, sizeof err) == RG_OK, "%s", err);
    rgco_summary res2;
    rgco_result(o2, &res2);
    const char *keys[3] = {"hcs_theta_over_T", "hcs_Lambda_err", "hcs_a11"};
    for (int k = 0; k < 3; k++)
        CHECK(value_of(&res2, keys[k]) == value_of(&res, keys[k]),
              "%s after a saved state: %.17g vs %.17g", keys[k],
              value_of(&res2, keys[k]), value_of(&res, keys[k]));
    rgco_summary res3;
    rgco_result(sh, &res3);
    CHECK(isnan(value_of(&res3, "hcs_theta_over_T")),
          "a sheared gas has no cooling-state values");
    free(buf);
    rgco_destroy(o);
    rgco_destroy(o2);
    rgco_destroy(sh);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"maxwellian", t_maxwellian}, {"uniform", t_uniform},
        {"parallel", t_parallel},     {"angular", t_angular},
        {"settle", t_settle},         {"theory", t_theory},
        {"observer", t_observer}};
    return rgt_main(argc, argv, cases, sizeof cases / sizeof *cases);
}
