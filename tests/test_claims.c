/*
 * test_claims.c - unit tests of the claims of the paper (rgcl_).
 *
 * The verdict rules are pure functions: the cases of the fixture table
 * tests/regress/claims/table.tsv (a value that must agree, one that must
 * disagree, a difference, a tolerance, a trend, a step between neighbours,
 * each also where it must fail) are judged and compared with the verdict
 * written in the fixture. Then the claims table itself: every claim has a
 * measurement and verdict texts, and the first two claims, measured on a
 * small paper directory written here (paper.cfg and table.tsv, no runs),
 * give "agrees" and "disagrees", "confirmed" and "not resolved" as their
 * values and error bars say.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "claims.h"
#include "durable.h"
#include "harness.h"
#include "paper.h"
#include "sbuf.h"
#include "tsv.h"

#define FIXTURE "tests/regress/claims/table.tsv"

/* A comma-separated list of numbers ("nan" allowed) into x; the count. */
static size_t numbers(const char *s, double *x, size_t max)
{
    size_t n = 0;
    if (!s || strcmp(s, "-") == 0) return 0;
    while (*s && n < max) {
        char *end;
        x[n++] = strtod(s, &end);
        if (end == s) return 0;
        s = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return 0;
    }
    return n;
}

static int rule_of(const char *s, rgcl_rule *r)
{
    static const struct {
        const char *name;
        rgcl_rule rule;
    } R[] = {{"AGREE", RGCL_AGREE},     {"DIFFER", RGCL_DIFFER},
             {"WITHIN", RGCL_WITHIN},   {"ATLEAST", RGCL_ATLEAST},
             {"TREND", RGCL_TREND},     {"STEP", RGCL_STEP},
             {"SHOW", RGCL_SHOW}};
    for (size_t k = 0; k < sizeof R / sizeof *R; k++)
        if (s && strcmp(s, R[k].name) == 0) {
            *r = R[k].rule;
            return 0;
        }
    return -1;
}

static void fixture_cases(void)
{
    rgtsv t;
    char err[512];
    rg_status st = rgtsv_read(FIXTURE, 1u << 20, RGTSV_TABS, &t, err, sizeof err);
    CHECK(st == RG_OK, "%s", err);
    if (st != RG_OK) return;
    int kc = rgtsv_col(&t, "case"), kr = rgtsv_col(&t, "rule"),
        kref = rgtsv_col(&t, "ref"), kt = rgtsv_col(&t, "tol"),
        kk = rgtsv_col(&t, "k"), kd = rgtsv_col(&t, "dir"),
        kx = rgtsv_col(&t, "x"), ke = rgtsv_col(&t, "err"),
        kw = rgtsv_col(&t, "where"), kexp = rgtsv_col(&t, "expect");
    CHECK(kc == 0 && kr > 0 && kref > 0 && kt > 0 && kk > 0 && kd > 0 &&
              kx > 0 && ke > 0 && kw > 0 && kexp > 0,
          "fixture columns");
    int seen[7] = {0}, holds = 0, fails = 0;
    for (size_t r = 0; r < t.nrow && kexp > 0; r++) {
        char **row = rgtsv_row(&t, r);
        rgcl_test test;
        const char *name = row[kc] ? row[kc] : "?";
        if (rule_of(row[kr], &test.rule) != 0) {
            CHECK(0, "%s: unknown rule %s", name, row[kr] ? row[kr] : "");
            continue;
        }
        test.ref = rgtsv_num(row[kref]);
        test.tol = rgtsv_num(row[kt]);
        test.k = rgtsv_num(row[kk]);
        test.dir = (int)rgtsv_num(row[kd]);
        double in[3 * 32];
        size_t n = numbers(row[kx], in, 32), ne = 0, nw = 0;
        CHECK(n > 0, "%s: no values", name);
        if (test.rule == RGCL_AGREE) {
            ne = numbers(row[ke], in + 1, 1);
            CHECK(n == 1 && ne == 1, "%s: AGREE takes x and err", name);
            n = 2;
        } else if (test.rule == RGCL_STEP) {
            ne = numbers(row[ke], in + n, 32);
            nw = numbers(row[kw], in + 2 * n, 32);
            CHECK(ne == n && nw == n, "%s: STEP takes n values, errors and "
                                      "positions",
                  name);
        }
        int want = (int)rgtsv_num(row[kexp]);
        int got = rgcl_judge(&test, in, test.rule == RGCL_AGREE ? 2 : n);
        CHECK(got == want, "%s: verdict %d, the fixture says %d", name, got,
              want);
        seen[test.rule] = 1;
        if (want) holds++;
        else fails++;
    }
    CHECK(seen[RGCL_AGREE] && seen[RGCL_DIFFER] && seen[RGCL_TREND] &&
              seen[RGCL_STEP],
          "the fixture has an agreement, a difference, a trend and a step");
    CHECK(holds >= 4 && fails >= 4, "cases that hold %d, that fail %d", holds,
          fails);
    rgtsv_free(&t);
}

