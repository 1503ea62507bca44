/*
 * abfit.h - the fit of alpha(e) across runs
 * (prefix rga_; analysis.h includes every estimator).
 *
 * The paper's fit of the tail exponent across e.
 */
#ifndef RG_ABFIT_H
#define RG_ABFIT_H

#include "status.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

/* alpha(e) = 2 - A (1 - e^2)^B, the paper's fit across e at fixed beta:
 * least squares of ln(2 - alpha) = ln A + B ln(1 - e^2), weighted by
 * ((2 - alpha) / alpha_err)^2 when alpha_err is given (else unweighted,
 * errors from the scatter). Points with e >= 1 (1 - e^2 = 0), alpha >= 2,
 * or non-finite values are left out. */
typedef struct {
    double A, A_err;   /* amplitude and its error (A_err = A err(ln A)) */
    double B, B_err;   /* exponent and its error */
    double cov_lnA_B;  /* covariance of ln A and B */
    double chi2;       /* weighted residual sum of squares (unweighted: the
                          plain residual sum of squares) */
    int dof;           /* nused - 2 */
    int nused;         /* points used */
} rga_abfit;

/* RG_ERR_DATA with fewer than 2 usable points (3 without errors). */
rg_status rga_ab_fit(int n, const double *e, const double *alpha,
                      const double *alpha_err, rga_abfit *out);

RG_END_DECLS

#endif
