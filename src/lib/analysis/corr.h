/*
 * corr.h - pair and velocity correlations
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Pair correlation g(r) and spatial velocity correlation
 * G_CC^aa(r) = <C_a(R) C_a(R + r)> (a = x, y, z; the average over pairs at
 * separation r), in bins of width r_max / nbin on [0, r_max), r_max below
 * half the box's shortest side, accumulated over configurations, in a box
 * of sides box = {LX, LY, LZ}. Separations are the Lees-Edwards minimum
 * image (rga_le_separation, each axis by its own side): each pair within
 * r_max has exactly one image there. C must be a peculiar (frame-invariant)
 * velocity, so an image has the same C as its original. Normalisation:
 * g = pairs / ideal, ideal = sum over configurations of N(N-1)/(2 V),
 * V = LX LY LZ, times the shell volume
 * 4 pi (r_hi^3 - r_lo^3)/3; Gn = G / <C_a^2>, <C_a^2> over all particles
 * added.
 */
#ifndef RG_CORR_H
#define RG_CORR_H

#include <stddef.h>

#include "status.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    double r_lo, r_hi; /* bin edges */
    double r;          /* bin centre */
    double pairs;      /* pairs counted (all configurations) */
    double ideal;      /* pairs an ideal gas of the same N, box would give */
    double g, g_err;   /* pairs / ideal and sqrt(pairs) / ideal */
    double vpairs;     /* pairs where both C are finite (used for G) */
    double G[3];       /* <C_a(R) C_a(R + r)>, NaN when vpairs = 0 */
    double G_err[3];   /* naive standard error (pairs as independent) */
    double Gn[3];      /* G[a] / <C_a^2> */
} rga_corr_bin;

typedef struct rga_corr rga_corr;

/* Box sides box[3] (each finite, > 0), range r_max in (0, min box[a] / 2),
 * 1 <= nbin <= 65535, up to nmax particles.
 * all_pairs = 1 forces the O(N^2) loop (for tests); otherwise, in a cubic
 * box of side L, a cell list of m = floor(L / r_max) cells per side (at most
 * 64) is used when m >= 4, the plain loop over all pairs below and in a box
 * of unequal sides. */
rg_status rga_corr_create(const double box[3], double r_max, int nbin,
                          int nmax, int all_pairs, rga_corr **out);
void rga_corr_destroy(rga_corr *c); /* NULL is a no-op */
void rga_corr_reset(rga_corr *c);
/* Add one configuration: positions r[N], peculiar velocities C[N] (may be
 * NULL: g only; non-finite C leave the pair out of G), shear offset delta
 * (taken modulo LX). */
rg_status rga_corr_add(rga_corr *c, int N, const rg_vec3 *r,
                        const rg_vec3 *C, double delta);
/* The same configuration into c with velocities C and into d with D in one
 * pass over the pairs (d created with c's box, r_max, nbin and all_pairs):
 * the same sums as rga_corr_add on each, at about half the cost. */
rg_status rga_corr_add2(rga_corr *c, const rg_vec3 *C, rga_corr *d,
                         const rg_vec3 *D, int N, const rg_vec3 *r,
                         double delta);
rg_status rga_corr_merge(rga_corr *dst, const rga_corr *src);
int rga_corr_nbin(const rga_corr *c);
int rga_corr_cells(const rga_corr *c); /* cells per side, 0 for all pairs */
/* the bin of a pair at squared distance r2 >= 0: (int)(sqrt(r2) / dr), the
 * last bin beyond; found without a square root or a division (tested
 * against that formula) */
int rga_corr_bin_index(const rga_corr *c, double r2);
/* out[nbin]; C2 (may be NULL) receives <C_a^2>. RG_ERR_DATA before any
 * configuration was added. */
rg_status rga_corr_result(const rga_corr *c, rga_corr_bin *out, double C2[3]);

/* r_j - r_i through the periodic and Lees-Edwards images of a box of sides
 * box[3] = {LX, LY, LZ}: if dy > LY/2 the partner's image below is used
 * (dy -= LY, dx -= delta), if dy < -LY/2 the one above (dy += LY,
 * dx += delta); then the minimum image in x (side LX) and z (side LZ).
 * delta 0 (no shear) is the plain minimum image per axis. */
rg_vec3 rga_le_separation(rg_vec3 ri, rg_vec3 rj, const double box[3],
                          double delta);

/* What an accumulator has summed, as doubles, for checkpoints: *_state_len
 * doubles; *_state_set restores them into one created with the same set-up
 * (box, r_max, bins), which the caller guarantees. */
size_t rga_corr_state_len(const rga_corr *c);
void rga_corr_state_get(const rga_corr *c, double *out);
void rga_corr_state_set(rga_corr *c, const double *in);

RG_END_DECLS

#endif
