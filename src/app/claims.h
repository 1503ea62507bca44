/*
 * claims.h - the claims of Gayen & Alam (2008) set beside our measurements
 * (prefix rgcl_): one data table (claims.c, RGCL_TABLE) holds each claim's
 * words, the paper's value, which of our quantities it is compared with and
 * at which point, and its verdict rule with the rule's numbers; the verdict
 * rules are pure functions of numbers and error bars (below), so that they
 * are tested on their own (tests/test_claims.c).
 *
 * Nothing is tuned toward the paper's values: every verdict follows from
 * the measured numbers, their error bars and the rule in the table.
 */
#ifndef RG_CLAIMS_H
#define RG_CLAIMS_H

#include <stddef.h>

#include "abfit.h"
#include "tailfit.h"
#include "paperdata.h"

/* ---------------------------------------------------------------------- */
/* verdict rules                                                           */

typedef enum {
    RGCL_AGREE,   /* "about X": |x - X| <= tol + k sigma */
    RGCL_DIFFER,  /* "differs from X": |x - X| > k sigma */
    RGCL_WITHIN,  /* "the same", no error bars: |x - X| <= tol */
    RGCL_ATLEAST, /* "about X or more": x >= tol */
    RGCL_TREND,   /* "grows" (dir +1) / "falls" (dir -1): every step
                     between neighbouring finite values goes that way */
    RGCL_STEP,    /* "strongest near 0, monotonic on each side": the
                     extreme of x lies at |where| <= tol, and no step
                     between neighbours goes against by more than k sigma
                     of the step */
    RGCL_SHOW     /* values only, no verdict */
} rgcl_rule;

typedef struct {
    rgcl_rule rule;
    double ref; /* the paper's value X (AGREE, DIFFER, WITHIN) */
    double tol; /* absolute tolerance (AGREE, WITHIN, ATLEAST, STEP) */
    double k;   /* sigmas (AGREE, DIFFER, STEP) */
    int dir;    /* TREND: +1 rising, -1 falling */
} rgcl_test;

/* Number of sigmas between x and ref (NaN without an error bar). */
double rgcl_zscore(double x, double err, double ref);

/* AGREE: 1 when |x - ref| <= tol + k err (0 for NaN). */
int rgcl_agrees(double x, double err, double ref, double tol, double k);

/* DIFFER on a z-score: 1 when |z| > k (0 for NaN). */
int rgcl_differs(double z, double k);

/* AGREE on a z-score: 1 when |z| <= k (0 for NaN). */
int rgcl_consistent(double z, double k);

/* WITHIN: 1 when |d| <= tol. ATLEAST: 1 when x >= tol. */
int rgcl_within(double d, double tol);

/* TREND over x[0..n) (NaN skipped): the steps that go dir's way and those
 * that do not (a tie goes against); 1 when none goes against. */
int rgcl_trend(const double *x, size_t n, int dir, int *with, int *against);

/* STEP over x[0..n) with errors err[] at positions where[]: *kmax the index
 * of the largest finite x (-1: none), *against the steps that go the wrong
 * way on their side of it by more than k hypot(err[i], err[i+1]); 1 when
 * there are none and |where[kmax]| <= tol. */
int rgcl_step(const double *x, const double *err, const double *where,
              size_t n, double tol, double k, int *kmax, int *against);

/* A claim's rule applied to the numbers in[] (AGREE: x, err; DIFFER: z;
 * WITHIN: d; ATLEAST: x; TREND: the sequence; STEP: the sequence, then its
 * errors, then its positions, n each): 1 holds, 0 not. */
int rgcl_judge(const rgcl_test *t, const double *in, size_t n);

/* ---------------------------------------------------------------------- */
/* the table                                                               */

/* One comparison of a claim: our quantity at a point against a rule. */
typedef struct {
    const char *quantity; /* a column of table.tsv, or file:what */
    const char *e, *beta; /* the point (NULL: every value of the grid) */
    int col;              /* data files: the column of corr.tsv */
    double lo, hi;        /* data files: the range of r/d, phi or x used;
                             theta/(theta+T): lo the least theory value in
                             the mean relative difference */
    rgcl_test test;
    const char *yes, *no; /* verdict text (a printf format of the claim's
                             numbers) when the rule holds / fails */
} rgcl_check;

