/*
 * analysis.h - the estimators of Gayen & Alam, PRL 100 (2008) (prefix rga_).
 *
 * Analysis takes arrays (positions r, velocities v, spins w, or peculiar
 * velocities C and Omega, each N rg_vec3), never the simulation, so every
 * estimator is tested and reused alone. Public conventions of docs/physics.md:
 * origin at the box centre, box [-L/2, L/2)^3, d = m = 1, flow x, gradient
 * y, vorticity z, I = kappa/4; Lees-Edwards: the image above (y + L) is
 * shifted by +delta in x (delta in [0, L)), the image below by -delta.
 *
 * Typical use in a run driver (one configuration = the state at one time):
 *   first configuration: rga_cells_compute, then scales sigma_a from C and
 *     Omega for rga_vdf3_create (one accumulator each, per block);
 *   every configuration: rga_cells_compute(cells, N, r, v, w, L, kappa, C,
 *     Om); rga_cells_hist(...); rga_lambda(N, C, Om, ...);
 *     rga_vdf3_add(vC, N, C); rga_vdf3_add(vOm, N, Om);
 *   now and then (correlated configurations add little):
 *     rga_corr_add(corr, N, r, C, delta);
 *   end of each block: rga_vdf3_result and rga_tail_fit per component and
 *     pooled; at the end rga_combine over blocks, and rga_ab_fit across runs.
 *
 * Invariant: the library allocates only in the _create functions (and frees
 * in _destroy); every per-configuration call (rga_cells_compute, rga_lambda,
 * rga_vdf3_add, rga_corr_add, the histogram adds) works in the memory set up
 * there. Nothing here prints, exits or keeps global state. Arguments that
 * are NULL where an object is required are programmer mistakes (assert);
 * out-of-range values are reported as RGA_ERR_PARAM.
 *
 * Contents and cost (measured at N = 8000, phi = 0.01, -O2, one core of a
 * loaded machine; N = 16000 costs twice as much except where noted):
 *   rga_hist   fixed-range histogram, plain data            O(1) per sample
 *   rga_cells  the paper's cell-wise means and peculiar C, Omega, local
 *              phi, T, theta (10^3 cells)          O(N + n^3), 0.08 ms
 *   rga_lambda orientational correlation <cos^2 Psi>          O(N), 0.03 ms
 *   rga_vdf    one-component VDF: raw histogram + exact moments, scaled
 *              at the end to P(x/sigma) with P(0) = 1   O(1), ~4 ns/sample
 *   rga_vdf3   the x, y, z components of a vector and their pooled VDF
 *              (adding C and Omega of one configuration: 0.17 ms)
 *   rga_tail_fit  stretched-exponential tail fit (Poisson likelihood);
 *              result + fit of a pooled VDF 0.07 ms
 *   rga_combine   mean and error of a quantity over blocks or seeds
 *   rga_ab_fit    alpha(e) = 2 - A (1 - e^2)^B
 *   rga_corr   g(r) and G_CC^aa(r) through periodic and Lees-Edwards images.
 *              Cell list of side h >= r_max, each pair of neighbouring
 *              cells visited once: O(N (1 + 14 n h^3)), n = N / L^3, when
 *              L >= 4 r_max; otherwise all pairs, O(N^2 / 2) (~190 ms at
 *              N = 8000, ~1.2 s at 16000). Per configuration: r_max = 5:
 *              4 ms (16000: 8 ms); r_max = 10: 26 ms (16000: 50 ms).
 *   rga_flatness3  flatness <x^4>/<x^2>^2 of one configuration   O(N)
 */
#ifndef RG_ANALYSIS_H
#define RG_ANALYSIS_H

#include <stddef.h>

#include "vec.h"

typedef enum {
    RGA_OK = 0,    /* success */
    RGA_ERR_PARAM, /* an argument out of range or objects that do not match */
    RGA_ERR_NOMEM, /* out of memory */
    RGA_ERR_DATA,  /* too few data for the estimate (empty histogram, fewer
                      usable bins or points than the fit needs) */
    RGA_ERR_FIT    /* a fit is degenerate (singular normal matrix) or did
                      not converge */
} rga_status;

