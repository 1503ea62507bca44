/*
 * flowshare.h - the share of the kinetic energy carried by the box-scale
 * flow (prefix rga_flowshare).
 *
 * The box is cut into n x n x n equal cells (of sides box[a] / n, each
 * axis a by its own side). With M_c and U_c the mass and
 * the mass-weighted mean velocity of cell c, and U that of the whole gas,
 * the coarse flow's energy is F = sum_c M_c |U_c - U|^2 / 2 and the
 * peculiar kinetic energy E = sum_i m_i |v_i - U|^2 / 2; the share is F / E
 * (in [0, 1]: F is the between-cell part of E). A freely cooling gas that
 * keeps its homogeneous cooling state has no flow beyond noise; when the
 * shear mode (vortices at the box scale) grows, F / E grows towards 1.
 *
 * Homogeneous value: for velocities independent of positions, each
 * particle's peculiar energy in equipartition (mean m v^2 the same for
 * every mass, as at a common temperature), the between-cell sum of squares
 * of K occupied cells has the expectation 3 T (K - 1) and the total 3 T
 * (N - 1) (analysis of variance: one degree of freedom per component is
 * taken by U, K - 1 by the cell means). So
 *
 *     expected = (K - 1) / (N - 1),
 *
 * the exact mean of F / E for Gaussian velocities (F / E is then
 * Beta(3 (K - 1)/2, 3 (N - K)/2)), about n^3 / N in a dilute gas.
 *
 * Positions are taken periodically in the box [-LX/2, LX/2) x [-LY/2,
 * LY/2) x [-LZ/2, LZ/2) (any image);
 * velocities are the lab's: U is subtracted here. Nothing is allocated.
 */
#ifndef RG_FLOWSHARE_H
#define RG_FLOWSHARE_H

#include <stddef.h>

#include "status.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

#define RGA_FLOWSHARE_MAXN 8 /* most cells per side */

typedef struct {
    double share;    /* F / E; NaN when E = 0 (no peculiar motion) */
    double expected; /* (K - 1) / (N - 1), its homogeneous value */
    double flow;     /* F, the coarse flow's energy */
    double energy;   /* E, the peculiar kinetic energy */
    int occupied;    /* K, the cells holding a particle */
} rga_flowshare_result;

/* The flow's share at n cells per side (1 <= n <= RGA_FLOWSHARE_MAXN) of N
 * >= 2 particles at r with velocities v and masses m (NULL: all 1) in a
 * box of sides box[3] = {LX, LY, LZ} (each finite, > 0), into out; with
 * coarse not NULL (n even), also that of n/2 cells per side, from the same
 * pass (each coarse cell is 2^3 fine ones). RG_ERR_PARAM with a message
 * for n, N or a side out of range or a non-finite position, velocity or
 * mass (m > 0 needed). */
rg_status rga_flowshare(int N, const rg_vec3 *r, const rg_vec3 *v,
                        const double *m, const double box[3], int n,
                        rga_flowshare_result *out,
                        rga_flowshare_result *coarse, char *err, size_t len);

RG_END_DECLS

#endif
