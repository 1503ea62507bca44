/*
 * test_steady.c - the verdict "steady" of a sheared dissipative run
 * (rgrun_result, run.h): steady only when T, theta and Lambda all agree
 * between the two halves of the measurement, T and theta within
 * RGRUN_STEADY_TOL_T (5 %), Lambda within RGRUN_STEADY_TOL_LAMBDA (1 %),
 * and otherwise not steady with the reason of the first that drifts (T,
 * then theta, then Lambda).
 *
 * - verdict_table: the rule driven exactly. A small sheared run is taken
 *   to its end, then the T, theta and Lambda of its measured samples are
 *   replaced by series whose halves differ by a chosen fraction (a step
 *   between the halves); the verdict then depends on nothing else. Each
 *   drift alone, each of them just inside and just outside its tolerance
 *   (2 % of the tolerance away: 0.049 and 0.051, 0.0099 and 0.0101), both
 *   signs, several at once (the reason of the first), a theta that stays
 *   exactly 0 (spins never touched: not a drift). The drifts the result
 *   reports are checked against the test's own arithmetic of the series,
 *   and the verdict also as summary.json says it (steady, steady_reason).
 * - theta_slow: a real run whose T and Lambda settle while theta does not.
 *   Nearly smooth spheres (beta -0.98: the spins relax at (4/3) q (1 - q)
 *   per collision per particle, q = (1 + beta) / (2 (1 + kappa)), about
 *   one e-fold in a hundred collisions per particle, while T settles within
 *   a few) started at the estimated steady T with theta = T, some 340 times
 *   the closure's steady theta; after the warm-up T and Lambda are flat and
 *   theta still falls, so the run is not steady, for the theta reason.
 * About 1 s at -O2.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "output.h"
#include "paper.h"
#include "run.h"
#include "sim.h"
#include "vec.h"

/* the reasons begin with the quantity that drifted */
#define WHY_STEADY "T and theta of the second half"
#define WHY_T "T of the second half"
#define WHY_THETA "theta of the second half"
#define WHY_LAMBDA "Lambda of the second half"

static int starts_with(const char *s, const char *prefix)
{
    return s && strncmp(s, prefix, strlen(prefix)) == 0;
}

/* A small sheared dissipative run, finished. */
static rg_run *finished_run(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 100, c.p.phi = 0.05, c.p.e = 0.8, c.p.beta = 0.0, c.p.shear = 1.0;
    c.p.seed = 7;
    c.warmup = 2, c.collisions = 24, c.sample_every = 1;
    char err[256] = "";
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return NULL;
    rg_status st;
    while ((st = rgrun_advance(r, 1u << 16)) == RG_OK) {
    }
    CHECK(st == RG_END, "the run stopped: %s", rgrun_error(r));
    if (st != RG_END) {
        rgrun_destroy(r);
        return NULL;
    }
    return r;
}

/* The value of the second half that makes (mean of the second half - mean
 * of the first) / mean of all equal D, the first h of m values being a. */
static double second_half(double a, double D, size_t m, size_t h)
{
    double fh = (double)h / (double)m, fs = (double)(m - h) / (double)m;
    return a * (1.0 + D * fh) / (1.0 - D * fs);
}

/* The drift of a series as the rule defines it, computed here. */
static double drift_of(const double *x, size_t m)
{
    size_t h = m / 2;
    double s0 = 0, s1 = 0;
    for (size_t k = 0; k < h; k++) s0 += x[k];
    for (size_t k = h; k < m; k++) s1 += x[k];
    return (s1 / (double)(m - h) - s0 / (double)h) / ((s0 + s1) / (double)m);
}

/* Replace T, theta and Lambda of the measured samples by steps of the
 * given drifts (theta0: theta of the first half; 0 keeps theta 0). The
 * samples array is the run's own heap memory, reached through the
 * accessor that hands it out for reading; rgrun_result reads nothing
 * else for the verdict. Returns the number of measured samples. */