/* The pure functions on the numbers the report relies on. */
static void rules_directly(void)
{
    CHECK(rgcl_agrees(0.262, 0.002, 0.26, 0.005, 2), "0.262 +- 0.002 is about 0.26");
    CHECK(!rgcl_agrees(0.275, 0.002, 0.26, 0.005, 2), "0.275 +- 0.002 is not");
    CHECK(isnan(rgcl_zscore(1.0, 0.0, 0.5)), "no error bar, no z-score");
    CHECK(rgcl_differs(-3.5, 3) && !rgcl_differs(2.9, 3), "beyond 3 sigma");
    CHECK(!rgcl_differs(NAN, 3) && !rgcl_consistent(NAN, 3),
          "NaN is neither different nor consistent");
    int with, against;
    double g[] = {0.1, 0.2, NAN, 0.35, 0.3};
    CHECK(!rgcl_trend(g, 5, +1, &with, &against) && with == 2 && against == 1,
          "grows in %d, against %d (want 2, 1)", with, against);
    double x[] = {0.02, 0.05, 0.04}, e[] = {0.001, 0.001, 0.001},
           w[] = {-0.5, 0, 0.5};
    int kmax;
    CHECK(rgcl_step(x, e, w, 3, 0.25, 2, &kmax, &against) && kmax == 1 &&
              against == 0,
          "an extreme at 0, falling after it");
}

/* Every claim of the table can be measured and judged. */
static void table_complete(void)
{
    CHECK(rgcl_count() >= 15, "%zu claims", rgcl_count());
    for (size_t k = 0; k < rgcl_count(); k++) {
        const rgcl_claim *cl = rgcl_at(k);
        CHECK(cl->id && cl->claim && cl->paper && cl->measure, "claim %zu", k);
        CHECK(cl->check[0].quantity != NULL, "%s: no quantity", cl->id);
        CHECK(cl->none || (cl->check[0].yes && cl->check[0].no),
              "%s: no verdict texts", cl->id);
        for (size_t q = 0; q < k; q++)
            CHECK(strcmp(rgcl_at(q)->id, cl->id) != 0, "%s twice", cl->id);
    }
    CHECK(rgcl_at(rgcl_count()) == NULL, "past the end");
}

/* A paper directory of three e and three beta, no runs: table.tsv only. */
static int write_paper(const char *dir, double lam05, double lam1,
                       double lam1_err)
{
    rgp_cfg c;
    char err[256];
    rgp_cfg_init(&c, &RGP_MODES[0], 250, 10, 40, 1);
    c.ne = 3;
    snprintf(c.e[0], 16, "1");
    snprintf(c.e[1], 16, "0.99");
    snprintf(c.e[2], 16, "0.5");
    c.nbeta = 3;
    snprintf(c.beta[0], 16, "-0.999");
    snprintf(c.beta[1], 16, "0");
    snprintf(c.beta[2], 16, "1");
    if (rgp_cfg_write(dir, &c, err, sizeof err) != RG_OK) return -1;
    sbuf b = {NULL, 0, 0, 0};
    sb_puts(&b, "point\tN\tphi\te\tbeta\tkappa\tshear\tLambda_cell\t"
                "Lambda_cell_err\tsteady\n");
    for (int p = 0; p < rgp_npoints(&c); p++) {
        long N;
        const char *e, *be;
        char name[128];
        rgp_point(&c, p, &N, &e, &be);
        rgp_point_name(N, e, be, name, sizeof name);
        double lam = 0.31, er = 0.002;
        if (N == c.N && strcmp(be, "0") == 0 && strcmp(e, "0.5") == 0) lam = lam05;
        if (N == c.N && strcmp(be, "0") == 0 && strcmp(e, "1") == 0) {
            lam = lam1;
            er = lam1_err;
        }
        sb_printf(&b, "%s\t%ld\t0.01\t%s\t%s\t0.4\t1\t%.6f\t%.6f\ttrue\n", name,
                  N, e, be, lam, er);
    }
    char path[512];
    snprintf(path, sizeof path, "%s/table.tsv", dir);
    rg_status st = b.oom ? RG_ERR_NOMEM : rgd_write(path, b.s, b.n, err, sizeof err);
    sb_free(&b);
    return st == RG_OK ? 0 : -1;
}

static void verdict_of(const char *dir, size_t k, char *buf, size_t len)
{
    rgp_cfg c;
    rgpd d;
    char err[512];
    buf[0] = '\0';
    if (rgp_cfg_read(dir, &c, err, sizeof err) != RG_OK ||
        rgpd_open(&d, dir, &c, err, sizeof err) != RG_OK) {
        CHECK(0, "%s", err);
        return;
    }
    rgcl_row row;
    CHECK(rgcl_evaluate(k, &d, &row), "claim %zu has a row", k);
    snprintf(buf, len, "%s", row.verdict);
    rgpd_close(&d);
}

static void claims_on_a_directory(void)
{
    char dir[] = "/tmp/test_claims.XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    char v[1024];
    /* 0.262 +- 0.002 is about 0.26; 1/3 - 0.02 +- 0.002 is 10 sigma below */
    CHECK(write_paper(dir, 0.262, 1.0 / 3 - 0.02, 0.002) == 0, "fixture");
    verdict_of(dir, 0, v, sizeof v);
    CHECK(strncmp(v, "agrees", 6) == 0, "lambda_e05: '%s'", v);
    verdict_of(dir, 1, v, sizeof v);
    CHECK(strncmp(v, "confirmed", 9) == 0, "lambda_e1: '%s'", v);
    /* 0.285 is not; 1/3 - 0.002 +- 0.002 is one sigma */
    CHECK(write_paper(dir, 0.285, 1.0 / 3 - 0.002, 0.002) == 0, "fixture");
    verdict_of(dir, 0, v, sizeof v);
    CHECK(strncmp(v, "disagrees", 9) == 0, "lambda_e05: '%s'", v);
    verdict_of(dir, 1, v, sizeof v);
    CHECK(strncmp(v, "not resolved", 12) == 0, "lambda_e1: '%s'", v);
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
        {"fixture_cases", fixture_cases},
        {"rules_directly", rules_directly},
        {"table_complete", table_complete},
        {"claims_on_a_directory", claims_on_a_directory},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}
