/*
 * lsq.h - small weighted linear least squares for the analysis fits
 * (prefix rglsq_): up to 3 basis functions, normal equations accumulated
 * point by point and solved by Gauss-Jordan with partial pivoting.
 */
#ifndef RG_LSQ_H
#define RG_LSQ_H

#include "status.h"

/* Normal equations of a weighted fit in up to 3 basis functions f_a. */
typedef struct {
    double m[3][3]; /* normal matrix sum w f_a f_b */
    double v[3];    /* sum w f_a y */
    int n;          /* points added */
} rglsq;

/* inv = A^-1 for n <= 3: RG_OK, or RG_ERR_FIT when a pivot falls below
 * 1e-13 of the largest diagonal element. */
rg_status rglsq_inverse(int n, double A[3][3], double inv[3][3]);
/* Add point y with basis values f[0..np) and weight w. */
void rglsq_add(rglsq *s, int np, const double *f, double y, double w);
/* The parameters p[0..np) and cov, the inverse normal matrix (the
 * parameter covariance when w = 1/variance); RG_ERR_FIT when singular. */
rg_status rglsq_solve(rglsq *s, int np, double *p, double cov[3][3]);

#endif