static size_t set_series(rg_run *r, double dT, double theta0, double dth,
                         double dL, double want[3])
{
    size_t n;
    rg_sample *s = (rg_sample *)(uintptr_t)rgrun_samples(r, &n);
    size_t m = 0;
    for (size_t k = 0; k < n; k++) m += s[k].measuring != 0;
    size_t h = m / 2, q = 0;
    double *x[3];
    for (int a = 0; a < 3; a++) x[a] = malloc((m ? m : 1) * sizeof *x[a]);
    const double base[3] = {2.0, theta0, 0.32}, D[3] = {dT, dth, dL};
    for (size_t k = 0; k < n; k++) {
        if (!s[k].measuring) continue;
        double val[3];
        for (int a = 0; a < 3; a++)
            val[a] = q < h ? base[a] : second_half(base[a], D[a], m, h);
        s[k].o.T = val[0];
        s[k].o.theta = val[1];
        s[k].o.Lambda = val[2];
        for (int a = 0; a < 3; a++) x[a][q] = val[a];
        q++;
    }
    for (int a = 0; a < 3; a++) {
        want[a] = drift_of(x[a], m);
        free(x[a]);
    }
    return m;
}

/* The value of a key of a flat JSON file ("key": value), as text. */
static int json_text(const char *path, const char *key, char *out, size_t len)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    static char buf[1 << 16];
    size_t nb = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[nb] = '\0';
    char pat[80];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(buf, pat);
    if (!p) return -1;
    p += strlen(pat);
    size_t k = 0;
    if (*p == '"') {
        p++;
        while (*p && *p != '"' && k + 1 < len) out[k++] = *p++;
    } else {
        while (*p && *p != ',' && *p != '\n' && k + 1 < len) out[k++] = *p++;
    }
    out[k] = '\0';
    return 0;
}

typedef struct {
    double dT, theta0, dth, dL;
    int steady;
    const char *why;
} verdict_case;

static void t_verdict_table(void)
{
    const double tT = RGRUN_STEADY_TOL_T, tL = RGRUN_STEADY_TOL_LAMBDA;
    CHECK(tT == 0.05 && tL == 0.01, "tolerances %g, %g: the table below is "
          "written for 0.05 and 0.01", tT, tL);
    const verdict_case vc[] = {
        {0, 0.3, 0, 0, 1, WHY_STEADY},
        /* each alone, clearly */
        {0.2, 0.3, 0, 0, 0, WHY_T},
        {0, 0.3, 0.2, 0, 0, WHY_THETA},
        {0, 0.3, 0, 0.05, 0, WHY_LAMBDA},
        /* at the thresholds, both signs */
        {0.049, 0.3, 0, 0, 1, WHY_STEADY},
        {-0.049, 0.3, 0, 0, 1, WHY_STEADY},
        {0.051, 0.3, 0, 0, 0, WHY_T},
        {-0.051, 0.3, 0, 0, 0, WHY_T},
        {0, 0.3, 0.049, 0, 1, WHY_STEADY},
        {0, 0.3, -0.049, 0, 1, WHY_STEADY},
        {0, 0.3, 0.051, 0, 0, WHY_THETA},
        {0, 0.3, -0.051, 0, 0, WHY_THETA},
        {0, 0.3, 0, 0.0099, 1, WHY_STEADY},
        {0, 0.3, 0, -0.0099, 1, WHY_STEADY},
        {0, 0.3, 0, 0.0101, 0, WHY_LAMBDA},
        {0, 0.3, 0, -0.0101, 0, WHY_LAMBDA},
        /* theta's tolerance is 5 %, not Lambda's 1 % */
        {0, 0.3, 0.03, 0.0, 1, WHY_STEADY},
        /* all three just inside */
        {0.049, 0.3, -0.049, 0.0099, 1, WHY_STEADY},
        /* several: the first one's reason */
        {0.06, 0.3, 0.06, 0.02, 0, WHY_T},
        {0.0, 0.3, 0.06, 0.02, 0, WHY_THETA},
        {0.06, 0.3, 0.0, 0.02, 0, WHY_T},
        /* theta exactly 0 throughout: spins never touched, not a drift */
        {0, 0.0, 0, 0, 1, WHY_STEADY},
        {0.06, 0.0, 0, 0, 0, WHY_T},
        {0, 0.0, 0, 0.02, 0, WHY_LAMBDA},
    };
    rg_run *r = finished_run();
    if (!r) return;
    char dir[] = "/tmp/rgt_steady_XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    char sum[64];
    snprintf(sum, sizeof sum, "%s/summary.json", dir);
    int nc = (int)(sizeof vc / sizeof vc[0]);
    for (int k = 0; k < nc; k++) {
        const verdict_case *c = &vc[k];
        double want[3];
        size_t m = set_series(r, c->dT, c->theta0, c->dth, c->dL, want);
        CHECK(m >= 20, "%zu measured samples", m);
        rg_result res;
        CHECK(rgrun_result(r, &res) == RG_OK, "rgrun_result");
        /* the series reached the rule: the drifts as computed here (and
         * as asked, to round-off) */
        CHECK_NEAR(res.T_drift, want[0], 1e-12, "T_drift");
        CHECK_NEAR(res.T_drift, c->dT, 1e-12, "T_drift as asked");
        if (c->theta0 != 0.0) {
            CHECK_NEAR(res.theta_drift, want[1], 1e-12, "theta_drift");
            CHECK_NEAR(res.theta_drift, c->dth, 1e-12, "theta_drift as asked");
        } else {
            CHECK(res.theta.mean == 0.0, "theta %g", res.theta.mean);
        }
        CHECK_NEAR(res.Lambda_drift, want[2], 1e-12, "Lambda_drift");
        CHECK_NEAR(res.Lambda_drift, c->dL, 1e-12, "Lambda_drift as asked");
        CHECK(res.steady == c->steady && starts_with(res.reason, c->why),
              "case %d (drifts T %g, theta %g of %g, Lambda %g): steady %d "
              "(\"%s\"), want %d (\"%s...\")",
              k, c->dT, c->dth, c->theta0, c->dL, res.steady,
              res.reason ? res.reason : "", c->steady, c->why);
        CHECK(strcmp(res.state, c->steady ? "sheared steady state"
                                          : "sheared, not yet steady") == 0,
              "case %d: state \"%s\"", k, res.state);
        /* what summary.json says */
        rg_timing tm = {0, 0};
        char err[256] = "", txt[600] = "";
        CHECK(rgout_summary(dir, r, &res, &tm, err, sizeof err) == RG_OK, "%s",
              err);
        CHECK(json_text(sum, "steady", txt, sizeof txt) == 0 &&
                  strcmp(txt, c->steady ? "true" : "false") == 0,
              "case %d: summary.json steady %s", k, txt);
        CHECK(json_text(sum, "steady_reason", txt, sizeof txt) == 0 &&
                  starts_with(txt, c->why),
              "case %d: summary.json steady_reason \"%s\"", k, txt);
    }
    remove(sum);
    rmdir(dir);
    rgrun_destroy(r);
}

