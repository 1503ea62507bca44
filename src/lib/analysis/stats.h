/*
 * stats.h - time averages with honest error bars (prefix rgst_).
 *
 * Successive samples of a run are correlated, so the naive standard error is
 * too small. rgst_block_mean uses the blocking method of Flyvbjerg and
 * Petersen (J. Chem. Phys. 91, 461 (1989)): pair neighbouring samples into
 * blocks again and again; the standard error of the block means grows until
 * blocks are longer than the correlation time and then levels off. The
 * estimate reported is the largest over levels that keep at least 8 blocks.
 */
#ifndef RG_STATS_H
#define RG_STATS_H

#include <stddef.h>

#include "status.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    double mean; /* sample mean (NaN when n = 0) */
    double err;  /* standard error of the mean (NaN when it cannot be told) */
    size_t n;    /* samples used */
} rg_estimate;

/* Mean and blocking error of x[0..n-1]; NaN entries are skipped. */
rg_estimate rgst_block_mean(const double *x, size_t n);

/* Ratio of means <a>/<b> with its blocking error, from the linearised series
 * (a_k - R b_k) / <b>. */
rg_estimate rgst_block_ratio(const double *a, const double *b, size_t n);

/* Least-squares slope and intercept of y against x: RG_OK, RG_ERR_DATA
 * with fewer than 2 points, RG_ERR_FIT when every x is the same. */
rg_status rgst_line_fit(const double *x, const double *y, size_t n,
                        double *slope, double *intercept);

RG_END_DECLS

#endif