/* A one-line description of a status, for the caller to print. */
const char *rga_status_string(rga_status s);

/* ------------------------------------------------------------------------
 * Histogram: fixed range [lo, hi), nbin equal bins, counts as doubles (so
 * weights and merged blocks are exact). Plain data: read the fields freely.
 */
typedef struct {
    double lo;      /* lower edge of bin 0 */
    double hi;      /* upper edge of bin nbin - 1 (exclusive) */
    int nbin;       /* number of bins, >= 1 */
    double width;   /* bin width (hi - lo) / nbin */
    double under;   /* total weight of samples x < lo (and -inf) */
    double over;    /* total weight of samples x >= hi (and +inf) */
    double nan;     /* total weight of NaN samples (in no other field) */
    double total;   /* weight of all non-NaN samples: sum(count)+under+over */
    double count[]; /* [nbin] weight per bin; bin k is [lo + k w, lo+(k+1) w) */
} rga_hist;

rga_status rga_hist_create(double lo, double hi, int nbin, rga_hist **out);
void rga_hist_destroy(rga_hist *h); /* NULL is a no-op */
void rga_hist_reset(rga_hist *h);   /* zero every count */
/* Add weight w at x (w = 1 for a sample). */
void rga_hist_add(rga_hist *h, double x, double w);
/* Bin of x: 0..nbin-1, -1 below lo, nbin at or above hi, -2 for NaN. */
int rga_hist_bin(const rga_hist *h, double x);
double rga_hist_center(const rga_hist *h, int k);
/* count[k] / (total width): a probability density normalised over all
 * non-NaN samples, under- and overflow included (0 when empty). */
double rga_hist_density(const rga_hist *h, int k);
/* dst += src; both must have the same lo, hi and nbin. */
rga_status rga_hist_merge(rga_hist *dst, const rga_hist *src);

/* ------------------------------------------------------------------------
 * Cell-wise averaging (the paper's Fig. 2 and the basis of its VDFs): the box
 * is cut into n^3 equal cubes (n = 10 by default: about 8 particles each at
 * N = 8000, phi = 0.01); a particle belongs to the cell holding its centre
 * (coordinates clamped into the box, so round-off at L/2 stays in the edge
 * cell). Per cell: count, local volume fraction count (pi/6) / (L/n)^3, mean
 * velocity, mean spin, T = <C.C>/3 and theta = (I/3) <Omega.Omega> with C,
 * Omega relative to that cell's own means.
 *
 * Lees-Edwards needs no handling here: a cell never straddles the box, and
 * its mean velocity absorbs the shear profile at the cell's mean height.
 * The residual shear inside the cell, shear (y - <y>_cell) x_hat, stays in
 * C in the paper's definition (the default): it adds shear^2 h^2/12 to
 * <C_x^2> (h = L/n; 4.7 (shear d)^2 at the paper's N = 8000, phi = 0.01,
 * against T of order 10-100) and makes G_CC^xx(r) positive for r < h/2 and
 * negative near h with cell-periodic ripples (an artefact of the binning,
 * checked on an ideal gas). With RGA_CELLS_DETREND the imposed profile is
 * also subtracted inside each cell, C = v - <v>_cell - shear (y - <y>_cell)
 * x_hat, which removes both; the cell means are unchanged.
 *
 * Cells with fewer than two particles have no peculiar velocity: a lone
 * particle IS its cell's mean. Its C and Omega are set to NaN (every
 * estimator of this module skips non-finite entries), and such cells get
 * T = theta = NaN and are left out of the T and theta distributions; empty
 * cells get NaN means. They remain in the phi distribution (phi = 0 or one
 * particle's worth is a real local density). Setting a lone particle's C to
 * 0 instead would put a spurious spike at x = 0 of every VDF.
 *
 * With k particles in a cell, C carries the factor (k - 1)/k in its variance
 * (the paper's definition; the default). With RGA_CELLS_BESSEL each C and
 * Omega is multiplied by sqrt(k/(k-1)) and T, theta by k/(k-1), which
 * removes that bias cell by cell: a Gaussian gas then gives exactly Gaussian
 * C. The paper's variant mixes Gaussians of variance (1 - 1/k), k ~
 * Poisson(8), and so, for Maxwellian velocities at the paper's density,
 * gives flatness 3.010 +- 0.001 and tail exponent alpha = 1.989 +- 0.002
 * (measured over 4 x 300 ideal-gas configurations) instead of 3 and 2.
 * Note also that C of particles in the same cell sums to zero, so a
 * cell-wise C makes every G_CC^aa(r) negative for r below the cell size, by
 * about <C_a^2>/(k - 1) times the chance that the pair shares a cell (-0.1
 * <C_a^2> at r -> 0 for k ~ 8), whatever the flags.
 */
