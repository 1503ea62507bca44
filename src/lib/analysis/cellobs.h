/*
 * cellobs.h - the paper's cell-wise observables over a run (prefix rgco_).
 *
 * Gayen & Alam (2008) measure with peculiar velocities relative to the means
 * of a grid of n^3 cells (n = 10: about ten particles a cell at N = 8000,
 * phi = 0.01). This observer takes configurations (arrays, public
 * coordinates, lab velocities) one at a time and accumulates everything the
 * paper's figures need: Lambda(t) = <cos^2 Psi> with the distributions of
 * cos^2 Psi and cos Psi; distributions over cells of the local volume
 * fraction, T and theta; the VDFs of every component of C and Omega, kept in
 * independent blocks so that the tail-fit exponents get error bars (each
 * configuration enters them standardised by its own standard deviation per
 * component, so that a gas whose temperature drifts is not read as a
 * mixture of Gaussians of different widths);
 * G_CC(r) and g(r) through the Lees-Edwards images every corr_every
 * configurations. The estimators are those of analysis.h (cells, lambda,
 * vdf, tailfit, combine, corr). Inside, the observer is a list of
 * observables, each of which accumulates, saves, gives its results and
 * writes its files on its own (cellobs_impl.h).
 *
 * Invariant: every configuration added is counted in exactly one VDF block
 * (block k * blocks / expected for the k-th), and the first one fixes the
 * histogram scales.
 */
#ifndef RG_CELLOBS_H
#define RG_CELLOBS_H

#include <stddef.h>

#include "stats.h"
#include "status.h"
#include "vec.h"
#include "wire.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    int cells;         /* cells per side, 1..100 (default 10) */
    int blocks;        /* VDF blocks for the tail-fit errors, 2..64 (8) */
    int corr_every;    /* configurations between G_CC / g(r) passes, 0: none
                          (default 10) */
    double corr_rmax;  /* range of G_CC and g(r) in d (10), cut to 0.49 of
                          the box's shortest side */
    int corr_bins;     /* bins of G_CC and g(r) (100) */
    int vdf_bins;      /* bins of each VDF (480) */
    double vdf_range;  /* VDF range in first-estimate sigmas (12) */
} rgco_config;

void rgco_config_default(rgco_config *c);

#define RGCO_SPECIES_MAX 8 /* = RG_SPECIES_MAX (sim.h) */

/* The cell-wise results of one species of a mixture (rgco_set_species):
 * the means over that species' particles of the mixture's cell-wise C and
 * Omega (cell means of the whole mixture, rga_cells_compute_mix). */
typedef struct {
    rg_estimate Lambda;        /* <cos^2 Psi> over its particles */
    rg_estimate T, theta;      /* m <C.C>/3, I <Omega.Omega>/3 */
    rg_estimate theta_over_T;  /* ratio of means */
    rg_estimate T_ratio;       /* its T over species 0's (ratio of means) */
    double alpha_C, alpha_C_err, gamma_C, gamma_C_err; /* its own VDF's tail */
    double alpha_Omega, alpha_Omega_err, gamma_Omega, gamma_Omega_err;
    int alpha_blocks_C, alpha_blocks_Omega;
    double flatness_C[4], flatness_Omega[4]; /* x, y, z, pooled */
} rgco_species_summary;

/* A named result of an observable beyond the fields of rgco_summary:
 * summary.json and analysis.json write it as "key": value after the
 * cell-wise keys, and table.tsv gets its column. */
typedef struct {
    const char *key;           /* a static string of the observable */
    double value;
} rgco_value;

#define RGCO_VALUES_MAX 32

typedef struct {
    size_t samples;            /* configurations added */
    rg_estimate Lambda;        /* cell-wise <cos^2 Psi>, blocking error */
    rg_estimate T, theta;      /* cell-wise temperatures (particle-weighted) */
    rg_estimate theta_over_T;  /* ratio of means with its error */
    double alpha_C, alpha_C_err, gamma_C, gamma_C_err; /* pooled C tail */
    double alpha_Omega, alpha_Omega_err, gamma_Omega, gamma_Omega_err;
    int alpha_blocks_C, alpha_blocks_Omega; /* blocks whose fit succeeded */
    double flatness_C[4];      /* <x^4>/<x^2>^2 of C_x, C_y, C_z, pooled */
    double flatness_Omega[4];  /* the same for Omega */
    int nspecies;              /* 0: one species (or a saved state without
                                  the species' part) */
    rgco_species_summary species[RGCO_SPECIES_MAX];
    int nvalues;               /* named results in values */
    rgco_value values[RGCO_VALUES_MAX];
} rgco_summary;