/* A real sheared run, T and Lambda settled, theta still falling (the
 * premise checked too: T and Lambda well inside their tolerances). */
static void t_theta_slow(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 8000, c.p.phi = 0.02, c.p.e = 0.7, c.p.beta = -0.98;
    c.p.shear = 1.0, c.p.seed = 11;
    /* T0 the estimate of the steady T (so that T settles within the
     * warm-up); theta starts at T0 too, some 340 times its steady value */
    c.p.T0 = rgp_steady_T(c.p.phi, c.p.kappa, c.p.shear, c.p.e, c.p.beta);
    c.warmup = 15, c.collisions = 80, c.sample_every = 1;
    char err[256] = "";
    rg_run *run = NULL;
    CHECK(rgrun_create(&c, &run, err, sizeof err) == RG_OK, "%s", err);
    if (!run) return;
    rg_status st;
    while ((st = rgrun_advance(run, 1u << 16)) == RG_OK) {
    }
    CHECK(st == RG_END, "the run stopped: %s", rgrun_error(run));
    rg_result res;
    CHECK(rgrun_result(run, &res) == RG_OK, "rgrun_result");
    fprintf(stderr,
            "  drifts: T %+.4f, theta %+.4f, Lambda %+.4f; T %.4g, theta "
            "%.4g (theta/T %.4f, closure %.4f); steady %d: %s\n",
            res.T_drift, res.theta_drift, res.Lambda_drift, res.T.mean,
            res.theta.mean, res.theta_over_T.mean,
            rgc_theta_over_T_theory(c.p.kappa, c.p.beta), res.steady,
            res.reason);
    /* the premise: T and Lambda flat well within their tolerances, theta
     * far outside */
    CHECK(fabs(res.T_drift) < 0.7 * RGRUN_STEADY_TOL_T, "T drifts %g",
          res.T_drift);
    CHECK(fabs(res.Lambda_drift) < 0.7 * RGRUN_STEADY_TOL_LAMBDA,
          "Lambda drifts %g", res.Lambda_drift);
    CHECK(res.theta_drift < -3 * RGRUN_STEADY_TOL_T, "theta drifts %g",
          res.theta_drift);
    CHECK(res.steady == 0 && starts_with(res.reason, WHY_THETA),
          "steady %d: %s", res.steady, res.reason);
    rgrun_destroy(run);
}

static const rgt_case cases[] = {
    {"verdict_table", t_verdict_table},
    {"theta_slow", t_theta_slow},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
