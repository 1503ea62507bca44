/*
 * tailfit.h - stretched-exponential tail fits
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Tail fits P(x) = exp(c - gamma |x|^alpha) on the high-velocity tail of a
 * scaled VDF (x in units of sigma, P(0) = 1 normalisation).
 * Convention: by default c = 0, i.e. P = exp(-gamma |x|^alpha) exactly as
 * written in the paper with the vertical axis scaled so that P(0) = 1: a
 * Gaussian gives alpha = 2, gamma = 1/2, a pure stretched exponential gives
 * gamma = (Gamma(3/alpha) / Gamma(1/alpha))^(alpha/2); in raw units the
 * pre-factor is gamma / sigma^alpha. free_prefactor = 1 fits c too (several
 * times less precise in alpha, but blind to the core of the distribution,
 * which the c = 0 convention ties to the tail).
 * Data: both tails folded, |x| (bin k with its mirror image about 0, so the
 * bins must be symmetric, as all of this module's are). Range: folded bins
 * whose centre is >= x_min (default 2 sigma), outward up to and excluding
 * the first bin with fewer than min_count (default 20) counts (or beyond
 * x_max if x_max > 0). The range is thus set by the data alone, and the
 * sparse far tail, where ln P is noisiest, is never used.
 * Fit: maximum Poisson likelihood on the counts, the model integrated over
 * each bin (4-point Gauss-Legendre) so bin width causes no bias; started
 * from the weighted least-squares line ln(-ln P) = ln gamma + alpha ln|x|;
 * errors from the inverse Fisher information (exact for independent
 * samples; the P(0) normalisation error, far smaller, is neglected). For
 * correlated samples (successive configurations) fit independent blocks or
 * seeds and combine them with rga_combine; deviance/dof near 1 says the
 * form fits.
 */
#ifndef RG_TAILFIT_H
#define RG_TAILFIT_H

#include "status.h"
#include "vdf.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    double x_min;       /* lower end of the range, in sigma (default 2) */
    double x_max;       /* upper cap in sigma, 0: none (default) */
    double min_count;   /* first folded bin below this ends the range (20) */
    int free_prefactor; /* 0: c = 0 (default); 1: c fitted */
} rga_tail_opts;

typedef struct {
    double alpha, alpha_err; /* exponent and its standard error */
    double gamma, gamma_err; /* pre-factor of |x|^alpha, x in units of sigma */
    double c, c_err;         /* ln prefactor (0 and 0 when not fitted) */
    double corr;             /* correlation coefficient of alpha and ln gamma */
    double x_lo, x_hi;       /* fit range used, in sigma (bin edges) */
    int nbin;                /* folded bins used */
    double counts;           /* samples in the range */
    double deviance;         /* Poisson deviance at the optimum */
    int dof;                 /* nbin - fitted parameters */
    int iterations;          /* Fisher-scoring iterations */
} rga_tail;

void rga_tail_defaults(rga_tail_opts *o);
/* Fit the bins of rga_vdf_result / rga_vdf3_result; opt NULL: defaults.
 * RG_ERR_PARAM when the bins are not symmetric about 0, RG_ERR_DATA when
 * the range holds fewer than (parameters + 2) bins, RG_ERR_FIT when the
 * fit fails. */
rg_status rga_tail_fit(const rga_vdf_bin *b, int nbin,
                        const rga_tail_opts *opt, rga_tail *out);

/* Windows of the fit (for the sensitivity of alpha to the range).
 * rga_tail_cut: the upper edge (x_hi) of the last folded bin, counting
 * outward from the first bin whose centre is >= x_min, before the first
 * bin with fewer than min_count counts: the range rule of rga_tail_fit.
 * NaN when no bin qualifies or the bins are not symmetric. */
double rga_tail_cut(const rga_vdf_bin *b, int nbin, double x_min,
                    double min_count);

/* The fit (c = 0) on exactly the folded bins whose centre is >= x_min and
 * whose upper edge is <= x_max, whatever their counts (a bin without
 * counts is a Poisson zero): so that independent blocks of a run can be
 * fitted over the very range of their merged fit. Statuses as
 * rga_tail_fit. */
rg_status rga_tail_fit_range(const rga_vdf_bin *b, int nbin, double x_min,
                             double x_max, rga_tail *out);

/* The local exponent d ln(-ln P) / d ln x of folded bins merged into
 * coarse bins of the given width from x = 0, P the VDF as scaled (P(0) =
 * 1, the normalisation under which rga_tail_fit's c = 0 fit is a line of
 * slope alpha in ln(-ln P) against ln x, so the local exponent is that
 * fit's alpha point by point: flat and equal to alpha where P = exp(-gamma
 * x^alpha) holds). Between neighbouring coarse bins, at the geometric mean
 * of their count-weighted mean x; err from Poisson counts (independent
 * samples). Coarse bins with P >= 1 are skipped; the scan stops at the
 * first coarse bin below min_count. Up to max points; returns their
 * number, -1 on bad bins or arguments. */
typedef struct {
    double x;     /* where, in sigma */
    double slope; /* d ln(-ln P) / d ln x */
    double err;   /* its counting error */
} rga_tail_local_pt;
int rga_tail_local(const rga_vdf_bin *b, int nbin, double width,
                   double min_count, rga_tail_local_pt *pt, int max);

RG_END_DECLS

#endif
