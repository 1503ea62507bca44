/*
 * combine.h - estimates combined over blocks or seeds
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Independent estimates of one quantity combined.
 */
#ifndef RG_COMBINE_H
#define RG_COMBINE_H

#include "rgdecl.h"

RG_BEGIN_DECLS

/* Mean of n independent estimates (blocks or seeds; non-finite entries
 * skipped). */
typedef struct {
    int n;          /* finite values used */
    double mean;    /* plain mean */
    double sd;      /* sample standard deviation (NaN when n < 2) */
    double err;     /* standard error from the scatter, sd / sqrt(n) */
    double wmean;   /* inverse-variance weighted mean (NaN without errors) */
    double werr;    /* its error from the given errors */
    double chi2_dof;/* sum ((x - wmean)/err)^2 / (n - 1): about 1 when the
                       given errors are honest (NaN without errors) */
} rga_combined;

/* err may be NULL; entries with err <= 0 or non-finite are skipped when it is
 * given. */
rga_combined rga_combine(int n, const double *x, const double *err);

RG_END_DECLS

#endif
