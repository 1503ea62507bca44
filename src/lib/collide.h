/*
 * collide.h - the rough inelastic collision rule (prefix rgc_).
 *
 * Walton / Lun (1991) with constant e and beta, exactly as in docs/physics.md:
 * with n from j to i and g the contact-point relative velocity
 * g = (v_i - v_j) + (d/2) n x (w_i + w_j), the rule enforces
 * n.g' = -e n.g and g_t' = -beta g_t while conserving linear and angular
 * momentum. Units: m = 1, d = 1 by default (d kept as a field for tests).
 * A pure function: the caller passes the partner's image velocity when the
 * pair meets across the Lees-Edwards boundary.
 */
#ifndef RG_COLLIDE_H
#define RG_COLLIDE_H

#include "vec.h"

typedef struct {
    double e;     /* normal restitution, 0 <= e <= 1 */
    double beta;  /* tangential restitution, -1 (smooth) .. +1 (rough) */
    double kappa; /* reduced moment of inertia 4 I / (m d^2), 0 < kappa <= 2/3 */
    double d;     /* diameter (1 in roughgas units) */
} rg_material;

typedef struct {
    rg_vec3 impulse; /* momentum transferred to i, m (v_i' - v_i); j gets minus this */
    double gn;       /* n.g before the collision (< 0 when approaching) */
    double dE;       /* kinetic energy change (docs/physics.md), <= 0 */
} rg_collision;

/* Apply the rule in place to (vi, wi) and (vj, wj). n is the unit vector from
 * j (its image) to i. out may be NULL. */
void rgc_collide(const rg_material *mat, rg_vec3 n, rg_vec3 *vi, rg_vec3 *vj,
                 rg_vec3 *wi, rg_vec3 *wj, rg_collision *out);

/* Contact-point relative velocity g of i against j (docs/physics.md). */
rg_vec3 rgc_contact_velocity(const rg_material *mat, rg_vec3 n, rg_vec3 vi,
                             rg_vec3 vj, rg_vec3 wi, rg_vec3 wj);

/* Steady theta/T of uniform shear under the Maxwellian closure of Lun (1991),
 * Huthmann & Zippelius (1997): kappa (1 + beta) / (1 + 2 kappa - beta). */
double rgc_theta_over_T_theory(double kappa, double beta);

#endif
