/*
 * collide.c - the rough inelastic collision rules of docs/physics.md.
 *
 * With g = (v_i - v_j) + (d/2) n x (w_i + w_j), g_n = (n.g) n, g_t = g - g_n
 * and a tangential coefficient eta_t:
 *   v_i' = v_i - (1+e)/2 g_n - eta_t g_t,   v_j' = v_j + (same),
 *   w_i' = w_i + (2 eta_t / (kappa d)) n x g,   w_j' = w_j + (same).
 * Both spins receive the same change: the torques about each centre are equal
 * because both contact arms are -/+ (d/2) n and the impulses opposite.
 *
 * Constant beta: eta_t = kappa (1 + beta) / (2 (1 + kappa)) for every
 * collision. Walton: the same eta_t (with beta0) while the contact sticks,
 * |J_t*| = eta_t |g_t| < mu |J_n| = mu (1+e)/2 |g_n|; otherwise it slides
 * and eta_t = mu (1+e)/2 |g_n| / |g_t|, so that |J_t| = mu |J_n| and J_t
 * points against g_t. Both rules are one kernel with a different eta_t;
 * the sticking branch runs the constant-beta arithmetic unchanged, so that
 * it gives the very same bits.
 *
 * Energy (m = 1, K = 2 (1 + kappa) / kappa the tangential inverse mass of
 * the pair): dE = J.g + (1/2) (2 |J_n|^2 + K |J_t|^2) splits exactly into
 *   dE_n = -(1/4) (1 - e^2) |g_n|^2                        (J_n . J_t = 0)
 *   dE_t = -eta_t |g_t|^2 + (K/2) eta_t^2 |g_t|^2.
 * Sticking, eta_t = kappa (1+beta0) / (2 (1+kappa)):
 *   dE_t = -(1/4) kappa/(1+kappa) (1 - beta0^2) |g_t|^2.
 * Sliding, eta_t |g_t| = mu (1+e)/2 |g_n| =: mu j_n:
 *   dE_t = -mu j_n (|g_t| - mu j_n (1 + kappa) / kappa),
 * never positive, since sliding needs |g_t| >= mu j_n 2 (1+kappa) /
 * (kappa (1 + beta0)) >= mu j_n (1+kappa)/kappa.
 */
#include "collide.h"

#include <math.h>

rg_vec3 rgc_contact_velocity(const rg_material *mat, rg_vec3 n, rg_vec3 vi,
                             rg_vec3 vj, rg_vec3 wi, rg_vec3 wj)
{
    rg_vec3 spin = rgv_cross(n, rgv_add(wi, wj));
    return rgv_axpy(rgv_sub(vi, vj), 0.5 * mat->d, spin);
}

/* The impulse -(eta_n g_n + eta_t g_t) applied to both spheres. */
static inline void apply(const rg_material *mat, rg_vec3 n, rg_vec3 gnv,
                         rg_vec3 gt, double eta_n, double eta_t, rg_vec3 *vi,
                         rg_vec3 *vj, rg_vec3 *wi, rg_vec3 *wj, rg_vec3 *imp)
{
    /* dv_i = -(eta_n g_n + eta_t g_t); m = 1 so this is also the impulse */
    rg_vec3 dvi = rgv_add(rgv_scale(gnv, -eta_n), rgv_scale(gt, -eta_t));
    *vi = rgv_add(*vi, dvi);
    *vj = rgv_sub(*vj, dvi);
    if (eta_t != 0.0) {
        /* n x g = n x g_t */
        rg_vec3 dw =
            rgv_scale(rgv_cross(n, gt), 2.0 * eta_t / (mat->kappa * mat->d));
        *wi = rgv_add(*wi, dw);
        *wj = rgv_add(*wj, dw);
    }
    *imp = dvi;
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
    rg_vec3 imp;
    apply(mat, n, gnv, gt, eta_n, eta_t, vi, vj, wi, wj, &imp);
    if (out) {
        out->impulse = imp;
        out->gn = gn;
        /* docs/physics.md: dE = -(m/4)[(1-e^2)|g_n|^2 + kappa/(1+kappa)(1-beta^2)
         * |g_t|^2]; the factor -1/4 is exact, so the sum of the two parts is
         * bit for bit the formula's value */
        out->dE_n = -0.25 * ((1.0 - mat->e * mat->e) * gn * gn);
        out->dE_t = -0.25 * (kappa / (1.0 + kappa) *
                             (1.0 - mat->beta * mat->beta) * rgv_norm2(gt));
        out->dE = out->dE_n + out->dE_t;
        out->slid = 0;
    }
}

