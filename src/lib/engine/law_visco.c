/*
 * law_visco.c - the restitution of viscoelastic spheres (a row of the law
 * table, law.h; docs/viscoelastic.md).
 *
 * Spheres pressed together by xi (the overlap) feel Hertz's elastic force
 * and the dissipative force of a viscoelastic material (Brilliantov,
 * Spahn, Hertzsch & Poeschel, PRE 53, 5382 (1996)),
 *   F = rho xi^(3/2) + (3/2) A rho xi^(1/2) dxi/dt,
 * rho = 2 Y sqrt(R_eff) / (3 (1 - nu^2)). Scaled by the impact speed
 * g = |g_n|, the contact depends on one number, delta = b g^(1/5) with
 * b = A kappa_B^(2/5), kappa_B = (3/2)^(3/2) Y sqrt(R_eff) / (m_eff (1 -
 * nu^2)) (Ramirez, Poeschel, Brilliantov & Schwager, PRE 60, 4465 (1999);
 * Schwager & Poeschel, PRE 78, 051304 (2008)), and the normal restitution
 * is the series
 *   e(g) = 1 + sum_k h_k delta^k,
 * h_1 = -C_1 = -Gamma(3/5) sqrt(pi) / (2^(1/5) 5^(2/5) Gamma(21/10)),
 * h_2 = C_2 = 0.7982666, and so on. The contact ends when the overlap
 * closes. The coefficients below were computed from the contact itself
 * (a Cauchy integral of e over complex delta, the contact integrated in
 * the time s with dt = sqrt(xi) ds, in which it is a polynomial system) and
 * agree with a direct integration to 1e-11 at delta <= 0.1
 * (tests/test_visco.c integrates the contact again). Ten terms: the
 * truncation costs 3e-8 at delta 0.3 (e 0.71), 8e-6 at 0.5 (e 0.57) and
 * 1.4e-2 at delta 1 (e 0.33); the series converges for delta below about
 * 1.5, so harder impacts take e(delta = 1).
 *
 * b is the law's one constant (rg_params.visco, in the run's velocity
 * unit to the power -1/5); the tangential part is constant beta, so that
 * the law is rgc_collide with e = e(|g_n|) for each collision.
 */
#include "law.h"

#include <math.h>
#include <stdio.h>

#include "simparams.h"

#define NH 10             /* terms of the series */
#define DELTA_MAX 1.0     /* harder impacts: e(DELTA_MAX) */

static const double h[NH] = {
    -1.1534488581, 0.79826658, -0.52288285, 0.34874259, -0.23309658,
    0.15668260,    -0.10582260, 0.07176067, -0.04884992, 0.03337232,
};

double rgl_visco_e(double b, double gn)
{
    double d = b * pow(fabs(gn), 0.2);
    if (d > DELTA_MAX) d = DELTA_MAX;
    double s = h[NH - 1];
    for (int k = NH - 2; k >= 0; k--) s = s * d + h[k];
    return 1.0 + d * s;
}

static void visco_collide(const rg_law *law, rg_vec3 n, rg_vec3 *vi,
                          rg_vec3 *vj, rg_vec3 *wi, rg_vec3 *wj,
                          rg_collision *out)
{
    rg_material m = law->mat;
    rg_vec3 g = rgc_contact_velocity(&m, n, *vi, *vj, *wi, *wj);
    m.e = rgl_visco_e(law->k[0], rgv_dot(n, g));
    rgc_collide(&m, n, vi, vj, wi, wj, out);
}

static int visco_applies(const rg_params *p) { return p->visco > 0.0; }

static int visco_check(const rg_params *p, char *err, size_t errlen)
{
    if (!(p->visco >= 0.0 && p->visco < 1e6)) {
        snprintf(err, errlen,
                 "visco = %g is out of range: need 0 (off) <= visco < 1e6",
                 p->visco);
        return -1;
    }
    if (p->visco > 0.0 && p->mu < HUGE_VAL) {
        snprintf(err, errlen,
                 "visco = %g takes constant beta: mu must be inf (is %g)",
                 p->visco, p->mu);
        return -1;
    }
    if (p->visco > 0.0 && p->mix) {
        snprintf(err, errlen,
                 "visco = %g is for one species: not with a mixture",
                 p->visco);
        return -1;
    }
    return 0;
}

static void visco_setup(const rg_params *p, rg_law *law)
{
    law->collide = visco_collide;
    law->k[0] = p->visco;
}

/* its default, 0 (off), is rgs_params_default's */
const rgl_type rgl_visco = {"viscoelastic", visco_applies, visco_check, NULL,
                            visco_setup};
