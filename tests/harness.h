/*
 * harness.h - the smallest test harness that can fail.
 *
 * A test is a function void t(void); CHECK records a failure with file, line
 * and a message but lets the test go on; SKIP(...) ends the test as skipped
 * with a reason (a test that could not run is neither a pass nor hidden).
 * rgt_main runs the listed tests (or only those named on the command line)
 * and ends with the line "N passed, N failed, N skipped", returning non-zero
 * when anything failed. rgt_main_long has a second table of long
 * statistical tests, run by `--long` (make check-long) instead of the
 * first; `--all` runs both. Each skipped test prints "skip NAME: why" on
 * stdout, which tests/run.sh checks against tests/allowed-skips under CI.
 */
#ifndef RG_HARNESS_H
#define RG_HARNESS_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *name;
    void (*fn)(void);
} rgt_case;

/* A cubic box {L, L, L}, as the analysis and io layers take a box's sides. */
#define RGT_CUBE(L) ((const double[3]){(L), (L), (L)})

static int rgt_failures_in_case;
static int rgt_skipped_in_case;
static const char *rgt_case_name = "";

#define CHECK(cond, ...)                                                     \
    do {                                                                     \
        if (!(cond)) {                                                       \
            rgt_failures_in_case++;                                          \
            fprintf(stderr, "  FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);\
            fprintf(stderr, __VA_ARGS__);                                    \
            fputc('\n', stderr);                                             \
        }                                                                    \
    } while (0)

/* |a - b| <= tol, printing both values when it fails */
#define CHECK_NEAR(a, b, tol, what)                                          \
    do {                                                                     \
        double rgt_a_ = (a), rgt_b_ = (b), rgt_t_ = (tol);                   \
        CHECK(fabs(rgt_a_ - rgt_b_) <= rgt_t_, "%s: %.17g vs %.17g (tol %g)",\
              (what), rgt_a_, rgt_b_, rgt_t_);                               \
    } while (0)

/* |x - want| <= k err with the error bar itself finite, positive and at
 * most maxerr (a statistical check that a huge error bar cannot pass) */
#define CHECK_SIGMA(x, want, k, err, maxerr, what)                           \
    do {                                                                     \
        double rgt_x_ = (x), rgt_w_ = (want), rgt_k_ = (k), rgt_e_ = (err),  \
               rgt_m_ = (maxerr);                                            \
        CHECK(isfinite(rgt_e_) && rgt_e_ > 0.0 && rgt_e_ <= rgt_m_,          \
              "%s: error bar %.6g not in (0, %.6g]", (what), rgt_e_, rgt_m_);\
        CHECK(fabs(rgt_x_ - rgt_w_) <= rgt_k_ * rgt_e_,                      \
              "%s: %.10g vs %.10g, %+.2f sigma (sigma %.6g, tol %g sigma)",  \
              (what), rgt_x_, rgt_w_, (rgt_x_ - rgt_w_) / rgt_e_, rgt_e_,    \
              rgt_k_);                                                       \
        if (getenv("RGT_SIGMA"))                                             \
            fprintf(stderr, "  %s: %+.2f sigma, sigma %.4g of at most %.4g\n",\
                    (what), (rgt_x_ - rgt_w_) / rgt_e_, rgt_e_, rgt_m_);     \
    } while (0)

/* End the current test (a void function) as skipped, with the reason. */
#define SKIP(...)                                                            \
    do {                                                                     \
        rgt_skipped_in_case = 1;                                             \
        printf("skip %s: ", rgt_case_name);                                  \
        printf(__VA_ARGS__);                                                 \
        putchar('\n');                                                       \
        return;                                                              \
    } while (0)

static inline void rgt_run_case(const rgt_case *c, int *passed, int *failed,
                                int *skipped)
{
    rgt_failures_in_case = 0;
    rgt_skipped_in_case = 0;
    rgt_case_name = c->name;
    fprintf(stderr, "%s ...\n", c->name);
    fflush(stderr);
    c->fn();
    if (rgt_failures_in_case != 0) {
        (*failed)++;
        printf("FAIL %s\n", c->name);
    } else if (rgt_skipped_in_case) {
        (*skipped)++;
    } else {
        (*passed)++;
        printf("ok   %s\n", c->name);
    }
    fflush(stdout);
}

static inline int rgt_main_long(int argc, char **argv, const rgt_case *cases,
                                int ncase, const rgt_case *longc, int nlong)
{
    int passed = 0, failed = 0, skipped = 0, quick = 1, slow = 0, named = 0;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--long") == 0) quick = 0, slow = 1;
        else if (strcmp(argv[a], "--all") == 0) quick = 1, slow = 1;
        else named = 1;
    }
    for (int tab = 0; tab < 2; tab++) {
        const rgt_case *cs = tab == 0 ? cases : longc;
        int n = tab == 0 ? ncase : nlong;
        if (!named && !(tab == 0 ? quick : slow)) continue;
        for (int k = 0; k < n; k++) {
            if (named) {
                int wanted = 0;
                for (int a = 1; a < argc; a++)
                    if (strcmp(argv[a], cs[k].name) == 0) wanted = 1;
                if (!wanted) continue;
            }
            rgt_run_case(&cs[k], &passed, &failed, &skipped);
        }
    }
    printf("%d passed, %d failed, %d skipped\n", passed, failed, skipped);
    return failed != 0;
}

/* splitmix64: the tests' own generator, independent of the library's
 * (so that a test of the library never checks it against itself) */
static inline uint64_t mix_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static inline double mix_uniform(uint64_t *s) /* (0, 1) */
{
    return ((double)(mix_next(s) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static inline double mix_normal(uint64_t *s) /* Box-Muller */
{
    double u1 = mix_uniform(s), u2 = mix_uniform(s);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

static inline int rgt_main(int argc, char **argv, const rgt_case *cases,
                           int ncase)
{
    return rgt_main_long(argc, argv, cases, ncase, NULL, 0);
}

#endif
