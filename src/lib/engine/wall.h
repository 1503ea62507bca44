/*
 * wall.h - a sphere meeting a plane wall (prefix rgwl_).
 *
 * The wall is a body of infinite mass and inertia whose surface moves with
 * velocity V (in its plane); n is its unit normal into the gas. The sphere
 * (mass m, diameter d, I = kappa m d^2 / 4) touches it at the point
 * r - (d/2) n, where the contact-point velocity relative to the wall is
 * g = v - V + (d/2) n x w.
 *
 * Flat walls: the general rule of two spheres (collide.h,
 * rgc_collide_pair) in the limit of an infinitely heavy partner: reduced
 * mass m, K = 1/m + (d/2)^2 / I = (1 + 1/kappa) / m; J_n = -m (1+e) g_n,
 * sticking J_t* = -(1+beta) g_t / K, sliding (|J_t*| >= mu |J_n|, finite
 * mu) J_t = -mu |J_n| g_t / |g_t|. The impulse acts at the contact point,
 * so the sphere's angular momentum about that point, I w + m (d/2) n x v,
 * does not change.
 *
 * Thermal walls: the sphere leaves with a velocity drawn from the wall's
 * Maxwellian flux at temperature T in the wall's frame (normal part of
 * density (m u / T) exp(-m u^2 / 2T), tangential parts Gaussian of
 * variance T/m) and a spin drawn from the Maxwellian of variance T/I.
 *
 * Both fill an rg_collision: impulse (given to the sphere), gn, slid, dE
 * (the change of the sphere's kinetic energy, translation and spin, in the
 * frame the velocities are given in), and for flat walls dE_n and dE_t,
 * the energy the contact dissipates in the wall's frame (0 for thermal
 * walls, which exchange heat instead).
 */
#ifndef RG_WALL_H
#define RG_WALL_H

#include "collide.h"
#include "rng.h"
#include "vec.h"

void rgwl_flat(const rg_contact *law, const rg_body *b, rg_vec3 n, rg_vec3 V,
               rg_vec3 *v, rg_vec3 *w, rg_collision *out);

void rgwl_thermal(double T, const rg_body *b, rg_vec3 n, rg_vec3 V,
                  rg_rng *g, rg_vec3 *v, rg_vec3 *w, rg_collision *out);

/* The kinetic energy m v^2 / 2 + I w^2 / 2 of the sphere b. */
double rgwl_energy(const rg_body *b, rg_vec3 v, rg_vec3 w);

#endif
