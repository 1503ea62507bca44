/*
 * cells.h - cell-wise averages
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Cell-wise averaging (the paper's Fig. 2 and the basis of its VDFs): the box
 * of sides box = {LX, LY, LZ} is cut into n^3 equal cells of sides
 * h_a = box[a]/n (cubes in a cubic box; n = 10 by default: about 8
 * particles each at N = 8000, phi = 0.01); a particle belongs to the cell
 * holding its centre (coordinates clamped into the box, so round-off at
 * box[a]/2 stays in the edge cell). Per cell: count, local volume fraction
 * count (pi/6) / (hx hy hz), mean
 * velocity, mean spin, T = <C.C>/3 and theta = (I/3) <Omega.Omega> with C,
 * Omega relative to that cell's own means.
 *
 * Lees-Edwards needs no handling here: a cell never straddles the box, and
 * its mean velocity absorbs the shear profile at the cell's mean height.
 * The residual shear inside the cell, shear (y - <y>_cell) x_hat, stays in
 * C in the paper's definition (the default): it adds shear^2 h^2/12 to
 * <C_x^2> (h = LY/n; 4.7 (shear d)^2 at the paper's N = 8000, phi = 0.01,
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
#ifndef RG_CELLS_H
#define RG_CELLS_H

#include "hist.h"
#include "status.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    int n;              /* cells per side, >= 1 */
    int ncell;          /* n^3; cell index ix + n (iy + n iz) */
    int nmax;           /* particle capacity: compute accepts N <= nmax */
    int bessel;         /* 1: C, Omega, T, theta corrected by k/(k-1); 0: as
                           the paper defines them */
    int detrend;        /* 1: shear (y - <y>_cell) x_hat also subtracted */
    /* outputs of the last rga_cells_compute (read-only to callers): */
    int N;              /* particles in the last compute */
    double box[3];      /* box sides of the last compute */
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
    double *msum, *isum; /* [ncell] work of rga_cells_compute_mix: the
                            members' total mass and moment of inertia */
} rga_cells;

#define RGA_CELLS_DEFAULT 10 /* the paper's 10^3 cells */
#define RGA_CELLS_BESSEL 1u  /* flag: k/(k-1) correction */
#define RGA_CELLS_DETREND 2u /* flag: subtract the shear inside cells */

/* n cells per side, up to nmax particles; flags 0 (the paper's definitions)
 * or any of RGA_CELLS_BESSEL | RGA_CELLS_DETREND. */
rg_status rga_cells_create(int n, int nmax, unsigned flags, rga_cells **out);
void rga_cells_destroy(rga_cells *c); /* NULL is a no-op */
/* Cell-wise statistics of one configuration. v is required; w may be NULL
 * (no spins: mean_w, theta, Om are NaN); C and Om (caller arrays of N, may
 * be NULL) receive each particle's cell-wise peculiar velocity and spin.
 * shear is used only with RGA_CELLS_DETREND. */
rg_status rga_cells_compute(rga_cells *c, int N, const rg_vec3 *r,
                             const rg_vec3 *v, const rg_vec3 *w,
                             const double box[3], double shear, double kappa,
                             rg_vec3 *C,
                             rg_vec3 *Om);
/* The same for a mixture: particle i of mass m[i], moment of inertia I[i]
 * and diameter cubed d3[i] (all > 0). The cell's mean velocity is its
 * centre-of-mass velocity sum m v / sum m (mean y mass-weighted alike, for
 * RGA_CELLS_DETREND), its mean spin sum I w / sum I, so that sum m C = 0
 * and sum I Omega = 0 in every cell and sum m C.C is the cell's internal
 * kinetic energy; phi = (pi/6) sum d3 / (hx hy hz); T = sum m C.C / (3k),
 * theta = sum I Omega.Omega / (3k), T_mean = sum m C.C / (3 nvalid),
 * theta_mean = sum I Omega.Omega / (3 nvalid). For independent Maxwellian
 * velocities of one temperature T, E[m_i C_i^2] = 3 T (1 - m_i / M) in a
 * cell of total mass M (k particles of equal mass: (k - 1)/k as above);
 * RGA_CELLS_BESSEL multiplies m_i C_i^2 by M / (M - m_i) and I_i
 * Omega_i^2 by J / (J - I_i) (J the cell's sum of I), which is k/(k-1)
 * for equal masses. Equal masses 1, I = kappa/4 and d3 = 1 give the
 * values of rga_cells_compute to round-off (not bit for bit). */
rg_status rga_cells_compute_mix(rga_cells *c, int N, const rg_vec3 *r,
                                const rg_vec3 *v, const rg_vec3 *w,
                                const double box[3], double shear,
                                const double *m,
                                const double *I, const double *d3, rg_vec3 *C,
                                rg_vec3 *Om);
/* Add the last compute's cells to distributions (each may be NULL): phi of
 * every cell, T and theta of the cells with >= 2 particles. */
void rga_cells_hist(const rga_cells *c, rga_hist *phi, rga_hist *T,
                    rga_hist *theta);


/* Cell coordinate of x in [-side/2, side/2) among n, clamped into the box:
 * one axis, side that axis's box side. */
int rga_cell_coord(double x, double side, int n);

RG_END_DECLS

#endif
