/*
 * study.h - the friction study's trends (prefix rgst_): the 2008 paper's
 * observables measured against mu at each (e, beta0) of a friction study
 * directory (paper.h's rgp_cfg with study "friction"), and the words that
 * say how each one changes with mu, computed from the values and their
 * error bars by one rule (rgst_trend_of) - there is no paper to check
 * against, so there are no verdicts, only the measured trends.
 *
 * The rule: over the points used (steady ones with a finite value, in the
 * order of the study's mu list, 0 first and inf last), the net change is
 * the last value minus the first with the error of the two; it counts when
 * it exceeds k sigma (RGST_K). A step between neighbouring points goes
 * against the net direction when it does so by more than RGST_KSTEP sigma
 * of the step. Without error bars only the sign of the change is told, and
 * said to be unjudged.
 */
#ifndef RG_STUDY_H
#define RG_STUDY_H

#include <stddef.h>

#include "paperdata.h"

#define RGST_K 3.0     /* sigmas of a net change */
#define RGST_KSTEP 2.0 /* sigmas of a step between neighbours */

typedef struct {
    int n;             /* points used */
    int first, last;   /* their indices at the two ends (-1: none) */
    double delta;      /* x[last] - x[first] */
    double sigma;      /* its error (NaN: no error bars) */
    double z;          /* |delta| / sigma (NaN: no error bars) */
    int has_err;       /* 1 when every point used has an error bar */
    int dir;           /* +1 rises, -1 falls, 0 no change beyond k sigma
                          (without error bars: the sign of delta) */
    int against;       /* steps against dir by more than kstep sigma */
    int wiggles;       /* dir 0: steps beyond kstep sigma either way */
    int big;           /* the largest step is from point big to big_to */
    int big_to;
} rgst_trend;

/* The trend of x[0..n) with errors err[] (NaN: none), using the points
 * with use[i] != 0 and a finite x. */
void rgst_trend_of(const double *x, const double *err, const int *use,
                   size_t n, double k, double kstep, rgst_trend *t);

/* The trend as words: "rises with μ: A at μ = a to B at μ = b (+D, Z
 * sigma) ...". at[i] is point i's label (a value of mu). */
void rgst_trend_text(const rgst_trend *t, const double *x, const double *err,
                     const char *const *at, char *buf, size_t len);

/* An observable of the study. */
typedef struct {
    const char *id;    /* short name */
    const char *label; /* as in the report */
    const char *key;   /* column of table.tsv (NULL: from corr.tsv) */
    int kind;          /* 0 value, 1 r -> r/(1+r), 2 key / dissipation_rate,
                          3 corr.tsv column col averaged over [lo, hi) */
    int col;
    double lo, hi;
} rgst_obs;

size_t rgst_nobs(void);
const rgst_obs *rgst_obs_at(size_t k);

/* Observable k at every mu of (ie, ib): x, err (NaN: none) and whether
 * the point is steady (1), not (0) or unknown (-1); c->nmu values each. */
void rgst_measure(const rgpd *d, size_t k, int ie, int ib, double *x,
                  double *err, int *steady);

/* Observable k at (ie, ib) as a sentence (the trend over the steady
 * points, the ones left out named); the trend in *t when t is not NULL. */
void rgst_sentence(const rgpd *d, size_t k, int ie, int ib, char *buf,
                   size_t len, rgst_trend *t);

#endif
