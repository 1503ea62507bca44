/*
 * init.h - initial states (prefix rgi_).
 *
 * Positions: random sequential insertion for dilute systems, an FCC lattice
 * (a random subset of its sites) for dense ones; never two spheres closer
 * than d. Velocities and spins: Gaussian at a chosen temperature with zero
 * net peculiar momentum and zero net spin fluctuation, then the mean shear
 * flow u = shear y x_hat and the fluid's mean spin -(shear/2) z_hat added.
 * All coordinates here are public ones (origin at the box centre).
 */
#ifndef RG_INIT_H
#define RG_INIT_H

#include <stddef.h>

#include "rng.h"
#include "status.h"
#include "vec.h"

/* Highest volume fraction rgi_positions can reach for N spheres. */
double rgi_phi_max(int N);

/* N positions in the box [-L[k]/2, L[k]/2) along each axis k with all
 * pair distances >= 1 (through periodic images): random insertion up to
 * phi 0.25, else an FCC lattice, jittered. RG_OK, or RG_ERR_DENSITY with
 * a message when impossible. */
rg_status rgi_positions(int N, const double L[3], rg_rng *g, rg_vec3 *r,
                        char *err, size_t errlen);

/* N positions between walls LY apart (the floor at y = y0 >= -L[1]/2, the
 * ceiling at y0 + LY <= L[1]/2 - 1; centres at least 1/2 from each wall),
 * periodic in x and z of sides L[0] and L[2], all pair distances >= 1;
 * random
 * insertion up to phi 0.25, above it the (100) layers of an FCC lattice
 * parallel to the walls, jittered. RG_OK, or RG_ERR_DENSITY with a
 * message. */
rg_status rgi_positions_walls(int N, const double L[3], double LY, double y0,
                              rg_rng *g, rg_vec3 *r, char *err, size_t errlen);

/* Gaussian velocities at translational temperature T0 and spins at rotational
 * temperature T0 (I = kappa/4), both rescaled to exactly T0 with zero mean,
 * then the mean flow shear * y x_hat and mean spin -(shear/2) z_hat added. */
void rgi_velocities(int N, double T0, double kappa, double shear,
                    const rg_vec3 *r, rg_rng *g, rg_vec3 *v, rg_vec3 *w);

/* Mixtures: N positions with all pair distances >= (d_i + d_j)/2 (diam[]
 * per particle, d <= L/3) in the box of sides L. Random sequential
 * insertion, the largest spheres first, for phi <= 0.25; in a box of
 * unequal sides only that; in a cube else (or when that fails) a rock-salt
 * lattice, the largest spheres on one FCC sublattice and the rest on the
 * other (octahedral holes), random subsets of the sites, jittered: a 1:2
 * binary mixture at equal numbers reaches phi 0.5 and beyond; where
 * neither fits (other number fractions), growth: insertion at reduced sizes,
 * then Monte Carlo moves while each sphere grows into its free space to its
 * full size. Returns 0, or -1 with a message. */
int rgi_positions_mix(int N, const double L[3], const double *diam,
                      rg_rng *g, rg_vec3 *r, char *err, size_t errlen);

/* Mixtures between walls LY apart (the floor at y0, as
 * rgi_positions_walls): centres at least d_i/2 from each wall, random
 * insertion (the largest first) up to phi 0.25 of the volume between the
 * walls. Returns 0, or -1 with a message. */
int rgi_positions_mix_walls(int N, const double L[3], double LY, double y0,
                            const double *diam, rg_rng *g, rg_vec3 *r,
                            char *err, size_t errlen);

/* Mixtures: Gaussian velocities and spins, with mass[i] and inertia[i] per
 * particle, rescaled so that sum m C^2 / (3N) = T0 and sum I W^2 / (3N) =
 * T0 with zero total momentum and zero total spin angular momentum (every
 * species at T0 only on average); then the mean flow and mean spin. */
void rgi_velocities_mix(int N, double T0, const double *mass,
                        const double *inertia, double shear, const rg_vec3 *r,
                        rg_rng *g, rg_vec3 *v, rg_vec3 *w);

#endif
