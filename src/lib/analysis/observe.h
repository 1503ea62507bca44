/*
 * observe.h - instantaneous observables from particle arrays (prefix rgo_).
 *
 * Analysis takes arrays, not the simulation, so it can be tested alone.
 * Peculiar velocities are taken relative to the imposed profile:
 * C = v - shear y x_hat (public coordinates, y from the box centre), and
 * Omega = w - <w> with <w> the instantaneous mean spin of all particles.
 * (The paper's cell-wise versions belong to the analysis module.)
 */
#ifndef RG_OBSERVE_H
#define RG_OBSERVE_H

#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    double T;              /* translational temperature <C.C>/3 */
    double Txx, Tyy, Tzz;  /* diagonal of <C C> */
    double Txy;            /* <C_x C_y> (negative under shear) */
    double theta;          /* rotational temperature (I/m) <Omega.Omega>/3 */
    double Lambda;         /* <cos^2 Psi>, Psi the angle between C and Omega;
                              NaN when no particle has both non-zero */
    rg_vec3 mean_spin;     /* <w> */
    rg_vec3 mean_C;        /* <C> (zero up to round-off) */
    double energy;         /* total kinetic energy in the lab frame, m = 1 */
} rg_obs;

/* Observables of N particles; kappa = 4 I / (m d^2), d = m = 1. */
void rgo_measure(int N, const rg_vec3 *r, const rg_vec3 *v, const rg_vec3 *w,
                 double shear, double kappa, rg_obs *o);

/* The same for a mixture: particle i of mass m[i] and moment of inertia
 * I[i]. T = sum m C.C / (3N), T_ab = sum m C_a C_b / N, theta =
 * sum I Omega.Omega / (3N), the energy with m and I; <w> and <C> are
 * number means as above. */
void rgo_measure_mix(int N, const rg_vec3 *r, const rg_vec3 *v,
                     const rg_vec3 *w, double shear, const double *m,
                     const double *I, rg_obs *o);

/* Each of ns species' observables (species[i] of particle i) into o[ns]:
 * T, the T_ab, theta and Lambda over its particles (T = m <C.C>/3 ...),
 * Omega against mean_spin (that of all particles, rgo_measure_mix's);
 * mean_spin, mean_C and energy of o are those of the species alone. A
 * species without particles gets NaN. */
void rgo_measure_species(int N, const rg_vec3 *r, const rg_vec3 *v,
                         const rg_vec3 *w, double shear, const double *m,
                         const double *I, const int *species, int ns,
                         rg_vec3 mean_spin, rg_obs *o);

/* Mean x velocity in nbin equal slabs of y over [-LY/2, LY/2) (LY =
 * box[1], the box's side along the gradient): adds each particle's v_x to
 * sum[b] and 1 to count[b]. */
void rgo_profile_add(int N, const rg_vec3 *r, const rg_vec3 *v,
                     const double box[3], int nbin, double *sum,
                     double *count);

RG_END_DECLS

#endif
