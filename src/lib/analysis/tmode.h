/*
 * tmode.h - the velocity and density modes of a periodic box at its
 * longest wavelength, and the linear theory of the shear (transverse)
 * mode of the homogeneous cooling state of rough spheres (prefix
 * rga_tmode_; docs/hcs.md, "The clustering instability").
 *
 * Modes: in a box of sides box[3] = {LX, LY, LZ}, with k_a = (2 pi /
 * box[a]) e_a along axis a (each axis's longest wavelength, its own side),
 * C_i = v_i - U the
 * velocities less the mass-weighted mean U and M = sum_i m_i,
 *
 *     w_ab = sum_i m_i C_ib exp(-i k_a . r_i) / M       (a, b = x, y, z)
 *     rho_a = sum_i exp(-i k_a . r_i) / N
 *
 * w_ab with b != a are the six transverse (shear) modes, b = a the three
 * longitudinal ones; the modes at -k_a are their complex conjugates. They
 * are reported as energies over the temperature T = sum_i m_i |C_i|^2 /
 * (3 N):
 *
 *     E_ab = M |w_ab|^2 / T,     S_a = N |rho_a|^2,
 *
 * so that velocities independent of the positions, each m_i C_i Gaussian
 * of variance m_i T per component (equipartition), have <E_ab> = 1 up to
 * O(1/N) (U is subtracted), and uniform independent positions <S_a> = 1.
 * A shear flow u(r) = A sin(k_a . r) e_b carried by the gas adds
 * E_ab = M A^2 / (4 T) (|w| = A/2).
 *
 * Theory (dilute Boltzmann gas with Enskog's contact value chi; time s in
 * collisions per particle, nu = 4 chi n d^2 sqrt(pi T/m)): in the scaled
 * variable u/sqrt(T) a shear mode of wave number k grows as exp(s_perp s)
 * with
 *
 *     s_perp = zeta/2 - eta k^2 / (n m nu),
 *     eta    = F n T / (nu (h - zeta/2)),
 *
 * zeta the cooling rate of T per collision (the Huthmann-Zippelius closure
 * at its theta/T = r), h the collision rate of the shear stress per
 * collision at the Maxwellian (first Sonine) level, derived in docs/hcs.md:
 *
 *     h = (4/5) (a + b) (2 - a - b) + (2/15) b^2 r / kappa,
 *     a = (1 + e)/2,  b = kappa (1 + beta) / (2 (1 + kappa)),
 *
 * (smooth spheres, b = 0: (1+e)(3-e)/5; elastic perfectly rough spheres:
 * Pidduck's viscosity, 6 (1+kappa)^2 / (6 + 13 kappa) times the smooth
 * one), and F = 1 + 3.2 phi chi + 12.18 (phi chi)^2 Enskog's dense factor
 * of elastic spheres (collisional transfer). The energies E_ab grow at
 * 2 s_perp; the mode is unstable for k < k_c = sqrt(zeta / (2 D)), with
 * D = eta / (n m nu) the mode's diffusivity per collision.
 *
 * Invariant: nothing here allocates.
 */
#ifndef RG_TMODE_H
#define RG_TMODE_H

#include <stddef.h>

#include "status.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

/* One configuration's modes at k_a = 2 pi / box[a] along each axis a. */
typedef struct {
    double re[3][3], im[3][3]; /* w_ab: [a] the axis of k, [b] the component */
    double E[3][3];            /* M |w_ab|^2 / T */
    double rho_re[3], rho_im[3]; /* rho_a */
    double S[3];               /* N |rho_a|^2 */
    double perp;               /* the mean of the six transverse E_ab */
    double longi;              /* the mean of the three longitudinal E_aa */
    double dens;               /* the mean of the three S_a */
    double T;                  /* sum_i m_i |C_i|^2 / (3 N) */
    double M;                  /* sum_i m_i */
} rga_tmode_result;

/* The modes of N >= 2 particles at r (any periodic image) with velocities
 * v and masses m (NULL: all 1) in a box of sides box[3] (each finite,
 * > 0), into out. RG_ERR_PARAM with a message for N or a side out of
 * range, a non-finite position or velocity, a mass not > 0, or no peculiar
 * motion (T = 0). */
rg_status rga_tmode(int N, const rg_vec3 *r, const rg_vec3 *v,
                    const double *m, const double box[3],
                    rga_tmode_result *out, char *err, size_t len);

/* The linear theory at (e, beta, kappa, phi) for the mode of wavelength L,
 * k = 2 pi / L (every rate per collision per particle, lengths in d). In a
 * box of unequal sides the modes along the longest side have the smallest
 * k and go unstable first (at L > Lc): pass that side for the box's
 * stability. */
typedef struct {
    double theta_over_T; /* r, the Huthmann-Zippelius cooling value */
    double zeta;         /* -d ln T / ds, (4/3) (A - B r) */
    double h;            /* the shear stress's collision rate (above) */
    double chi;          /* Carnahan-Starling contact value */
    double F;            /* Enskog's dense factor of the viscosity */
    double D;            /* eta / (n m nu), in d^2: s_perp = zeta/2 - D k^2 */
    double kc;           /* critical wave number sqrt(zeta / (2 D)) */
    double Lc;           /* critical box side 2 pi / kc */
    double k;            /* 2 pi / L, L the wavelength passed */
    double s_perp;       /* the mode's growth rate at k (of u/sqrt(T)) */
} rga_tmode_theory_result;

/* The shear stress's collision rate h at theta/T = r (above). */
double rga_tmode_stress_rate(double kappa, double e, double beta, double r);

/* The theory into out. RG_ERR_PARAM with a message for e outside [0, 1],
 * beta outside [-1, 1], kappa outside (0, 2/3], phi outside (0, 0.5) or L
 * not > 0. Without dissipation zeta = 0 and kc = 0 (Lc infinite). */
rg_status rga_tmode_theory(double e, double beta, double kappa, double phi,
                           double L, rga_tmode_theory_result *out, char *err,
                           size_t len);

RG_END_DECLS

#endif