void rgc_collide_walton(const rg_material *mat, double mu, rg_vec3 n,
                        rg_vec3 *vi, rg_vec3 *vj, rg_vec3 *wi, rg_vec3 *wj,
                        rg_collision *out)
{
    if (!(mu < HUGE_VAL)) { /* mu = inf: the constant-beta model itself */
        rgc_collide(mat, n, vi, vj, wi, wj, out);
        return;
    }
    rg_vec3 g = rgc_contact_velocity(mat, n, *vi, *vj, *wi, *wj);
    double gn = rgv_dot(n, g);
    rg_vec3 gnv = rgv_scale(n, gn);
    rg_vec3 gt = rgv_sub(g, gnv);
    double kappa = mat->kappa;
    double eta_n = 0.5 * (1.0 + mat->e);
    double eta_t = kappa * (1.0 + mat->beta) / (2.0 * (1.0 + kappa));
    double jn = eta_n * fabs(gn);      /* |J_n| / m */
    double gtn = sqrt(rgv_norm2(gt)); /* |g_t| */
    /* strict: at mu = 0 every contact slides; at the threshold both
     * branches give the same impulse */
    int slid = !(eta_t * gtn < mu * jn);
    if (slid) eta_t = gtn > 0.0 ? mu * jn / gtn : 0.0;
    rg_vec3 imp;
    apply(mat, n, gnv, gt, eta_n, eta_t, vi, vj, wi, wj, &imp);
    if (out) {
        out->impulse = imp;
        out->gn = gn;
        out->dE_n = -0.25 * ((1.0 - mat->e * mat->e) * gn * gn);
        if (slid)
            out->dE_t = -mu * jn * (gtn - mu * jn * (1.0 + kappa) / kappa);
        else
            out->dE_t = -0.25 * (kappa / (1.0 + kappa) *
                                 (1.0 - mat->beta * mat->beta) *
                                 rgv_norm2(gt));
        out->dE = out->dE_n + out->dE_t;
        out->slid = slid;
    }
}

/* ------------------------------------------------------------------ */
/* the general pair (mixtures)                                         */

rg_vec3 rgc_contact_velocity_pair(const rg_body *bi, const rg_body *bj,
                                  rg_vec3 n, rg_vec3 vi, rg_vec3 vj,
                                  rg_vec3 wi, rg_vec3 wj)
{
    rg_vec3 arm = rgv_axpy(rgv_scale(wi, 0.5 * bi->d), 0.5 * bj->d, wj);
    return rgv_add(rgv_sub(vi, vj), rgv_cross(n, arm));
}

/* The impulse J changes g by J_n / m_ij + K J_t (the spins answer only to
 * J_t, since n x J_n = 0), so that the energy change J.(g + dg/2) splits
 * into dE_n = J_n.g_n + |J_n|^2 / (2 m_ij) and dE_t = J_t.g_t + K |J_t|^2 / 2
 * (physics.md "Beyond constant beta"). */
void rgc_collide_pair(const rg_contact *law, const rg_body *bi,
                      const rg_body *bj, rg_vec3 n, rg_vec3 *vi, rg_vec3 *vj,
                      rg_vec3 *wi, rg_vec3 *wj, rg_collision *out)
{
    double ai = 0.5 * bi->d, aj = 0.5 * bj->d; /* contact arms */
    double Ii = 0.25 * bi->kappa * bi->m * bi->d * bi->d;
    double Ij = 0.25 * bj->kappa * bj->m * bj->d * bj->d;
    double mij = bi->m * bj->m / (bi->m + bj->m);
    double K = 1.0 / bi->m + 1.0 / bj->m + ai * ai / Ii + aj * aj / Ij;
    rg_vec3 g = rgc_contact_velocity_pair(bi, bj, n, *vi, *vj, *wi, *wj);
    double gn = rgv_dot(n, g);
    rg_vec3 gt = rgv_axpy(g, -gn, n);
    double jn = mij * (1.0 + law->e) * fabs(gn); /* |J_n| */
    double gt2 = rgv_norm2(gt), gtn = sqrt(gt2);
    double ct = (1.0 + law->beta) / K; /* J_t = -ct g_t */
    /* strict, as in rgc_collide_walton: at mu = 0 every contact slides */
    int slid = law->mu < HUGE_VAL && !(ct * gtn < law->mu * jn);
    if (slid) ct = gtn > 0.0 ? law->mu * jn / gtn : 0.0;
    rg_vec3 Jt = rgv_scale(gt, -ct);
    rg_vec3 J = rgv_add(rgv_scale(n, -mij * (1.0 + law->e) * gn), Jt);
    *vi = rgv_axpy(*vi, 1.0 / bi->m, J);
    *vj = rgv_axpy(*vj, -1.0 / bj->m, J);
    if (ct != 0.0) {
        /* n x J = n x J_t, taken from J_t alone: the round-off of n x J_n
         * would come back multiplied by d/(2I), large for a small kappa */
        rg_vec3 nJ = rgv_cross(n, Jt);
        *wi = rgv_axpy(*wi, -ai / Ii, nJ);
        *wj = rgv_axpy(*wj, -aj / Ij, nJ);
    }
    if (out) {
        out->impulse = J;
        out->gn = gn;
        out->dE_n = -0.5 * mij * (1.0 - law->e * law->e) * gn * gn;
        if (slid)
            out->dE_t = -law->mu * jn * (gtn - 0.5 * K * law->mu * jn);
        else
            out->dE_t = -0.5 * (1.0 - law->beta * law->beta) * gt2 / K;
        out->dE = out->dE_n + out->dE_t;
        out->slid = slid;
    }
}

double rgc_theta_over_T_theory(double kappa, double beta)
{
    return kappa * (1.0 + beta) / (1.0 + 2.0 * kappa - beta);
}
