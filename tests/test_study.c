/*
 * test_study.c - unit tests of the friction study's trends (rgst_) and of
 * its grid (rgp_ with study "friction").
 *
 * The trend rule is a pure function of values and error bars: sequences
 * that clearly rise, fall, stay within their errors, rise with a dip
 * against the trend, have no error bars, or lose points that were not
 * steady give the words they must. Then on a small study directory written
 * here (paper.cfg and a table.tsv of made-up values, no runs): a quantity
 * made to rise with mu is reported as rising, one made to fall as falling,
 * one flat within its errors as unchanged, and a point marked not steady is
 * left out and named.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "durable.h"
#include "harness.h"
#include "paper.h"
#include "paperdata.h"
#include "sbuf.h"
#include "study.h"

static const char *const AT[6] = {"0", "0.05", "0.1", "0.2", "0.5", "∞"};

/* The words of the trend of x +- err (use: all, or the mask given). */
static void words(const double *x, const double *err, const int *use,
                  char *buf, size_t len, rgst_trend *t)
{
    static const int all[6] = {1, 1, 1, 1, 1, 1};
    rgst_trend_of(x, err, use ? use : all, 6, RGST_K, RGST_KSTEP, t);
    rgst_trend_text(t, x, err, AT, buf, len);
}

static void trend_rule(void)
{
    char w[1024];
    rgst_trend t;
    const double e[6] = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01};
    const double up[6] = {0.1, 0.15, 0.2, 0.25, 0.3, 0.35};
    words(up, e, NULL, w, sizeof w, &t);
    CHECK(t.dir == 1 && t.against == 0 && t.has_err, "rising: dir %d", t.dir);
    CHECK(strncmp(w, "rises with μ", strlen("rises with μ")) == 0, "'%s'", w);
    CHECK(strstr(w, "at μ = 0 to") && strstr(w, "at μ = ∞"), "ends: '%s'", w);

    const double down[6] = {0.4, 0.3, 0.3, 0.2, 0.1, 0.05};
    words(down, e, NULL, w, sizeof w, &t);
    CHECK(t.dir == -1 && t.against == 0, "falling: dir %d", t.dir);
    CHECK(strncmp(w, "falls with μ", strlen("falls with μ")) == 0, "'%s'", w);
    /* the largest step is named */
    CHECK(strstr(w, "most between μ = 0 and 0.05") != NULL, "'%s'", w);

    /* within 3 sigma of the ends: no change (2.1 sigma here) */
    const double flat[6] = {0.30, 0.31, 0.29, 0.30, 0.305, 0.33};
    const double e2[6] = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01};
    words(flat, e2, NULL, w, sizeof w, &t);
    CHECK(t.dir == 0, "flat: dir %d (z %g)", t.dir, t.z);
    CHECK(strncmp(w, "no change beyond the error bars", 31) == 0, "'%s'", w);

    /* a dip of 10 sigma against a rise */
    const double dip[6] = {0.1, 0.2, 0.3, 0.15, 0.35, 0.4};
    words(dip, e, NULL, w, sizeof w, &t);
    CHECK(t.dir == 1 && t.against == 1, "dip: dir %d against %d", t.dir,
          t.against);
    CHECK(strstr(w, "not monotonically (1 step down") != NULL, "'%s'", w);

    /* a step of 1 sigma against the rise does not count */
    const double small[6] = {0.1, 0.2, 0.3, 0.29, 0.35, 0.4};
    words(small, e, NULL, w, sizeof w, &t);
    CHECK(t.dir == 1 && t.against == 0, "small dip: against %d", t.against);

    /* no error bars: only the sign, said to be unjudged */
    const double none[6] = {NAN, NAN, NAN, NAN, NAN, NAN};
    words(up, none, NULL, w, sizeof w, &t);
    CHECK(!t.has_err && t.dir == 1, "no errors: has_err %d", t.has_err);
    CHECK(strncmp(w, "higher at μ = ∞ than at μ = 0", strlen("higher at μ = ∞ than at μ = 0")) == 0 &&
              strstr(w, "not judged"),
          "'%s'", w);

    /* the points left out (not steady) move the ends */
    const int use[6] = {0, 1, 1, 1, 1, 0};
    words(up, e, use, w, sizeof w, &t);
    CHECK(t.first == 1 && t.last == 4 && t.n == 4, "ends %d %d", t.first,
          t.last);
    CHECK(strstr(w, "at μ = 0.05 to") && strstr(w, "at μ = 0.5 ("), "'%s'", w);

    /* a NaN value is skipped; one point is too few */
    const double one[6] = {NAN, NAN, 0.3, NAN, NAN, NAN};
    words(one, e, NULL, w, sizeof w, &t);
    CHECK(t.n == 1 && strncmp(w, "too few points", 14) == 0, "'%s'", w);
}

