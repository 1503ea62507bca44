/*
 * test_mixture.c - mixtures: spheres of several sizes and masses.
 *
 * The general pair rule (rgc_collide_pair) on random masses, diameters,
 * kappas, e, beta and mu: linear momentum, angular momentum about a fixed
 * point, dE <= 0 against its closed form, n.g' = -e n.g and, sticking,
 * g_t' = -beta g_t (sliding: |J_t| = mu |J_n|); for equal unit spheres it is
 * the monodisperse rule to round-off. Tolerances are a few hundred ulps of
 * each quantity's own scale.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "collide.h"
#include "harness.h"
#include "rng.h"
#include "vec.h"

#define NSTATE 20000
#define EPS 2.220446049250313e-16

static rg_vec3 rand_normal3(rg_rng *g, double s)
{
    double x = rgrng_normal(g), y = rgrng_normal(g), z = rgrng_normal(g);
    return rgv_make(s * x, s * y, s * z);
}

static rg_vec3 rand_unit(rg_rng *g)
{
    for (;;) {
        rg_vec3 a = rand_normal3(g, 1.0);
        double r = sqrt(rgv_norm2(a));
        if (r > 1e-3) return rgv_scale(a, 1.0 / r);
    }
}

static double vnorm(rg_vec3 a) { return sqrt(rgv_norm2(a)); }

/* log-uniform in [lo, hi] */
static double rand_log(rg_rng *g, double lo, double hi)
{
    return lo * exp(rgrng_uniform(g) * log(hi / lo));
}

static rg_body rand_body(rg_rng *g)
{
    rg_body b;
    b.m = rand_log(g, 0.05, 20.0);
    b.d = rand_log(g, 0.2, 5.0);
    b.kappa = (2.0 / 3.0) * (1.0 - rgrng_uniform(g));
    if (rgrng_uniform(g) < 0.1) b.kappa = 2.0 / 3.0;
    return b;
}

/* e, beta and mu, with the end points (e 0 or 1, beta -1 or 1, mu 0 or inf)
 * drawn about one time in eight each */
static rg_contact rand_law(rg_rng *g)
{
    rg_contact c;
    c.e = rgrng_uniform(g);
    c.beta = 2.0 * rgrng_uniform(g) - 1.0;
    double u = rgrng_uniform(g);
    c.mu = u < 0.35 ? HUGE_VAL : u < 0.45 ? 0.0 : 2.0 * rgrng_uniform(g);
    u = rgrng_uniform(g);
    if (u < 0.125) c.e = 1.0;
    else if (u < 0.25) c.e = 0.0;
    u = rgrng_uniform(g);
    if (u < 0.125) c.beta = 1.0;
    else if (u < 0.25) c.beta = -1.0;
    return c;
}

static double inertia(const rg_body *b)
{
    return 0.25 * b->kappa * b->m * b->d * b->d;
}

static double energy(const rg_body *bi, const rg_body *bj, rg_vec3 vi,
                     rg_vec3 vj, rg_vec3 wi, rg_vec3 wj)
{
    return 0.5 * (bi->m * rgv_norm2(vi) + bj->m * rgv_norm2(vj) +
                  inertia(bi) * rgv_norm2(wi) + inertia(bj) * rgv_norm2(wj));
}

/* angular momentum about the origin of spheres centred at ri, rj */
static rg_vec3 angmom(const rg_body *bi, const rg_body *bj, rg_vec3 ri,
                      rg_vec3 rj, rg_vec3 vi, rg_vec3 vj, rg_vec3 wi,
                      rg_vec3 wj)
{
    rg_vec3 L = rgv_add(rgv_scale(rgv_cross(ri, vi), bi->m),
                        rgv_scale(rgv_cross(rj, vj), bj->m));
    L = rgv_axpy(L, inertia(bi), wi);
    return rgv_axpy(L, inertia(bj), wj);
}

