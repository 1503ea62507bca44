/*
 * wall.c - a sphere meeting a plane wall: the flat wall's contact law and
 * the thermal wall's draw (wall.h).
 */
#include "wall.h"

#include <math.h>

double rgwl_energy(const rg_body *b, rg_vec3 v, rg_vec3 w)
{
    double I = 0.25 * b->kappa * b->m * b->d * b->d;
    return 0.5 * b->m * rgv_norm2(v) + 0.5 * I * rgv_norm2(w);
}

void rgwl_flat(const rg_contact *law, const rg_body *b, rg_vec3 n, rg_vec3 V,
               rg_vec3 *v, rg_vec3 *w, rg_collision *out)
{
    double a = 0.5 * b->d, m = b->m;
    double I = 0.25 * b->kappa * m * b->d * b->d;
    double K = 1.0 / m + a * a / I;
    double E0 = rgwl_energy(b, *v, *w);
    rg_vec3 g = rgv_add(rgv_sub(*v, V), rgv_scale(rgv_cross(n, *w), a));
    double gn = rgv_dot(n, g);
    rg_vec3 gt = rgv_axpy(g, -gn, n);
    double jn = m * (1.0 + law->e) * fabs(gn); /* |J_n| */
    double gt2 = rgv_norm2(gt), gtn = sqrt(gt2);
    double ct = (1.0 + law->beta) / K; /* J_t = -ct g_t */
    int slid = law->mu < HUGE_VAL && !(ct * gtn < law->mu * jn);
    if (slid) ct = gtn > 0.0 ? law->mu * jn / gtn : 0.0;
    rg_vec3 Jt = rgv_scale(gt, -ct);
    rg_vec3 J = rgv_add(rgv_scale(n, -m * (1.0 + law->e) * gn), Jt);
    *v = rgv_axpy(*v, 1.0 / m, J);
    /* the torque of J about the centre, (-a n) x J, from J_t alone */
    if (ct != 0.0) *w = rgv_axpy(*w, -a / I, rgv_cross(n, Jt));
    out->impulse = J;
    out->gn = gn;
    out->dE_n = -0.5 * m * (1.0 - law->e * law->e) * gn * gn;
    if (slid)
        out->dE_t = -law->mu * jn * (gtn - 0.5 * K * law->mu * jn);
    else
        out->dE_t = -0.5 * (1.0 - law->beta * law->beta) * gt2 / K;
    out->dE = rgwl_energy(b, *v, *w) - E0;
    out->slid = slid;
}

/* Two unit vectors that make a right-handed basis with the unit n. */
static void tangents(rg_vec3 n, rg_vec3 *t1, rg_vec3 *t2)
{
    rg_vec3 ax = fabs(n.x) < 0.5 ? rgv_make(1, 0, 0) : rgv_make(0, 1, 0);
    rg_vec3 u = rgv_axpy(ax, -rgv_dot(ax, n), n);
    *t1 = rgv_scale(u, 1.0 / sqrt(rgv_norm2(u)));
    *t2 = rgv_cross(n, *t1);
}

void rgwl_thermal(double T, const rg_body *b, rg_vec3 n, rg_vec3 V,
                  rg_rng *g, rg_vec3 *v, rg_vec3 *w, rg_collision *out)
{
    double m = b->m, I = 0.25 * b->kappa * m * b->d * b->d;
    double E0 = rgwl_energy(b, *v, *w);
    rg_vec3 v0 = *v;
    out->gn = rgv_dot(n, rgv_sub(*v, V));
    /* 1 - U in (0, 1]: the logarithm stays finite */
    double un = sqrt(-2.0 * (T / m) * log(1.0 - rgrng_uniform(g)));
    double st = sqrt(T / m), sw = sqrt(T / I);
    rg_vec3 t1, t2;
    tangents(n, &t1, &t2);
    double a1 = st * rgrng_normal(g), a2 = st * rgrng_normal(g);
    rg_vec3 vn = rgv_axpy(V, un, n);
    *v = rgv_axpy(rgv_axpy(vn, a1, t1), a2, t2);
    double wx = sw * rgrng_normal(g), wy = sw * rgrng_normal(g),
           wz = sw * rgrng_normal(g);
    *w = rgv_make(wx, wy, wz);
    out->impulse = rgv_scale(rgv_sub(*v, v0), m);
    out->dE = rgwl_energy(b, *v, *w) - E0;
    out->dE_n = out->dE_t = 0.0;
    out->slid = 0;
}