typedef struct {
    int n;              /* cells per side, >= 1 */
    int ncell;          /* n^3; cell index ix + n (iy + n iz) */
    int nmax;           /* particle capacity: compute accepts N <= nmax */
    int bessel;         /* 1: C, Omega, T, theta corrected by k/(k-1); 0: as
                           the paper defines them */
    int detrend;        /* 1: shear (y - <y>_cell) x_hat also subtracted */
    /* outputs of the last rga_cells_compute (read-only to callers): */
    int N;              /* particles in the last compute */
    double L;           /* box side of the last compute */
    double shear;       /* shear rate of the last compute */
    int *cell_of;       /* [nmax] cell of particle i */
    int *count;         /* [ncell] particles in each cell */
    double *phi;        /* [ncell] local volume fraction */
    rg_vec3 *mean_v;    /* [ncell] mean velocity (NaN when empty) */
    double *mean_y;     /* [ncell] mean y of the members (NaN when empty) */
    rg_vec3 *mean_w;    /* [ncell] mean spin (NaN when empty or no spins) */
    double *T;          /* [ncell] <C.C>/3 (NaN when count < 2) */
    double *theta;      /* [ncell] (I/3) <Omega.Omega> (NaN when count < 2 or
                           no spins) */
    int nused;          /* cells with >= 2 particles */
    int nlone;          /* cells with exactly one particle */
    int nempty;         /* empty cells */
    int nvalid;         /* particles with a finite C (those in used cells) */
    double T_mean;      /* sum |C|^2 / (3 nvalid): the particle-weighted mean
                           of T_cell (NaN when nvalid = 0) */
    double theta_mean;  /* (I/3) sum |Omega|^2 / nvalid (NaN likewise) */
} rga_cells;

#define RGA_CELLS_DEFAULT 10 /* the paper's 10^3 cells */
#define RGA_CELLS_BESSEL 1u  /* flag: k/(k-1) correction */
#define RGA_CELLS_DETREND 2u /* flag: subtract the shear inside cells */

/* n cells per side, up to nmax particles; flags 0 (the paper's definitions)
 * or any of RGA_CELLS_BESSEL | RGA_CELLS_DETREND. */
rga_status rga_cells_create(int n, int nmax, unsigned flags, rga_cells **out);
void rga_cells_destroy(rga_cells *c); /* NULL is a no-op */
/* Cell-wise statistics of one configuration. v is required; w may be NULL
 * (no spins: mean_w, theta, Om are NaN); C and Om (caller arrays of N, may
 * be NULL) receive each particle's cell-wise peculiar velocity and spin.
 * shear is used only with RGA_CELLS_DETREND. */
rga_status rga_cells_compute(rga_cells *c, int N, const rg_vec3 *r,
                             const rg_vec3 *v, const rg_vec3 *w, double L,
                             double shear, double kappa, rg_vec3 *C,
                             rg_vec3 *Om);
/* Add the last compute's cells to distributions (each may be NULL): phi of
 * every cell, T and theta of the cells with >= 2 particles. */
void rga_cells_hist(const rga_cells *c, rga_hist *phi, rga_hist *T,
                    rga_hist *theta);