typedef struct rgco rgco;

/* An observer for N particles in a box of sides box[3] = {LX, LY, LZ}
 * (the cells are n^3 boxes of sides box[a]/n, local densities by their
 * true volume); expected is the number of configurations that will be
 * added (for the blocks; a larger count just lands in the last block).
 * Returns RG_OK, or a status with a message. */
rg_status rgco_create(const rgco_config *c, int N, const double box[3],
                      double shear, double kappa, size_t expected, rgco **out,
                      char *err, size_t len);
void rgco_destroy(rgco *o); /* NULL is a no-op */

/* Make the observer mass-aware, before the first rgco_add or
 * rgco_state_get: ns species (1 .. RGCO_SPECIES_MAX), species[i] the
 * species of particle i (0 .. ns-1), mass[s], diameter[s] and kappa[s] each
 * species' (each > 0; I = kappa m d^2 / 4). From then on the cell means are
 * the cells' centre-of-mass velocities and I-weighted spins
 * (rga_cells_compute_mix), T_cell = sum m C.C / (3 N'), theta_cell = sum I
 * Omega.Omega / (3 N'), the local volume fraction counts each d^3, the
 * whole gas's VDFs are those of sqrt(m) C and sqrt(I) Omega (so that a
 * mixture in equipartition with Maxwellian species is Gaussian), and each
 * species gets its own Lambda, T, theta, VDFs with tail fits and flatness
 * (rgco_summary.species). Without this call: one species, m = 1,
 * I = kappa/4. Returns RG_OK, or a status with a message. */
rg_status rgco_set_species(rgco *o, int ns, const int *species,
                           const double *mass, const double *diameter,
                           const double *kappa, char *err, size_t len);

/* After rgco_set_species, before the first configuration: particles of
 * their own sizes (a polydisperse run), mass_of[i] and diameter_of[i] of
 * each particle i (each > 0), I = kappa m d^2 / 4 with its species' kappa.
 * The cell means, T_cell, theta_cell, the local volume fraction, the whole
 * gas's weighted VDFs and each species' T and theta then use every
 * particle's own m, I and d^3. Returns RG_OK, or a status with a message. */
rg_status rgco_set_sizes(rgco *o, const double *mass_of,
                         const double *diameter_of, char *err, size_t len);

/* Add one configuration at time t: positions r (public), lab velocities v,
 * spins w, shear offset delta. Returns RG_OK, or a status with a message. */
rg_status rgco_add(rgco *o, const rg_vec3 *r, const rg_vec3 *v, const rg_vec3 *w,
             double delta, double t, char *err, size_t len);

void rgco_result(const rgco *o, rgco_summary *res);

/* Everything accumulated, for checkpoints: rgco_state_put appends it to w
 * as one framed state (a header and one tagged, length-framed record per
 * observable; docs/formats.md); rgco_state_get reads it, or the untagged
 * state (one stream without records), into an observer created with the
 * same arguments (RG_ERR_FORMAT with a message when the bytes are
 * corrupt). A state without a mixture's species record gives no
 * per-species results. */
void rgco_state_put(const rgco *o, rgw_out *w);
rg_status rgco_state_get(rgco *o, rgw_in *in, char *err, size_t len);

/* Write the data files of the figures into dir (atomically): cell_series.tsv,
 * hist_cos2psi.tsv, hist_cospsi.tsv, hist_phi.tsv, hist_T.tsv,
 * hist_theta.tsv, vdf_C.tsv, vdf_Omega.tsv, tailfit.tsv and, when G_CC was
 * sampled, corr.tsv. Returns RG_OK, or a status with a message. */
rg_status rgco_write(const rgco *o, const char *dir, char *err, size_t len);

RG_END_DECLS

#endif
