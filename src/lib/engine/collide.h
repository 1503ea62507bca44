/*
 * collide.h - the rough inelastic collision rule (prefix rgc_).
 *
 * Walton / Lun (1991) with constant e and beta, exactly as in docs/physics.md:
 * with n from j to i and g the contact-point relative velocity
 * g = (v_i - v_j) + (d/2) n x (w_i + w_j), the rule enforces
 * n.g' = -e n.g and g_t' = -beta g_t while conserving linear and angular
 * momentum. Units: m = 1, d = 1 by default (d kept as a field for tests).
 * Coulomb friction (Walton & Braun 1986; docs/physics.md "Beyond constant
 * beta"): rgc_collide_walton sticks with beta = beta0 while the sticking
 * impulse is below mu times the normal one and slides otherwise; mu = inf
 * is rgc_collide itself, bit for bit; mu = 0 is smooth (spins untouched).
 * Mixtures (unequal masses, diameters, kappas): rgc_collide_pair, the
 * general rule with reduced masses, of which the others are special cases.
 * Pure functions: the caller passes the partner's image velocity when the
 * pair meets across the Lees-Edwards boundary.
 */
#ifndef RG_COLLIDE_H
#define RG_COLLIDE_H

#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    double e;     /* normal restitution, 0 <= e <= 1 */
    double beta;  /* tangential restitution, -1 (smooth) .. +1 (rough) */
    double kappa; /* reduced moment of inertia 4 I / (m d^2), 0 < kappa <= 2/3 */
    double d;     /* diameter (1 in roughgas units) */
} rg_material;

typedef struct {
    rg_vec3 impulse; /* momentum transferred to i, m (v_i' - v_i); j gets minus this */
    double gn;       /* n.g before the collision (< 0 when approaching) */
    double dE;       /* kinetic energy change, from docs/physics.md's formula (<= 0);
                        dE_n + dE_t, bit for bit the constant-beta formula */
    double dE_n;     /* its normal part -(1/4)(1-e^2) g_n^2 (<= 0) */
    double dE_t;     /* its tangential part (<= 0; see collide.c) */
    int slid;        /* 1 when the contact slid (|J_t| = mu |J_n|), else 0 */
} rg_collision;

/* Apply the rule in place to (vi, wi) and (vj, wj). n is the unit vector from
 * j (its image) to i. out may be NULL. */
void rgc_collide(const rg_material *mat, rg_vec3 n, rg_vec3 *vi, rg_vec3 *vj,
                 rg_vec3 *wi, rg_vec3 *wj, rg_collision *out);

/* Walton's rule with friction coefficient mu >= 0 (inf allowed), reading
 * mat->beta as beta0, the tangential restitution of a sticking contact:
 * J_n = -(1+e)/2 m g_n; the sticking impulse J_t* = -m eta0 g_t with
 * eta0 = kappa (1+beta0) / (2 (1+kappa)); if |J_t*| < mu |J_n| it sticks,
 * J_t = J_t*, otherwise it slides, J_t = -mu |J_n| g_t / |g_t| (out->slid).
 * mu = inf runs rgc_collide; at mu = 0 every contact slides with J_t = 0. */
void rgc_collide_walton(const rg_material *mat, double mu, rg_vec3 n,
                        rg_vec3 *vi, rg_vec3 *vj, rg_vec3 *wi, rg_vec3 *wj,
                        rg_collision *out);

/* One sphere of a general pair (mixtures): mass, diameter and reduced
 * moment of inertia, I = kappa m d^2 / 4. */
typedef struct {
    double m;     /* mass > 0 */
    double d;     /* diameter > 0 */
    double kappa; /* 4 I / (m d^2), (0, 2/3] */
} rg_body;

/* The contact law of a pair of species: normal restitution e, tangential
 * restitution beta (beta0 of a sticking contact when mu is finite) and
 * Coulomb coefficient mu (HUGE_VAL: constant beta, every contact sticks). */
typedef struct {
    double e, beta, mu;
} rg_contact;

/* The general rule of docs/physics.md ("Beyond constant beta") for spheres of
 * unequal masses, diameters and kappas, in contact at distance
 * (d_i + d_j)/2 with n the unit vector from j (its image) to i:
 * g = (v_i - v_j) + n x ((d_i/2) w_i + (d_j/2) w_j), m_ij = m_i m_j /
 * (m_i + m_j), K = 1/m_i + 1/m_j + (d_i/2)^2/I_i + (d_j/2)^2/I_j;
 * J_n = -m_ij (1+e) g_n, sticking J_t* = -(1+beta) g_t / K, sliding (finite
 * mu, |J_t*| >= mu |J_n|) J_t = -mu |J_n| g_t/|g_t|. out->impulse is J, the
 * momentum given to i; dE_n = -(m_ij/2)(1-e^2) g_n^2, dE_t = -(1-beta^2)
 * |g_t|^2 / (2K) sticking, -mu |J_n| |g_t| + (K/2) mu^2 |J_n|^2 sliding.
 * For equal spheres of unit mass it is rgc_collide_walton to round-off (not
 * bit for bit: the arithmetic differs). */
void rgc_collide_pair(const rg_contact *law, const rg_body *bi,
                      const rg_body *bj, rg_vec3 n, rg_vec3 *vi, rg_vec3 *vj,
                      rg_vec3 *wi, rg_vec3 *wj, rg_collision *out);

/* g of the general pair, as in rgc_collide_pair. */
rg_vec3 rgc_contact_velocity_pair(const rg_body *bi, const rg_body *bj,
                                  rg_vec3 n, rg_vec3 vi, rg_vec3 vj,
                                  rg_vec3 wi, rg_vec3 wj);

/* Contact-point relative velocity g of i with respect to j (docs/physics.md). */
rg_vec3 rgc_contact_velocity(const rg_material *mat, rg_vec3 n, rg_vec3 vi,
                             rg_vec3 vj, rg_vec3 wi, rg_vec3 wj);

/* Steady theta/T of uniform shear under the Maxwellian closure of Lun (1991),
 * Huthmann & Zippelius (1997): kappa (1 + beta) / (1 + 2 kappa - beta). */
double rgc_theta_over_T_theory(double kappa, double beta);

RG_END_DECLS

#endif