static void t_pair_invariants(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x31a7e5u);
    int nslid = 0, nstick = 0;
    for (int k = 0; k < NSTATE; k++) {
        rg_body bi = rand_body(&g), bj = rand_body(&g);
        rg_contact law = rand_law(&g);
        rg_vec3 n = rand_unit(&g);
        /* contact point c far from the origin: the fixed point of the
         * angular momentum is not a special one */
        rg_vec3 c = rand_normal3(&g, 7.3);
        rg_vec3 ri = rgv_axpy(c, 0.5 * bi.d, n), rj = rgv_axpy(c, -0.5 * bj.d, n);
        rg_vec3 vi = rand_normal3(&g, 1.0 / sqrt(bi.m)),
                vj = rand_normal3(&g, 1.0 / sqrt(bj.m));
        rg_vec3 wi = rand_normal3(&g, 1.0 / sqrt(inertia(&bi))),
                wj = rand_normal3(&g, 1.0 / sqrt(inertia(&bj)));
        rg_vec3 g0 = rgc_contact_velocity_pair(&bi, &bj, n, vi, vj, wi, wj);
        double gn0 = rgv_dot(n, g0);
        if (gn0 > 0.0) { /* make it approach: swap the normal velocity */
            vi = rgv_axpy(vi, -2.0 * gn0 * bj.m / (bi.m + bj.m), n);
            vj = rgv_axpy(vj, 2.0 * gn0 * bi.m / (bi.m + bj.m), n);
            g0 = rgc_contact_velocity_pair(&bi, &bj, n, vi, vj, wi, wj);
            gn0 = rgv_dot(n, g0);
        }
        rg_vec3 gt0 = rgv_axpy(g0, -gn0, n);
        double E0 = energy(&bi, &bj, vi, vj, wi, wj);
        rg_vec3 P0 = rgv_add(rgv_scale(vi, bi.m), rgv_scale(vj, bj.m));
        rg_vec3 L0 = angmom(&bi, &bj, ri, rj, vi, vj, wi, wj);
        double pscale = bi.m * vnorm(vi) + bj.m * vnorm(vj);
        double lscale = vnorm(L0) + bi.m * vnorm(ri) * vnorm(vi) +
                        bj.m * vnorm(rj) * vnorm(vj) +
                        inertia(&bi) * vnorm(wi) + inertia(&bj) * vnorm(wj);
        rg_collision out;
        rgc_collide_pair(&law, &bi, &bj, n, &vi, &vj, &wi, &wj, &out);
        double E1 = energy(&bi, &bj, vi, vj, wi, wj);
        rg_vec3 P1 = rgv_add(rgv_scale(vi, bi.m), rgv_scale(vj, bj.m));
        rg_vec3 L1 = angmom(&bi, &bj, ri, rj, vi, vj, wi, wj);
        CHECK(vnorm(rgv_sub(P1, P0)) <= 64 * EPS * pscale,
              "state %d: momentum changed by %g (scale %g)", k,
              vnorm(rgv_sub(P1, P0)), pscale);
        CHECK(vnorm(rgv_sub(L1, L0)) <= 256 * EPS * lscale,
              "state %d: angular momentum changed by %g (scale %g)", k,
              vnorm(rgv_sub(L1, L0)), lscale);
        CHECK(fabs((E1 - E0) - out.dE) <= 256 * EPS * E0,
              "state %d: dE %.17g, formula %.17g", k, E1 - E0, out.dE);
        CHECK(out.dE <= 64 * EPS * E0 && out.dE_n <= 0.0 &&
                  out.dE_t <= 64 * EPS * E0,
              "state %d: dE = %g (n %g, t %g) > 0", k, out.dE, out.dE_n,
              out.dE_t);
        CHECK(out.gn == gn0, "state %d: gn", k);
        rg_vec3 g1 = rgc_contact_velocity_pair(&bi, &bj, n, vi, vj, wi, wj);
        double gscale = vnorm(g0);
        double gn1 = rgv_dot(n, g1);
        rg_vec3 gt1 = rgv_axpy(g1, -gn1, n);
        CHECK(fabs(gn1 + law.e * gn0) <= 256 * EPS * gscale,
              "state %d: n.g' = %g, -e n.g = %g", k, gn1, -law.e * gn0);
        rg_vec3 Jt = rgv_axpy(out.impulse, -rgv_dot(n, out.impulse), n);
        double jn = fabs(rgv_dot(n, out.impulse));
        if (out.slid) {
            nslid++;
            CHECK(law.mu < HUGE_VAL, "state %d: slid at mu = inf", k);
            CHECK(fabs(vnorm(Jt) - law.mu * jn) <= 256 * EPS * (jn + vnorm(Jt)),
                  "state %d: sliding |J_t| %g, mu |J_n| %g", k, vnorm(Jt),
                  law.mu * jn);
            CHECK(rgv_dot(Jt, gt0) <= 64 * EPS * jn * vnorm(gt0),
                  "state %d: J_t along g_t", k);
        } else {
            nstick++;
            CHECK(vnorm(rgv_axpy(gt1, law.beta, gt0)) <= 512 * EPS * gscale,
                  "state %d: g_t' - (-beta g_t) = %g", k,
                  vnorm(rgv_axpy(gt1, law.beta, gt0)));
            if (law.mu < HUGE_VAL)
                CHECK(vnorm(Jt) <= law.mu * jn * (1 + 1e-12),
                      "state %d: sticking |J_t| %g > mu |J_n| %g", k,
                      vnorm(Jt), law.mu * jn);
        }
    }
    CHECK(nslid > NSTATE / 10 && nstick > NSTATE / 4,
          "both branches exercised: %d slid, %d stuck", nslid, nstick);
}

