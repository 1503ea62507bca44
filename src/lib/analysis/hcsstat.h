/*
 * hcsstat.h - the estimators of the homogeneous cooling state of rough
 * spheres and of its white-noise driven counterpart (prefix rga_hcs_;
 * analysis.h includes every estimator): the fourth cumulants and the
 * orientational correlation of one configuration, the settling time of a
 * series, and the theory they are set against (docs/hcs.md).
 *
 * Scaling variables: c = C / sqrt(2T/m), w = Omega / sqrt(2 theta/I) with C
 * and Omega the velocities and spins less their means over the gas. Every
 * quantity here is a ratio of moments of one configuration, so it does not
 * depend on the scale of the velocities: the cooling gas's shrinking
 * thermal speed drops out and the per-configuration values form a
 * stationary series in the cooling state.
 *
 *   a20 = (3/5) <c^4> / <c^2>^2 - 1      (0 for a Maxwellian)
 *   a02 = (3/5) <w^4> / <w^2>^2 - 1
 *   a11 = <c^2 w^2> / (<c^2> <w^2>) - 1  (0 when c and w are independent)
 *   <P_l(cos Psi)>, Psi the angle between C and Omega: the Legendre
 *   coefficients of P(cos Psi) = sum_l (2l+1)/2 <P_l> P_l(cos Psi); 0 for
 *   l > 0 when C and Omega are uncorrelated, and <cos^2 Psi> = (1 + 2
 *   <P_2>) / 3.
 *
 * Invariant: nothing here allocates; a histogram is the caller's.
 */
#ifndef RG_HCSSTAT_H
#define RG_HCSSTAT_H

#include <stddef.h>

#include "hist.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

/* One configuration's HCS observables. */
typedef struct {
    double T;        /* <C.C>/3 (m = 1) */
    double theta;    /* I <Omega.Omega>/3, I = kappa/4 */
    double a20, a02, a11;
    double cos2;     /* <cos^2 Psi> over the particles with C, Omega != 0 */
    double P2, P4;   /* <P_2(cos Psi)>, <P_4(cos Psi)> over the same */
    int n;           /* particles in the mean of cos Psi */
} rga_hcs_snap;

/* The observables of N particles of velocities v and spins w (each less
 * its mean here); kappa = 4 I / (m d^2). cos Psi of every particle that
 * has both vectors non-zero goes into cosp (may be NULL). Entries with a
 * non-finite component are skipped; NaN where nothing is left. */
void rga_hcs_snapshot(int N, const rg_vec3 *v, const rg_vec3 *w, double kappa,
                      rga_hist *cosp, rga_hcs_snap *s);

/* The settling index of a series x[0..n) that relaxes to final (with
 * error final_err): the series is cut into consecutive windows of width
 * samples; their scatter s_w is the standard deviation of the means of
 * the whole windows in the second half (where the series is taken to be
 * stationary, so that the correlation of successive samples is in it).
 * The result is the first sample of the first window j0 such that every
 * window from j0 on has its mean within k sqrt(s_w^2 + final_err^2) of
 * final; n when even the last one does not, 0 when all do. NaN samples
 * are skipped (a window without samples counts as within). */
size_t rga_hcs_settle(const double *x, size_t n, size_t width, double final,
                      double final_err, double k);

/* ---- theory (docs/hcs.md) ----
 * Maxwellian closure of Huthmann & Zippelius (1997) and Luding, Huthmann,
 * McNamara & Zippelius (1998) in collisions per particle s: with eta =
 * kappa (1 + beta) / (2 (1 + kappa)),
 *   dT/ds     = (4/3) [-A T + B theta],   A = (1 - e^2)/4 + eta (1 - eta)
 *   dtheta/ds = (4/3) [ B T - C theta],   B = eta^2 / kappa,
 *                                         C = (eta/kappa) (1 - eta/kappa).
 * Cooling: theta/T = r with B r^2 - (A - C) r - B = 0 (the positive root;
 * +inf when B = 0 and A > C). */
double rga_hcs_theta_over_T(double kappa, double e, double beta);

/* The rate at which theta/T relaxes to the cooling value, per collision
 * per particle: (4/3) sqrt((A - C)^2 + 4 B^2). */
double rga_hcs_relax_rate(double kappa, double e, double beta);

/* The closure's cooling rate of T per collision per particle, -d ln T/ds
 * = (4/3) (A - B r), at theta/T = r. */
double rga_hcs_cooling_rate(double kappa, double e, double beta, double r);

/* White noise on the translations only: the spins' balance B T = C theta
 * gives theta/T = B / C = eta kappa / (kappa - eta), whatever e. */
double rga_hcs_white_theta_over_T(double kappa, double beta);

/* Smooth spheres' first Sonine coefficient in 3D (van Noije & Ernst
 * 1998): cooling 16 (1-e)(1-2e^2) / (81 - 17e + 30e^2 (1-e)), white noise
 * 16 (1-e)(1-2e^2) / (241 - 177e + 30e^2 (1-e)). */
double rga_hcs_a2_cooling(double e);
double rga_hcs_a2_white(double e);

RG_END_DECLS

#endif