static void study_grid(void)
{
    rgp_cfg c;
    rgp_cfg_init_friction(&c, &RGP_STUDY_MODES[0], RGP_STUDY_N, NAN, NAN, 1);
    CHECK(rgp_is_friction(&c) && strcmp(c.mode, "quick") == 0, "mode %s",
          c.mode);
    CHECK(rgp_npoints(&c) == 36, "36 points: %d", rgp_npoints(&c));
    char name[128];
    rgp_point_dir(&c, 0, name, sizeof name);
    CHECK(strcmp(name, "N8000_e0.9_beta0.4_mu0") == 0, "first: %s", name);
    rgp_point_dir(&c, 35, name, sizeof name);
    CHECK(strcmp(name, "N8000_e0.5_beta1_muinf") == 0, "last: %s", name);
    rgp_point_dir(&c, 7, name, sizeof name);
    CHECK(strcmp(name, "N8000_e0.9_beta1_mu0.05") == 0, "8th: %s", name);
    size_t nf;
    const rgp_figure *f = rgp_figures(&c, &nf);
    CHECK(nf == 4 && strcmp(f[0].name, "fric1") == 0, "figures %zu", nf);
    /* the 2008 paper: no mu, its own figures */
    rgp_cfg p;
    rgp_cfg_init(&p, &RGP_MODES[0], RGP_N, NAN, NAN, 1);
    CHECK(!rgp_is_friction(&p) && rgp_point_mu(&p, 0) == NULL, "paper");
    rgp_figures(&p, &nf);
    CHECK(nf == RGP_NFIG, "paper figures %zu", nf);
    CHECK(!rgp_cfg_same(&c, &p), "study and paper differ");
}

/* A study directory of N 250: paper.cfg and a made-up table.tsv in which
 * theta/T rises with mu, Lambda falls and T stays within its errors; the
 * point (e 0.7, beta0 1, mu inf) is not steady. */
static int write_study(const char *dir)
{
    rgp_cfg c;
    char err[256];
    rgp_cfg_init_friction(&c, &RGP_STUDY_MODES[0], 250, 10, 40, 1);
    if (rgp_cfg_write(dir, &c, err, sizeof err) != RG_OK) return -1;
    sbuf b = {NULL, 0, 0, 0};
    sb_puts(&b, "point\tN\te\tbeta\tmu\tsteady\tLambda_cell\tLambda_cell_err\t"
                "theta_over_T_cell\ttheta_over_T_cell_err\tT\tT_err\n");
    for (int p = 0; p < rgp_npoints(&c); p++) {
        long N;
        const char *e, *be, *mu = rgp_point_mu(&c, p);
        char name[128];
        rgp_point(&c, p, &N, &e, &be);
        rgp_point_dir(&c, p, name, sizeof name);
        int im = p % c.nmu;
        int steady = !(strcmp(e, "0.7") == 0 && strcmp(be, "1") == 0 &&
                       strcmp(mu, "inf") == 0);
        sb_printf(&b, "%s\t%ld\t%s\t%s\t%s\t%s\t%.4f\t0.002\t%.4f\t0.003\t%.3f\t1\n",
                  name, N, e, be, mu, steady ? "true" : "false",
                  0.33 - 0.01 * im, 0.01 + 0.08 * im, 100 + 0.3 * (im % 2));
    }
    char path[512];
    snprintf(path, sizeof path, "%s/table.tsv", dir);
    rg_status st = b.oom ? RG_ERR_NOMEM : rgd_write(path, b.s, b.n, err, sizeof err);
    sb_free(&b);
    return st == RG_OK ? 0 : -1;
}

static void trends_on_a_directory(void)
{
    char dir[] = "/tmp/test_study.XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    CHECK(write_study(dir) == 0, "fixture");
    rgp_cfg c;
    rgpd d;
    char err[512], w[1024];
    CHECK(rgp_cfg_read(dir, &c, err, sizeof err) == RG_OK, "%s", err);
    CHECK(rgp_is_friction(&c) && c.nmu == 6 && strcmp(c.mu[5], "inf") == 0,
          "paper.cfg read back: study '%s', %d mu", c.study, c.nmu);
    if (rgpd_open(&d, dir, &c, err, sizeof err) != RG_OK) {
        CHECK(0, "%s", err);
        return;
    }
    size_t klam = 0, ktheta = 1, kT = 4;
    CHECK(strcmp(rgst_obs_at(ktheta)->id, "theta") == 0 &&
              strcmp(rgst_obs_at(klam)->id, "lambda") == 0 &&
              strcmp(rgst_obs_at(kT)->id, "T") == 0,
          "observables in order");
    rgst_trend t;
    for (int ie = 0; ie < c.ne; ie++)
        for (int ib = 0; ib < c.nbeta; ib++) {
            rgst_sentence(&d, ktheta, ie, ib, w, sizeof w, &t);
            CHECK(t.dir == 1 && strncmp(w, "rises with μ", strlen("rises with μ")) == 0,
                  "theta e %s beta0 %s: '%s'", c.e[ie], c.beta[ib], w);
            rgst_sentence(&d, klam, ie, ib, w, sizeof w, &t);
            CHECK(t.dir == -1 && strncmp(w, "falls with μ", strlen("falls with μ")) == 0,
                  "Lambda e %s beta0 %s: '%s'", c.e[ie], c.beta[ib], w);
            rgst_sentence(&d, kT, ie, ib, w, sizeof w, &t);
            CHECK(t.dir == 0 && strncmp(w, "no change", 9) == 0,
                  "T e %s beta0 %s: '%s'", c.e[ie], c.beta[ib], w);
        }
    /* e 0.7 (index 1), beta0 1 (index 1): mu inf is left out */
    rgst_sentence(&d, ktheta, 1, 1, w, sizeof w, &t);
    CHECK(t.last == 4 && strstr(w, "left out, not steady: μ = ∞") != NULL,
          "not steady left out: '%s'", w);
    rgpd_close(&d);
    char path[600];
    snprintf(path, sizeof path, "%s/paper.cfg", dir);
    unlink(path);
    snprintf(path, sizeof path, "%s/table.tsv", dir);
    unlink(path);
    rmdir(dir);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"trend_rule", trend_rule},
        {"study_grid", study_grid},
        {"trends_on_a_directory", trends_on_a_directory},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}