/* equal unit spheres: the general rule is the monodisperse one */
static void t_pair_equal_spheres(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x77e0a1u);
    double worst = 0.0;
    for (int k = 0; k < NSTATE; k++) {
        rg_contact law = rand_law(&g);
        double kappa = (2.0 / 3.0) * (1.0 - rgrng_uniform(&g));
        rg_body b = {1.0, 1.0, kappa};
        rg_material mat = {law.e, law.beta, kappa, 1.0};
        rg_vec3 n = rand_unit(&g);
        rg_vec3 v[2] = {rand_normal3(&g, 1.0), rand_normal3(&g, 1.0)};
        rg_vec3 w[2] = {rand_normal3(&g, 3.0), rand_normal3(&g, 3.0)};
        rg_vec3 a[4] = {v[0], v[1], w[0], w[1]}, c[4] = {v[0], v[1], w[0], w[1]};
        rg_collision oa, oc;
        rgc_collide_pair(&law, &b, &b, n, &a[0], &a[1], &a[2], &a[3], &oa);
        rgc_collide_walton(&mat, law.mu, n, &c[0], &c[1], &c[2], &c[3], &oc);
        double scale = vnorm(v[0]) + vnorm(v[1]) + vnorm(w[0]) + vnorm(w[1]);
        /* each against its own size (a small kappa gives large spins) */
        for (int q = 0; q < 4; q++) {
            double own = q < 2 ? vnorm(v[0]) + vnorm(v[1])
                               : vnorm(w[0]) + vnorm(w[1]);
            own += vnorm(c[q]);
            double dev = vnorm(rgv_sub(a[q], c[q])) / own;
            if (dev > worst) worst = dev;
        }
        double es = fabs(oc.dE) + scale * scale * EPS;
        CHECK(fabs(oa.dE - oc.dE) <= 64 * EPS * es + 1e-15 * es,
              "state %d: dE %.17g vs %.17g", k, oa.dE, oc.dE);
        CHECK(oa.slid == oc.slid || fabs(oc.dE_t) < 1e-12,
              "state %d: slid %d vs %d", k, oa.slid, oc.slid);
        CHECK(vnorm(rgv_sub(oa.impulse, oc.impulse)) <= 1e-15 * scale * 8,
              "state %d: impulse differs by %g", k,
              vnorm(rgv_sub(oa.impulse, oc.impulse)));
    }
    CHECK(worst <= 1e-15, "largest relative difference %g", worst);
    printf("     equal spheres: largest relative difference %.3g\n", worst);
}

/* a hand case: a sphere of mass 8 and diameter 2 (kappa 0.4) hit head-on
 * and off-centre by one of mass 1, diameter 1 (kappa 0.4), beta = 1 rough */
static void t_pair_hand_case(void)
{
    rg_body small = {1.0, 1.0, 0.4}, big = {8.0, 2.0, 0.4};
    rg_contact law = {0.5, 1.0, HUGE_VAL};
    rg_vec3 n = rgv_make(1, 0, 0); /* from big (j) to small (i) */
    rg_vec3 vi = rgv_make(-1, 1, 0), vj = rgv_make(0, 0, 0);
    rg_vec3 wi = rgv_make(0, 0, 0), wj = rgv_make(0, 0, 0);
    rg_collision out;
    rgc_collide_pair(&law, &small, &big, n, &vi, &vj, &wi, &wj, &out);
    /* m_ij = 8/9: J_n = -(8/9)(1.5)(-1) = 4/3; K = 1 + 1/8 + 0.25/0.1 +
     * 1/3.2 = 3.9375; g_t = (0, 1, 0): J_t = -2/3.9375 */
    double Jt = -2.0 / 3.9375;
    CHECK_NEAR(out.impulse.x, 4.0 / 3.0, 1e-15, "J_n");
    CHECK_NEAR(out.impulse.y, Jt, 1e-15, "J_t");
    CHECK_NEAR(vi.x, -1.0 + 4.0 / 3.0, 1e-15, "v_i x");
    CHECK_NEAR(vj.x, -(4.0 / 3.0) / 8.0, 1e-15, "v_j x");
    CHECK_NEAR(vi.y, 1.0 + Jt, 1e-15, "v_i y");
    /* w = -(a/I) n x J: n x J = (0, 0, J_t) */
    CHECK_NEAR(wi.z, -(0.5 / 0.1) * Jt, 1e-14, "w_i z");
    CHECK_NEAR(wj.z, -(1.0 / 3.2) * Jt, 1e-14, "w_j z");
    CHECK_NEAR(out.dE_n, -0.5 * (8.0 / 9.0) * 0.75, 1e-15, "dE_n");
    CHECK_NEAR(out.dE_t, 0.0, 1e-15, "dE_t (beta = 1)");
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"pair_invariants", t_pair_invariants},
        {"pair_equal_spheres", t_pair_equal_spheres},
        {"pair_hand_case", t_pair_hand_case},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
