/*
 * vdf.h - velocity distributions
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Velocity distributions. sigma is known only after the run, so raw values
 * are histogrammed on [-range scale, range scale) with nbin (even) bins,
 * scale being a first estimate of sigma, together with exact running sums of
 * x, x^2, x^3, x^4, x^6, x^8. rga_vdf_result then gives, per bin, the scaled
 * x/sigma (sigma the exact standard deviation from the sums) and
 *   P(x) = density(x) / p0, so that P(0) = 1,
 *   gauss = exp(-x^2/2) averaged over the bin, dP = P - gauss.
 * p0, the density at 0, comes from a weighted least-squares fit of
 * ln(density) = a + b x + c x^2 over the bins with |x| <= x_core (default
 * 0.25 sigma, 10 bins; weights = counts, the inverse variance of ln count;
 * >= 3 non-empty bins needed), corrected for the bin average,
 * p0 = e^a / (1 + (b^2 + 2c) w^2/24): exact for a Gaussian at any bin width,
 * immune to a one-bin fluctuation, and about 1.5/sqrt(0.2 n) precise
 * (0.25 % at n = 2e6), far below the noise of any tail bin. A cusp at 0 (a
 * pure stretched exponential) is smoothed over x_core: choose it smaller.
 * Defaults: range 12 sigma, 480 bins (0.05 sigma). A folded bin (both signs)
 * at P holds about 0.04 P n of n samples, so P = 1e-6 (x = 5.3 for a
 * Gaussian) shows single counts from n ~ 3e7 and the 20 counts the tail fit
 * asks for from n ~ 5e8 (pooled C of N = 8000: 24000 samples per
 * configuration); stretched exponentials with alpha >= 1.2 reach 1e-6 well
 * inside 12 sigma. Keep scale within a factor 2 of the final sigma (info
 * reports under/overflow and the bin width in sigma).
 * Values are x / sigma without subtracting the mean (peculiar velocities
 * have zero mean by construction); the moments are central moments.
 */
#ifndef RG_VDF_H
#define RG_VDF_H

#include <stddef.h>

#include "status.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

#define RGA_VDF_RANGE 12.0 /* default half-range in units of scale */
#define RGA_VDF_NBIN 480   /* default bins (0.05 scale) */
#define RGA_VDF_CORE 0.25  /* default |x| <= x_core region of the P(0) fit */
#define RGA_POOLED 3       /* component index of the pooled VDF */

typedef struct {
    double x_lo, x_hi; /* bin edges in units of sigma */
    double x;          /* bin centre in units of sigma */
    double count;      /* samples in the bin (errors: sqrt(count)) */
    double norm;       /* the count P = 1 over the whole bin would give, so
                          P = count / norm; for fits of count data */
    double P;          /* scaled density, P(0) = 1 */
    double err;        /* sqrt(count) / norm (0 for an empty bin: there the
                          one-count level 1/norm is the useful bound) */
    double gauss;      /* exp(-x^2/2) averaged over the bin */
    double dP;         /* P - gauss */
} rga_vdf_bin;

typedef struct {
    double n;           /* samples (total weight), outliers included */
    double mean;        /* sample mean (raw units; pooled: of x/sigma) */
    double sigma;       /* standard deviation (raw; pooled: 1) */
    double skewness;    /* <(x - mean)^3> / sigma^3 */
    double flatness;    /* <(x - mean)^4> / sigma^4 (3 for a Gaussian) */
    double flatness_err;/* its standard error if samples were independent
                           (delta method with the 6th and 8th moments);
                           correlated samples: combine blocks instead */
    double p0;          /* fitted density of x/sigma at 0 (1/sqrt(2 pi) for
                           a Gaussian) */
    double p0_err;      /* its fit error */
    double under, over; /* samples beyond the histogram range */
    double bin_width;   /* bin width in units of sigma */
    int nbin;           /* bins written by rga_vdf_result */
} rga_vdf_info;

typedef struct rga_vdf rga_vdf;

/* scale > 0, range > 0, nbin even and >= 8. */
rg_status rga_vdf_create(double scale, double range, int nbin, rga_vdf **out);
void rga_vdf_destroy(rga_vdf *v); /* NULL is a no-op */
void rga_vdf_reset(rga_vdf *v);
/* Add sample x with weight wt (1 for a sample); non-finite x is skipped. */
void rga_vdf_add(rga_vdf *v, double x, double wt);
/* dst += src (same scale, range, nbin). */
rg_status rga_vdf_merge(rga_vdf *dst, const rga_vdf *src);
int rga_vdf_nbin(const rga_vdf *v);
/* Moments only (no histogram work; p0 fields NaN). */
void rga_vdf_moments(const rga_vdf *v, rga_vdf_info *info);
/* The scaled distribution into out[nbin] and its summary into info (may be
 * NULL). x_core <= 0 selects RGA_VDF_CORE. RG_ERR_DATA when there are
 * fewer than 2 samples or fewer than 3 non-empty bins in the core. */
rg_status rga_vdf_result(const rga_vdf *v, double x_core, rga_vdf_bin *out,
                          rga_vdf_info *info);

/* The VDFs of the three components of a vector (C or Omega), plus the
 * pooled VDF of x_a / sigma_a over a = x, y, z (component RGA_POOLED). The
 * components have different sigma under shear, so pooling happens at the
 * end: each component's histogram is rescaled by its own sigma and its
 * counts are spread over the pooled bins (width 2 range / nbin in sigma) in
 * proportion to the overlap (counts therefore non-integer); pooled moments
 * are the means of the components' standardised moments (pooled flatness =
 * mean of the three flatnesses). A vector with any non-finite component is
 * skipped entirely (e.g. the NaN of lone particles from rga_cells). */
typedef struct rga_vdf3 rga_vdf3;

/* scale: per-component first estimates of sigma (each > 0). */
rg_status rga_vdf3_create(rg_vec3 scale, double range, int nbin,
                           rga_vdf3 **out);
void rga_vdf3_destroy(rga_vdf3 *v); /* NULL is a no-op */
void rga_vdf3_reset(rga_vdf3 *v);
void rga_vdf3_add(rga_vdf3 *v, int N, const rg_vec3 *X);
rg_status rga_vdf3_merge(rga_vdf3 *dst, const rga_vdf3 *src);
int rga_vdf3_nbin(const rga_vdf3 *v);
/* The accumulator of component a = 0, 1, 2 (x, y, z). */
const rga_vdf *rga_vdf3_component(const rga_vdf3 *v, int a);
/* As rga_vdf_result for component a = 0, 1, 2 or RGA_POOLED. */
rg_status rga_vdf3_result(const rga_vdf3 *v, int a, double x_core,
                           rga_vdf_bin *out, rga_vdf_info *info);

/* What an accumulator has summed, as doubles, for checkpoints: *_state_len
 * doubles; *_state_set restores them into one created with the same set-up
 * (scale, range, bins), which the caller guarantees. */
size_t rga_vdf3_state_len(const rga_vdf3 *v);
void rga_vdf3_state_get(const rga_vdf3 *v, double *out);
void rga_vdf3_state_set(rga_vdf3 *v, const double *in);

RG_END_DECLS

#endif
