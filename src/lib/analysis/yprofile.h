/*
 * yprofile.h - profiles across a walled gas, bins along y (prefix rgyp_).
 *
 * nb bins of equal height between the floor (public y = y0) and the
 * ceiling (y0 + H), periodic in x and z of sides LX and LZ (a bin's volume
 * LX LZ H / nb); spheres of their own
 * masses, moments of inertia and diameters (mass 1, moment of inertia I
 * and diameter 1 where none are given). Each measured sample adds the particles of each bin
 * (kinetic parts); each collision and wall contact adds its collisional
 * transfer of momentum and energy, spread over the bins that the segment
 * from one centre to the other (or from the wall's contact point to the
 * centre) crosses, in proportion to the part of its height in each (the
 * plane method of Irving and Kirkwood). The sums are kept in NBATCH batches
 * of consecutive samples, whose scatter gives each column's error bar.
 *
 * Columns (rgyp_write): y (bin centre, height above the floor), n (number
 * density), phi, u_x u_y u_z (mean velocity, of the momentum), T
 * (translational temperature, sum m C_a C_b / (3 count) with C = v - u) and
 * T_xx T_yy T_zz T_xy, theta (spin temperature <I w^2>/3),
 * omega_x omega_y omega_z (mean spin), P_xx P_yy P_zz P_xy (pressure
 * tensor, kinetic n T_ab plus collisional), q_y (heat flux along y of the
 * peculiar energy, translation and spin, kinetic plus collisional); each
 * but y followed by its _err.
 */
#ifndef RG_YPROFILE_H
#define RG_YPROFILE_H

#include <stddef.h>
#include <stdio.h>

#include "vec.h"

#define RGYP_NBATCH 10
#define RGYP_NSUM 28 /* sums per bin and batch (yprofile.c) */

typedef struct {
    int nb;          /* bins */
    double y0, H;    /* floor, height */
    double LX, LZ;   /* periodic sides in x and z */
    double I;        /* moment of inertia of a sphere (kappa / 4) */
    long nexpect;    /* samples the measurement will take (batches) */
    long nsample;    /* samples added */
    double *sum;     /* [NBATCH][nb][RGYP_NSUM] */
    double tb[RGYP_NBATCH]; /* time covered by each batch */
    long nsb[RGYP_NBATCH];  /* samples in each batch */
} rgyp;

/* A profile of nb bins over [y0, y0 + H] (nexpect samples expected);
 * NULL out of memory. */
rgyp *rgyp_create(int nb, double y0, double H, double LX, double LZ,
                  double I, long nexpect);
void rgyp_destroy(rgyp *p);

/* A measured sample: N particles' public positions, lab velocities and
 * spins, dt the time since the one before (the collisions added since
 * then belong to it); mass, inertia and diam per particle, or NULL for
 * 1, I and 1. */
void rgyp_add_sample(rgyp *p, int N, const rg_vec3 *r, const rg_vec3 *v,
                     const rg_vec3 *w, const double *mass,
                     const double *inertia, const double *diam, double dt);

/* A collision at yi (i's public y) with rij = r_i - r_j, impulse J given
 * to i, and heat = (dE_i - dE_j)/2, the energy carried from j to i; or a
 * wall contact: rij from the contact point to the centre, heat the energy
 * the wall gave. */
void rgyp_add_transfer(rgyp *p, double yi, rg_vec3 rij, rg_vec3 J,
                       double heat);

/* The table to f: a '#' line naming the columns, one row a bin. */
int rgyp_write(const rgyp *p, FILE *f);

/* One column's value and error at bin b (name as in the header, e.g.
 * "P_yy"); returns 0, or -1 for an unknown name. */
int rgyp_value(const rgyp *p, int b, const char *name, double *val,
               double *err);

/* The same over the first (half 0) or second (1) half of the batches (-1:
 * all), the error from those batches' scatter. */
int rgyp_value_half(const rgyp *p, int half, int b, const char *name,
                    double *val, double *err);

/* The state as an array of rgyp_state_len doubles (checkpoints), and
 * back (returns -1 when the sizes do not match or a value is not finite).
 * rgyp_state_set also takes the state of one species of unit spheres
 * without the mass and volume sums (rgyp_state_len_unit doubles, as
 * checkpoints of such gases hold them), whose sums are their counts. */
size_t rgyp_state_len(const rgyp *p);
size_t rgyp_state_len_unit(const rgyp *p);
void rgyp_state_get(const rgyp *p, double *out);
int rgyp_state_set(rgyp *p, const double *in, size_t n);

#endif