typedef struct rgcl_claim rgcl_claim;

/* A claim as one row of the report's table. */
typedef struct {
    char claim[256], paper[128], ours[2048], verdict[1024];
} rgcl_row;

struct rgcl_claim {
    const char *id;       /* a short name */
    const char *claim;    /* the claim in the paper's words */
    const char *paper;    /* the paper's value as shown */
    rgcl_check check[3];  /* quantity NULL ends the list */
    const char *none;     /* the verdict when nothing could be measured */
    /* how our side is measured: fills row from d by the claim's checks;
     * 0, or -1 when the claim has no row (a value missing from the grid) */
    int (*measure)(const rgcl_claim *cl, const rgpd *d, rgcl_row *row);
};

/* The claims, in the order of the report. */
size_t rgcl_count(void);
const rgcl_claim *rgcl_at(size_t k);

/* Row of claim k for the paper directory d: 1 and *row, or 0 when the
 * claim does not apply to d's grid. */
int rgcl_evaluate(size_t k, const rgpd *d, rgcl_row *row);

/* The rules of the verdicts as a paragraph of the report. */
void rgcl_rules_text(const rgp_cfg *c, char *buf, size_t len);

/* x +- err with two significant digits of the error ("n/a" for NaN). */
const char *rgcl_pm(char *buf, size_t len, double x, double err);

/* theta/(theta+T) from theta/T and its error. */
double rgcl_frac(double r);
double rgcl_frac_err(double r, double er);

/* ---- Fig. 4: the tail-fit windows ----
 * The windows every run's tailfit.tsv holds: lower edges x_min and the
 * upper cuts (the last bin before one with fewer than cut counts). The
 * default window, that of summary.json and Fig. 4, is x_min 2, cut 20. */
#define RGCL_NWIN_XMIN 5
#define RGCL_NWIN_CUT 2
extern const double RGCL_WIN_XMIN[RGCL_NWIN_XMIN];
extern const double RGCL_WIN_CUT[RGCL_NWIN_CUT];

/* One window's merged fit at point p (a directory under OUT/runs) from
 * its tailfit.tsv: what "C" or "Omega", comp "x", "y", "z" or "pooled".
 * 0 with alpha, its block error and the range's upper edge x_hi (any may
 * be NULL), or -1 when the file or the row is missing (all NaN). */
int rgcl_tail_window(const rgpd *d, const char *p, const char *what,
                     const char *comp, double x_min, double cut,
                     double *alpha, double *err, double *x_hi);

/* alpha = 2 - A (1 - e^2)^B across the e of d's grid at beta index ib (at
 * N) for one window (rga_ab_fit, weighted by the block errors); the
 * points used must be steady. RG_OK, or the status of rga_ab_fit. */
rg_status rgcl_window_abfit(const rgpd *d, int ib, const char *what,
                            const char *comp, double x_min, double cut,
                            rga_abfit *f);

/* How the pooled alpha drifts with x_min at one point and cut: the
 * weighted least-squares slope d alpha / d x_min over the windows that
 * exist, with its error from the block errors (windows share data, so the
 * error is a lower bound of the real one). NaN with fewer than 3. */
void rgcl_tail_drift(const rgpd *d, const char *p, const char *what,
                     double cut, double *slope, double *err);

/* The local exponent d ln(-ln P) / d ln x (rga_tail_local, coarse bins of
 * the given width, down to min_count counts) of the pooled block of a
 * run's VDF file ("vdf_C.tsv" or "vdf_Omega.tsv"), P as the file has it:
 * normalised to P(0) = 1 by the fit of its core, the normalisation of the
 * tail fits. Points in pt (up to max); their number, or -1. */
int rgcl_local_exponent(const rgpd *d, const char *p, const char *file,
                        double width, double min_count, rga_tail_local_pt *pt,
                        int max);

#endif