/* ------------------------------------------------------------------------
 * Orientational correlation, eq. (1) of the paper:
 * Lambda = (1/N') sum_i (C_i.Omega_i)^2 / (C_i^2 Omega_i^2) over the N'
 * particles where both vectors are finite and non-zero (NaN when N' = 0;
 * 1/3 for independent isotropic C and Omega). cos^2 Psi (range [0, 1]) and
 * cos Psi (range [-1, 1]) of those particles are added to cos2 and cosp
 * (each may be NULL); *nused (may be NULL) receives N'.
 */
double rga_lambda(int N, const rg_vec3 *C, const rg_vec3 *Om, rga_hist *cos2,
                  rga_hist *cosp, int *nused);

/* ------------------------------------------------------------------------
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
rga_status rga_vdf_create(double scale, double range, int nbin, rga_vdf **out);
void rga_vdf_destroy(rga_vdf *v); /* NULL is a no-op */
void rga_vdf_reset(rga_vdf *v);
/* Add sample x with weight wt (1 for a sample); non-finite x is skipped. */
void rga_vdf_add(rga_vdf *v, double x, double wt);
/* dst += src (same scale, range, nbin). */
rga_status rga_vdf_merge(rga_vdf *dst, const rga_vdf *src);
int rga_vdf_nbin(const rga_vdf *v);
/* Moments only (no histogram work; p0 fields NaN). */
void rga_vdf_moments(const rga_vdf *v, rga_vdf_info *info);
/* The scaled distribution into out[nbin] and its summary into info (may be
 * NULL). x_core <= 0 selects RGA_VDF_CORE. RGA_ERR_DATA when there are
 * fewer than 2 samples or fewer than 3 non-empty bins in the core. */
