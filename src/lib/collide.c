/*
 * collide.c - the rough inelastic collision rule of docs/physics.md.
 *
 * With g = (v_i - v_j) + (d/2) n x (w_i + w_j), g_n = (n.g) n, g_t = g - g_n
 * and eta_t = kappa (1 + beta) / (2 (1 + kappa)):
 *   v_i' = v_i - (1+e)/2 g_n - eta_t g_t,   v_j' = v_j + (same),
 *   w_i' = w_i + (2 eta_t / (kappa d)) n x g,   w_j' = w_j + (same).
 * Both spins receive the same change: the torques about each centre are equal
 * because both contact arms are -/+ (d/2) n and the impulses opposite.
 */
#include "collide.h"

rg_vec3 rgc_contact_velocity(const rg_material *mat, rg_vec3 n, rg_vec3 vi,
                             rg_vec3 vj, rg_vec3 wi, rg_vec3 wj)
{
    rg_vec3 spin = rgv_cross(n, rgv_add(wi, wj));
    return rgv_axpy(rgv_sub(vi, vj), 0.5 * mat->d, spin);
}

void rgc_collide(const rg_material *mat, rg_vec3 n, rg_vec3 *vi, rg_vec3 *vj,
                 rg_vec3 *wi, rg_vec3 *wj, rg_collision *out)
{
    rg_vec3 g = rgc_contact_velocity(mat, n, *vi, *vj, *wi, *wj);
    double gn = rgv_dot(n, g);
    rg_vec3 gnv = rgv_scale(n, gn);
    rg_vec3 gt = rgv_sub(g, gnv);
    double kappa = mat->kappa;
    double eta_n = 0.5 * (1.0 + mat->e);
    double eta_t = kappa * (1.0 + mat->beta) / (2.0 * (1.0 + kappa));

    /* dv_i = -(eta_n g_n + eta_t g_t); m = 1 so this is also the impulse */
    rg_vec3 dvi = rgv_add(rgv_scale(gnv, -eta_n), rgv_scale(gt, -eta_t));
    *vi = rgv_add(*vi, dvi);
    *vj = rgv_sub(*vj, dvi);
    if (eta_t != 0.0) {
        /* n x g = n x g_t */
        rg_vec3 dw = rgv_scale(rgv_cross(n, gt), 2.0 * eta_t / (kappa * mat->d));
        *wi = rgv_add(*wi, dw);
        *wj = rgv_add(*wj, dw);
    }
    if (out) {
        out->impulse = dvi;
        out->gn = gn;
        /* docs/physics.md: dE = -(m/4)[(1-e^2)|g_n|^2 + kappa/(1+kappa)(1-beta^2)|g_t|^2] */
        out->dE = -0.25 * ((1.0 - mat->e * mat->e) * gn * gn +
                           kappa / (1.0 + kappa) *
                               (1.0 - mat->beta * mat->beta) * rgv_norm2(gt));
    }
}

double rgc_theta_over_T_theory(double kappa, double beta)
{
    return kappa * (1.0 + beta) / (1.0 + 2.0 * kappa - beta);
}