rga_status rga_vdf_result(const rga_vdf *v, double x_core, rga_vdf_bin *out,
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
rga_status rga_vdf3_create(rg_vec3 scale, double range, int nbin,
                           rga_vdf3 **out);
void rga_vdf3_destroy(rga_vdf3 *v); /* NULL is a no-op */
void rga_vdf3_reset(rga_vdf3 *v);
void rga_vdf3_add(rga_vdf3 *v, int N, const rg_vec3 *X);
rga_status rga_vdf3_merge(rga_vdf3 *dst, const rga_vdf3 *src);
int rga_vdf3_nbin(const rga_vdf3 *v);
/* The accumulator of component a = 0, 1, 2 (x, y, z). */
const rga_vdf *rga_vdf3_component(const rga_vdf3 *v, int a);
/* As rga_vdf_result for component a = 0, 1, 2 or RGA_POOLED. */
rga_status rga_vdf3_result(const rga_vdf3 *v, int a, double x_core,
                           rga_vdf_bin *out, rga_vdf_info *info);

/* Flatness <(x-<x>)^4> / <(x-<x>)^2>^2 of the x, y, z components of one
 * configuration, F[0..2], and pooled F[3] (their mean); vectors with a
 * non-finite component are skipped; NaN with fewer than 2 vectors. */
void rga_flatness3(int N, const rg_vec3 *X, double F[4]);

/* ------------------------------------------------------------------------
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
 * RGA_ERR_PARAM when the bins are not symmetric about 0, RGA_ERR_DATA when
 * the range holds fewer than (parameters + 2) bins, RGA_ERR_FIT when the
 * fit fails. */
rga_status rga_tail_fit(const rga_vdf_bin *b, int nbin,
                        const rga_tail_opts *opt, rga_tail *out);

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

/* RGA_ERR_DATA with fewer than 2 usable points (3 without errors). */
rga_status rga_ab_fit(int n, const double *e, const double *alpha,
                      const double *alpha_err, rga_abfit *out);

/* ------------------------------------------------------------------------
 * Pair correlation g(r) and spatial velocity correlation
 * G_CC^aa(r) = <C_a(R) C_a(R + r)> (a = x, y, z; the average over pairs at
 * separation r), in bins of width r_max / nbin on [0, r_max), r_max < L/2,
 * accumulated over configurations. Separations are the Lees-Edwards minimum
 * image (rga_le_separation): each pair within r_max < L/2 has exactly one
 * image there. C must be a peculiar (frame-invariant) velocity, so an image
 * has the same C as its original. Normalisation: g = pairs / ideal, ideal =
 * sum over configurations of N(N-1)/(2 L^3) times the shell volume
 * 4 pi (r_hi^3 - r_lo^3)/3; Gn = G / <C_a^2>, <C_a^2> over all particles
 * added.
 */
typedef struct {
    double r_lo, r_hi; /* bin edges */
    double r;          /* bin centre */
    double pairs;      /* pairs counted (all configurations) */
    double ideal;      /* pairs an ideal gas of the same N, L would give */
    double g, g_err;   /* pairs / ideal and sqrt(pairs) / ideal */
    double vpairs;     /* pairs where both C are finite (used for G) */
    double G[3];       /* <C_a(R) C_a(R + r)>, NaN when vpairs = 0 */
    double G_err[3];   /* naive standard error (pairs as independent) */
    double Gn[3];      /* G[a] / <C_a^2> */
} rga_corr_bin;

typedef struct rga_corr rga_corr;

/* Box side L, range r_max in (0, L/2), nbin >= 1, up to nmax particles.
 * all_pairs = 1 forces the O(N^2) loop (for tests); otherwise a cell list of
 * m = floor(L / r_max) cells per side (at most 64) is used when m >= 4, the
 * plain loop over all pairs below. */
rga_status rga_corr_create(double L, double r_max, int nbin, int nmax,
                           int all_pairs, rga_corr **out);
void rga_corr_destroy(rga_corr *c); /* NULL is a no-op */
void rga_corr_reset(rga_corr *c);
/* Add one configuration: positions r[N], peculiar velocities C[N] (may be
 * NULL: g only; non-finite C leave the pair out of G), shear offset delta. */
rga_status rga_corr_add(rga_corr *c, int N, const rg_vec3 *r,
                        const rg_vec3 *C, double delta);
/* The same configuration into c with velocities C and into d with D in one
 * pass over the pairs (d created with c's L, r_max, nbin and all_pairs):
 * the same sums as rga_corr_add on each, at about half the cost. */
rga_status rga_corr_add2(rga_corr *c, const rg_vec3 *C, rga_corr *d,
                         const rg_vec3 *D, int N, const rg_vec3 *r,
                         double delta);
rga_status rga_corr_merge(rga_corr *dst, const rga_corr *src);
int rga_corr_nbin(const rga_corr *c);
int rga_corr_cells(const rga_corr *c); /* cells per side, 0 for all pairs */
/* out[nbin]; C2 (may be NULL) receives <C_a^2>. RGA_ERR_DATA before any
 * configuration was added. */
rga_status rga_corr_result(const rga_corr *c, rga_corr_bin *out, double C2[3]);

/* r_j - r_i through the periodic and Lees-Edwards images: if dy > L/2 the
 * partner's image below is used (dy -= L, dx -= delta), if dy < -L/2 the one
 * above (dy += L, dx += delta); then the minimum image in x and z. */
rg_vec3 rga_le_separation(rg_vec3 ri, rg_vec3 rj, double L, double delta);

/* ------------------------------------------------------------------------
 * What an accumulator has summed, as doubles, for checkpoints: *_state_len
 * doubles; *_state_set restores them into an accumulator created with the
 * same set-up (scale, range, bins), which the caller guarantees.
 */
size_t rga_hist_state_len(const rga_hist *h);
void rga_hist_state_get(const rga_hist *h, double *out);
void rga_hist_state_set(rga_hist *h, const double *in);
size_t rga_vdf3_state_len(const rga_vdf3 *v);
void rga_vdf3_state_get(const rga_vdf3 *v, double *out);
void rga_vdf3_state_set(rga_vdf3 *v, const double *in);
size_t rga_corr_state_len(const rga_corr *c);
void rga_corr_state_get(const rga_corr *c, double *out);
void rga_corr_state_set(rga_corr *c, const double *in);

#endif
