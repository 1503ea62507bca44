/*
 * test_mixture.c - mixtures: spheres of several sizes and masses.
 *
 * The general pair rule (rgc_collide_pair) on random masses, diameters,
 * kappas, e, beta and mu: linear momentum, angular momentum about a fixed
 * point, dE <= 0 against its closed form, n.g' = -e n.g and, sticking,
 * g_t' = -beta g_t (sliding: |J_t| = mu |J_n|); for equal unit spheres it is
 * the monodisperse rule to round-off. Tolerances are a few hundred ulps of
 * each quantity's own scale.
 *
 * The engine with species: an all-pairs reference written from physics.md
 * (contact at (d_i + d_j)/2 over every periodic and Lees-Edwards image)
 * finds each next collision of the engine's state, re-synchronised before
 * every collision, and must agree on pair and time, and on the velocities
 * after it (rgc_collide_pair with the image velocity); the invariant
 * checker on dense binary states up to phi 0.5; one species given as a
 * table is the monodisperse engine bit for bit.
 *
 * Physics: equipartition of elastic mixtures (smooth, and perfectly rough
 * with the spins); the pressure of an elastic 1:2 binary from the virial
 * against the BMCSL equation of state (0.5 %); momentum and energy over a
 * whole mixed run; the free-cooling temperature ratio of smooth inelastic
 * binaries against Garzo & Dufty's homogeneous cooling state, computed
 * here from their equations (2 %).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "collide.h"
#include "harness.h"
#include "rng.h"
#include "sim.h"
#include "vec.h"

#define NSTATE 20000
#define EPS 2.220446049250313e-16
#ifndef PCPP
#define PCPP 600.0 /* collisions per particle of a pressure measurement */
#endif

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

/* ------------------------------------------------------------------ */
/* the engine with species                                             */

/* a binary mixture: fraction x of species 0 (d 1, m 1), the rest d2, m2 */
static void binary(rg_mixture *m, const rg_params *p, double x, double d2,
                   double m2)
{
    rgs_mixture_init(m, 2, p);
    m->sp[0].fraction = x;
    m->sp[1].fraction = 1.0 - x;
    m->sp[1].diameter = d2;
    m->sp[1].mass = m2;
}

static rg_sim *make_mix(rg_params *p, const rg_mixture *m)
{
    p->mix = m;
    rg_sim *s = NULL;
    char err[256] = "";
    rg_status st = rgs_create(p, &s, err, sizeof err);
    CHECK(st == RG_OK, "rgs_create: %s", err);
    return st == RG_OK ? s : NULL;
}

typedef struct {
    int i, j, k; /* pair, y image of j (-1, 0, 1) */
    double t;    /* time to contact */
    rg_vec3 n;   /* from j's image to i at contact */
} hit;

/* earliest contact of (i, j) at distance sig over all images, from public
 * positions r, lab velocities v, offset delta; 1 if any */
static int ref_pair(int i, int j, const rg_vec3 *r, const rg_vec3 *v,
                    double L, double shear, double delta, double sig, hit *h)
{
    int found = 0;
    for (int k = -1; k <= 1; k++) {
        rg_vec3 dr0 = rgv_sub(r[i], r[j]);
        dr0.x -= k * delta;
        dr0.y -= k * L;
        rg_vec3 dv = rgv_sub(v[i], v[j]);
        dv.x -= k * shear * L;
        double sx0 = -L * round(dr0.x / L), sz0 = -L * round(dr0.z / L);
        for (int a = -1; a <= 1; a++)
            for (int c = -1; c <= 1; c++) {
                rg_vec3 dr = rgv_make(dr0.x + sx0 + a * L, dr0.y,
                                      dr0.z + sz0 + c * L);
                double b = rgv_dot(dr, dv);
                if (b >= 0.0) continue;
                double cc = rgv_norm2(dr) - sig * sig, t;
                if (cc <= 0.0)
                    t = 0.0;
                else {
                    double D = b * b - rgv_norm2(dv) * cc;
                    if (D < 0.0) continue;
                    t = cc / (-b + sqrt(D));
                }
                if (!found || t < h->t) {
                    found = 1;
                    h->i = i, h->j = j, h->k = k, h->t = t;
                    rg_vec3 rc = rgv_axpy(dr, t, dv);
                    h->n = rgv_scale(rc, 1.0 / vnorm(rc));
                }
            }
    }
    return found;
}

static void stepwise_mix(rg_params *p, const rg_mixture *m, int ncoll)
{
    rg_sim *s = make_mix(p, m);
    if (!s) return;
    int N = p->N, bad = 0, nacross = 0, nunequal = 0;
    double L = rgs_L(s);
    rg_vec3 *r = calloc((size_t)N, sizeof *r), *v = calloc((size_t)N, sizeof *v),
            *w = calloc((size_t)N, sizeof *w);
    rg_vec3 *v1 = calloc((size_t)N, sizeof *v1), *w1 = calloc((size_t)N, sizeof *w1);
    for (int c = 0; c < ncoll && !bad; c++) {
        rgs_state(s, r, v, w);
        double t0 = rgs_time(s), delta = rgs_shear_offset(s);
        hit best = {-1, -1, 0, INFINITY, {0, 0, 0}};
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++) {
                hit h;
                double sig = 0.5 * (rgs_diameter(s, i) + rgs_diameter(s, j));
                if (ref_pair(i, j, r, v, L, p->shear, delta, sig, &h) &&
                    h.t < best.t)
                    best = h;
            }
        rg_event ev;
        rg_status st = RG_OK;
        int got = 0;
        for (long q = 0; q < 1000000 && !got; q++) {
            st = rgs_step(s, &ev);
            if (st != RG_OK) break;
            got = ev.kind == RG_EV_COLLISION;
        }
        if (!got || best.i < 0) {
            CHECK(0, "collision %d: engine %d (status %d), reference %d", c,
                  got, (int)st, best.i >= 0);
            bad = 1;
            break;
        }
        int same = (ev.i == best.i && ev.j == best.j) ||
                   (ev.i == best.j && ev.j == best.i);
        double tref = t0 + best.t;
        if (!same || fabs(ev.t - tref) > 1e-9 * fmax(1.0, fabs(tref))) {
            CHECK(0, "collision %d: engine {%d,%d} at %.17g, reference "
                     "{%d,%d} at %.17g",
                  c, ev.i, ev.j, ev.t, best.i, best.j, tref);
            bad = 1;
            break;
        }
        if (ev.image != 0) nacross++;
        int a = ev.i, b = ev.j;
        if (rgs_species(s, a) != rgs_species(s, b)) nunequal++;
        double sig = 0.5 * (rgs_diameter(s, a) + rgs_diameter(s, b));
        CHECK(fabs(vnorm(ev.rij) - sig) <= 1e-9 * sig,
              "collision %d: |rij| %.17g, contact distance %.17g", c,
              vnorm(ev.rij), sig);
        /* the velocities after: the general rule on the reference's state */
        if (best.i != a) { /* the reference's pair in the engine's order */
            best.i = a, best.j = b, best.k = -best.k;
            best.n = rgv_scale(best.n, -1.0);
        }
        rg_vec3 vi = v[a], vj = v[b], wi = w[a], wj = w[b];
        vj.x += best.k * p->shear * L;
        int sa = rgs_species(s, a), sb = rgs_species(s, b);
        rg_body ba = {m->sp[sa].mass, m->sp[sa].diameter, m->sp[sa].kappa},
                bb = {m->sp[sb].mass, m->sp[sb].diameter, m->sp[sb].kappa};
        rgc_collide_pair(&m->pair[sa][sb], &ba, &bb, best.n, &vi, &vj, &wi,
                         &wj, NULL);
        vj.x -= best.k * p->shear * L;
        /* a particle that left through the sheared boundary since t0 has
         * changed its lab velocity by -+ shear L */
        double ya = r[a].y + v[a].y * best.t, yb = r[b].y + v[b].y * best.t;
        vi.x -= floor((ya + 0.5 * L) / L) * p->shear * L;
        vj.x -= floor((yb + 0.5 * L) / L) * p->shear * L;
        rgs_state(s, NULL, v1, w1);
        double scale = 1.0 + vnorm(v[a]) + vnorm(v[b]) + vnorm(w[a]) + vnorm(w[b]) +
                       p->shear * L;
        double dv = fmax(fmax(vnorm(rgv_sub(v1[a], vi)), vnorm(rgv_sub(v1[b], vj))),
                         fmax(vnorm(rgv_sub(w1[a], wi)), vnorm(rgv_sub(w1[b], wj))));
        if (dv > 1e-8 * scale) {
            CHECK(0, "collision %d {%d,%d}: velocities after differ by %g", c,
                  a, b, dv);
            bad = 1;
        }
    }
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "checker: %s", msg);
    fprintf(stderr, "  %d collisions, %d across the boundary, %d unequal\n",
            ncoll, nacross, nunequal);
    CHECK(bad || nunequal > ncoll / 5, "unequal pairs exercised: %d", nunequal);
    free(r), free(v), free(w), free(v1), free(w1);
    rgs_destroy(s);
}

static void t_engine_brute_binary(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 150, p.phi = 0.2, p.e = 0.8, p.beta = 0.3, p.shear = 0.0,
    p.seed = 11;
    rg_mixture m;
    binary(&m, &p, 0.5, 2.0, 8.0);
    m.pair[0][1].e = m.pair[1][0].e = 0.6;
    stepwise_mix(&p, &m, 400);
}

static void t_engine_brute_binary_shear(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 150, p.phi = 0.15, p.e = 0.9, p.beta = 0.0, p.shear = 1.0,
    p.seed = 12;
    rg_mixture m;
    binary(&m, &p, 0.7, 2.0, 3.0);
    m.pair[1][1].mu = 0.2;
    stepwise_mix(&p, &m, 400);
}

/* three species, one smaller than the unit, dilute (many crossings and
 * window shifts between collisions) and sheared fast */
static void t_engine_brute_three(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 120, p.phi = 0.05, p.e = 0.95, p.beta = -0.4, p.shear = 2.385,
    p.seed = 13;
    rg_mixture m;
    rgs_mixture_init(&m, 3, &p);
    m.sp[0].fraction = 0.5, m.sp[1].fraction = 0.3, m.sp[2].fraction = 0.2;
    m.sp[1].diameter = 0.6, m.sp[1].mass = 0.3, m.sp[1].kappa = 0.25;
    m.sp[2].diameter = 2.3, m.sp[2].mass = 5.0, m.sp[2].kappa = 2.0 / 3.0;
    m.pair[1][2].mu = m.pair[2][1].mu = 0.5;
    m.pair[0][2].beta = m.pair[2][0].beta = 0.9;
    stepwise_mix(&p, &m, 300);
}

/* dense binary states (1:2 diameters, equal numbers) up to phi 0.5: the
 * initial state and a run of a few collisions per particle pass the
 * checker; the cells are at least the large diameter wide */
static void t_engine_dense_binary(void)
{
    static const double phis[] = {0.3, 0.4, 0.5};
    for (int k = 0; k < 3; k++) {
        rg_params p;
        rgs_params_default(&p);
        p.N = 2000, p.phi = phis[k], p.e = 1.0, p.beta = -1.0, p.shear = 0.0;
        rg_mixture m;
        binary(&m, &p, 0.5, 2.0, 8.0);
        rg_sim *s = make_mix(&p, &m);
        if (!s) continue;
        char msg[256];
        CHECK(rgs_check(s, msg, sizeof msg) == 0, "phi %g start: %s", phis[k],
              msg);
        CHECK(rgs_L(s) / rgs_cells_per_side(s) >= 2.0, "cells %g wide",
              rgs_L(s) / rgs_cells_per_side(s));
        for (long q = 0; q < 20000 && rgs_collisions(s) < 3 * 2000; q++)
            if (rgs_step(s, NULL) != RG_OK) break;
        CHECK(rgs_collisions(s) >= 3 * 2000, "phi %g: %llu collisions",
              phis[k], (unsigned long long)rgs_collisions(s));
        CHECK(rgs_check(s, msg, sizeof msg) == 0, "phi %g after: %s", phis[k],
              msg);
        rgs_destroy(s);
    }
}

/* other number fractions at phi 0.5 (the lattice does not fit them): the
 * growth from small sizes; the state passes the checker and runs */
static void t_engine_dense_growth(void)
{
    static const double xs[] = {0.8, 0.2};
    for (int k = 0; k < 2; k++) {
        rg_params p;
        rgs_params_default(&p);
        p.N = 1000, p.phi = 0.5, p.e = 1.0, p.beta = -1.0, p.shear = 0.0;
        rg_mixture m;
        binary(&m, &p, xs[k], 2.0, 8.0);
        rg_sim *s = make_mix(&p, &m);
        if (!s) continue;
        char msg[256];
        CHECK(rgs_check(s, msg, sizeof msg) == 0, "x %g start: %s", xs[k], msg);
        for (long q = 0; q < 20000 && rgs_collisions(s) < 3 * 1000; q++)
            if (rgs_step(s, NULL) != RG_OK) break;
        CHECK(rgs_collisions(s) >= 3 * 1000 && rgs_check(s, msg, sizeof msg) == 0,
              "x %g: %llu collisions, %s", xs[k],
              (unsigned long long)rgs_collisions(s), msg);
        rgs_destroy(s);
    }
}

/* one species given as a table (d 1, m 1) is the one-species engine, bit
 * for bit; a real mixture is refused with a clear message when inconsistent */
static void t_engine_one_species_table(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 400, p.phi = 0.1, p.beta = 0.3, p.mu = 0.4;
    rg_sim *a = NULL, *b = NULL;
    char err[256];
    CHECK(rgs_create(&p, &a, err, sizeof err) == RG_OK, "%s", err);
    rg_params q = p;
    q.e = 0.1, q.beta = 0.0, q.kappa = 0.2, q.mu = HUGE_VAL; /* overridden */
    rg_mixture m;
    rgs_mixture_init(&m, 1, &p);
    q.mix = &m;
    CHECK(rgs_create(&q, &b, err, sizeof err) == RG_OK, "%s", err);
    if (!a || !b) return;
    CHECK(rgs_mixture(b) == NULL, "a one-species table runs monodisperse");
    int same = 1;
    for (int k = 0; k < 20000 && same; k++) {
        rg_event ea, eb;
        rgs_step(a, &ea);
        rgs_step(b, &eb);
        same = ea.t == eb.t && ea.i == eb.i && ea.j == eb.j &&
               ea.kind == eb.kind &&
               (ea.kind != RG_EV_COLLISION || ea.dE == eb.dE);
    }
    CHECK(same, "the event streams part");
    rgs_destroy(a);
    rgs_destroy(b);
    /* refusals */
    rg_mixture bad;
    binary(&bad, &p, 0.5, 2.0, 8.0);
    bad.sp[0].fraction = 0.6;
    q = p;
    q.mix = &bad;
    CHECK(rgs_params_check(&q, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "fractions"),
          "fractions that do not add up: %s", err);
    binary(&bad, &p, 0.5, 2.0, 8.0);
    bad.pair[0][1].e = 0.5;
    CHECK(rgs_params_check(&q, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "symmetric"),
          "an asymmetric table: %s", err);
    binary(&bad, &p, 0.5, 2.0, 8.0);
    bad.sp[0].diameter = 2.0;
    CHECK(rgs_params_check(&q, err, sizeof err) == RG_ERR_PARAM,
          "species 0 not the unit: %s", err);
}

/* the species are kept by public id across the re-sorting of slots and a
 * raw state round trip; a state restored goes on bit for bit */
static void t_engine_species_kept(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000, p.phi = 0.3, p.shear = 1.0;
    rg_mixture m;
    binary(&m, &p, 0.5, 2.0, 8.0);
    rg_sim *s = make_mix(&p, &m);
    if (!s) return;
    for (long q = 0; q < 200000; q++) rgs_step(s, NULL);
    int ok = 1;
    for (int i = 0; i < p.N; i++) ok &= rgs_species(s, i) == (i < 500 ? 0 : 1);
    CHECK(ok, "species by public id after re-sorting");
    size_t n = rgs_raw_size(s);
    void *buf = malloc(n);
    rgs_raw_write(s, buf);
    rg_vec3 *r = calloc((size_t)p.N, sizeof *r), *v = calloc((size_t)p.N, sizeof *v),
            *w = calloc((size_t)p.N, sizeof *w);
    rgs_state(s, r, v, w);
    rg_sim *t = NULL;
    char err[256];
    /* a state made for the same parameters, then the blob */
    CHECK(rgs_create(&p, &t, err, sizeof err) == RG_OK, "%s", err);
    if (t) CHECK(rgs_raw_read(t, buf, n, err, sizeof err) == RG_OK, "%s", err);
    int same = t != NULL;
    for (int k = 0; k < 50000 && same; k++) {
        rg_event ea, eb;
        rgs_step(s, &ea);
        rgs_step(t, &eb);
        same = ea.t == eb.t && ea.i == eb.i && ea.j == eb.j &&
               ea.kind == eb.kind &&
               (ea.kind != RG_EV_COLLISION || ea.dE == eb.dE);
    }
    CHECK(same, "the restored state parts from the original");
    free(buf), free(r), free(v), free(w);
    rgs_destroy(s);
    rgs_destroy(t);
}

/* ------------------------------------------------------------------ */
/* physics of mixtures                                                 */

/* translational and rotational temperature of species a: sum m v^2 / (3
 * N_a) and sum I w^2 / (3 N_a) (no flow: the lab velocities are peculiar) */
static void species_T(const rg_sim *s, const rg_vec3 *v, const rg_vec3 *w,
                      int a, double *T, double *theta)
{
    double st = 0.0, sr = 0.0;
    int n = 0;
    for (int i = 0; i < rgs_N(s); i++) {
        if (rgs_species(s, i) != a) continue;
        st += rgs_mass(s, i) * rgv_norm2(v[i]);
        sr += rgs_inertia(s, i) * rgv_norm2(w[i]);
        n++;
    }
    *T = st / (3.0 * n);
    *theta = sr / (3.0 * n);
}

/* an engine from p's random state, with species 1 given f times the
 * velocities and spins (so it starts f^2 hotter), momentum re-centred */
static rg_sim *make_unequal(rg_params *p, const rg_mixture *m, double f)
{
    rg_sim *s0 = make_mix(p, m);
    if (!s0) return NULL;
    int N = p->N;
    rg_vec3 *r = calloc((size_t)N, sizeof *r), *v = calloc((size_t)N, sizeof *v),
            *w = calloc((size_t)N, sizeof *w);
    rgs_state(s0, r, v, w);
    rg_vec3 P = {0, 0, 0};
    double M = 0.0;
    for (int i = 0; i < N; i++) {
        if (rgs_species(s0, i) == 1) {
            v[i] = rgv_scale(v[i], f);
            w[i] = rgv_scale(w[i], f);
        }
        P = rgv_axpy(P, rgs_mass(s0, i), v[i]);
        M += rgs_mass(s0, i);
    }
    for (int i = 0; i < N; i++) v[i] = rgv_axpy(v[i], -1.0 / M, P);
    rgs_destroy(s0);
    rg_sim *s = NULL;
    char err[256];
    CHECK(rgs_create_state(p, r, v, w, &s, err, sizeof err) == RG_OK, "%s",
          err);
    free(r), free(v), free(w);
    return s;
}

/* Elastic mixtures share one temperature (equipartition is exact in
 * equilibrium): started with the large spheres four times hotter, a 1:2
 * (masses 1:8) binary mixture relaxes to T_0 = T_1; perfectly rough
 * (beta = 1, energy conserved) the spins join in, theta_a = T_a too. */
static void equipartition(double beta, int rough)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000, p.phi = 0.2, p.e = 1.0, p.beta = beta, p.shear = 0.0,
    p.seed = 21;
    rg_mixture m;
    binary(&m, &p, 0.5, 2.0, 8.0);
    rg_sim *s = make_unequal(&p, &m, 2.0);
    if (!s) return;
    int N = p.N;
    rg_vec3 *v = calloc((size_t)N, sizeof *v), *w = calloc((size_t)N, sizeof *w);
    double sum[4] = {0, 0, 0, 0};
    int ns = 0;
    /* 30 collisions per particle to relax, then 2000 samples 0.5 apart */
    uint64_t next = 15 * (uint64_t)N;
    rgs_state(s, NULL, v, w);
    double T0[2], th0[2];
    species_T(s, v, w, 0, &T0[0], &th0[0]);
    species_T(s, v, w, 1, &T0[1], &th0[1]);
    while (ns < 2000) {
        if (rgs_step(s, NULL) != RG_OK) break;
        if (rgs_collisions(s) < next) continue;
        next += (uint64_t)N / 4;
        rgs_state(s, NULL, v, w);
        double T, th;
        species_T(s, v, w, 0, &T, &th);
        sum[0] += T, sum[1] += th;
        species_T(s, v, w, 1, &T, &th);
        sum[2] += T, sum[3] += th;
        ns++;
    }
    double T_0 = sum[0] / ns, T_1 = sum[2] / ns, th_0 = sum[1] / ns,
           th_1 = sum[3] / ns;
    fprintf(stderr,
            "  beta %g: start T_1/T_0 %.3f; relaxed T_0 %.4f T_1 %.4f "
            "(ratio %.4f), theta_0 %.4f theta_1 %.4f\n",
            beta, T0[1] / T0[0], T_0, T_1, T_1 / T_0, th_0, th_1);
    CHECK(T0[1] / T0[0] > 3.0, "the start is unequal: %g", T0[1] / T0[0]);
    CHECK(fabs(T_1 / T_0 - 1.0) < 0.015, "T_1 / T_0 = %.4f", T_1 / T_0);
    if (rough) {
        CHECK(fabs(th_0 / T_0 - 1.0) < 0.03, "theta_0 / T_0 = %.4f",
              th_0 / T_0);
        CHECK(fabs(th_1 / T_0 - 1.0) < 0.03, "theta_1 / T_0 = %.4f",
              th_1 / T_0);
    }
    free(v), free(w);
    rgs_destroy(s);
}

static void t_phys_equipartition_smooth(void) { equipartition(-1.0, 0); }
static void t_phys_equipartition_rough(void) { equipartition(1.0, 1); }

/* BMCSL: P / (kT) = (6/pi) [xi0/(1-xi3) + 3 xi1 xi2/(1-xi3)^2 +
 * (3 - xi3) xi2^3/(1-xi3)^3], xi_k = (pi/6) sum_s n_s d_s^k (physics.md;
 * Boublik 1970, Mansoori et al. 1971) */
static double bmcsl_Z(int ns, const double *n, const double *d)
{
    double xi[4] = {0, 0, 0, 0}, ntot = 0.0;
    for (int a = 0; a < ns; a++) {
        double dk = 1.0;
        for (int k = 0; k < 4; k++, dk *= d[a]) xi[k] += (M_PI / 6.0) * n[a] * dk;
        ntot += n[a];
    }
    double y = 1.0 - xi[3];
    double P = (6.0 / M_PI) * (xi[0] / y + 3.0 * xi[1] * xi[2] / (y * y) +
                               (3.0 - xi[3]) * xi[2] * xi[2] * xi[2] / (y * y * y));
    return P / ntot;
}

/* The pressure of an elastic smooth binary mixture (diameters 1:2, masses
 * 1:8, equal numbers) from the collisional virial, Z = 1 + sum r_ij.J_ij /
 * (3 N T dt), against BMCSL within 0.5 %. */
static void pressure(double phi, uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 2000, p.phi = phi, p.e = 1.0, p.beta = -1.0, p.shear = 0.0,
    p.seed = seed;
    rg_mixture m;
    binary(&m, &p, 0.5, 2.0, 8.0);
    rg_sim *s = make_mix(&p, &m);
    if (!s) return;
    int N = p.N;
    rg_vec3 *v = calloc((size_t)N, sizeof *v);
    rgs_state(s, NULL, v, NULL);
    double K = 0.0;
    for (int i = 0; i < N; i++) K += 0.5 * rgs_mass(s, i) * rgv_norm2(v[i]);
    double T = 2.0 * K / (3.0 * N); /* constant: elastic, smooth */
    /* melt the lattice and relax: 40 collisions per particle */
    while (rgs_collisions(s) < 20 * (uint64_t)N)
        if (rgs_step(s, NULL) != RG_OK) break;
    double t0 = rgs_time(s), vir = 0.0;
    uint64_t c0 = rgs_collisions(s), ncoll = (uint64_t)(PCPP * N / 2);
    rg_event ev;
    while (rgs_collisions(s) - c0 < ncoll) {
        if (rgs_step(s, &ev) != RG_OK) break;
        if (ev.kind == RG_EV_COLLISION) vir += rgv_dot(ev.rij, ev.impulse);
    }
    double dt = rgs_time(s) - t0;
    double Z = 1.0 + vir / (3.0 * N * T * dt);
    double L = rgs_L(s), V = L * L * L;
    double n[2] = {0.5 * N / V, 0.5 * N / V}, d[2] = {1.0, 2.0};
    double Zt = bmcsl_Z(2, n, d);
    rgs_state(s, NULL, v, NULL);
    double K1 = 0.0;
    for (int i = 0; i < N; i++) K1 += 0.5 * rgs_mass(s, i) * rgv_norm2(v[i]);
    fprintf(stderr, "  phi %g: Z %.5f, BMCSL %.5f (%+.3f %%), %llu collisions\n",
            phi, Z, Zt, 100.0 * (Z / Zt - 1.0),
            (unsigned long long)(rgs_collisions(s) - c0));
    CHECK(fabs(K1 / K - 1.0) < 1e-9, "energy drifted by %g", K1 / K - 1.0);
    CHECK(fabs(Z / Zt - 1.0) < 0.005, "Z %.5f against BMCSL %.5f", Z, Zt);
    free(v);
    rgs_destroy(s);
}

static void t_phys_pressure_bmcsl_02(void) { pressure(0.2, 31); }
static void t_phys_pressure_bmcsl_04(void) { pressure(0.4, 32); }

/* A whole mixed run, inelastic and rough, friction on one pair, three
 * species, no shear: the total momentum sum m v stays what it was, and the
 * kinetic energy lost equals the sum of the events' dE, to round-off. */
static void t_phys_run_invariants(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1500, p.phi = 0.25, p.e = 0.85, p.beta = 0.4, p.shear = 0.0,
    p.seed = 41;
    rg_mixture m;
    rgs_mixture_init(&m, 3, &p);
    m.sp[0].fraction = 0.5, m.sp[1].fraction = 0.25, m.sp[2].fraction = 0.25;
    m.sp[1].diameter = 1.7, m.sp[1].mass = 4.9, m.sp[1].kappa = 0.3;
    m.sp[2].diameter = 0.6, m.sp[2].mass = 0.2, m.sp[2].kappa = 0.55;
    m.pair[1][2].mu = m.pair[2][1].mu = 0.15;
    m.pair[0][1].e = m.pair[1][0].e = 0.7;
    rg_sim *s = make_mix(&p, &m);
    if (!s) return;
    int N = p.N;
    rg_vec3 *v = calloc((size_t)N, sizeof *v), *w = calloc((size_t)N, sizeof *w);
    rgs_state(s, NULL, v, w);
    rg_vec3 P0 = {0, 0, 0};
    double E0 = 0.0, pscale = 0.0;
    for (int i = 0; i < N; i++) {
        P0 = rgv_axpy(P0, rgs_mass(s, i), v[i]);
        pscale += rgs_mass(s, i) * vnorm(v[i]);
        E0 += 0.5 * (rgs_mass(s, i) * rgv_norm2(v[i]) +
                     rgs_inertia(s, i) * rgv_norm2(w[i]));
    }
    double sum_dE = 0.0;
    rg_event ev;
    uint64_t nslid = 0;
    while (rgs_collisions(s) < 40 * (uint64_t)N / 2) {
        if (rgs_step(s, &ev) != RG_OK) break;
        if (ev.kind == RG_EV_COLLISION) sum_dE += ev.dE, nslid += (uint64_t)ev.slid;
    }
    rgs_state(s, NULL, v, w);
    rg_vec3 P1 = {0, 0, 0};
    double E1 = 0.0;
    for (int i = 0; i < N; i++) {
        P1 = rgv_axpy(P1, rgs_mass(s, i), v[i]);
        E1 += 0.5 * (rgs_mass(s, i) * rgv_norm2(v[i]) +
                     rgs_inertia(s, i) * rgv_norm2(w[i]));
    }
    fprintf(stderr, "  E %.6g -> %.6g, sum dE %.6g (rel. mismatch %.2g), |dP| "
                    "%.2g of %.3g, %llu slid\n",
            E0, E1, sum_dE, (E1 - E0 - sum_dE) / E0, vnorm(rgv_sub(P1, P0)),
            pscale, (unsigned long long)nslid);
    CHECK(vnorm(rgv_sub(P1, P0)) < 1e-10 * pscale, "momentum moved by %g",
          vnorm(rgv_sub(P1, P0)));
    CHECK(fabs(E1 - E0 - sum_dE) < 1e-9 * E0, "energy balance off by %g",
          E1 - E0 - sum_dE);
    CHECK(E1 < 0.5 * E0, "the gas cooled: %g -> %g", E0, E1);
    CHECK(nslid > 0, "some contacts slid");
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "checker: %s", msg);
    free(v), free(w);
    rgs_destroy(s);
}

/* ------------------------------------------------------------------ */
/* free cooling of a smooth inelastic binary mixture (Garzo & Dufty)   */

/* Enskog contact values of the pair correlation from BMCSL (Boublik 1970,
 * Grundke & Henderson 1972): chi_ab = 1/(1-xi3) + (3/2) xi2 D/(1-xi3)^2 +
 * (1/2) xi2^2 D^2/(1-xi3)^3 with D = d_a d_b / d_ab, d_ab = (d_a+d_b)/2. */
static double chi_bmcsl(const double *n, const double *d, int a, int b)
{
    double xi2 = (M_PI / 6.0) * (n[0] * d[0] * d[0] + n[1] * d[1] * d[1]);
    double xi3 = (M_PI / 6.0) * (n[0] * d[0] * d[0] * d[0] +
                                 n[1] * d[1] * d[1] * d[1]);
    double y = 1.0 - xi3, D = d[a] * d[b] / (0.5 * (d[a] + d[b]));
    return 1.0 / y + 1.5 * xi2 * D / (y * y) +
           0.5 * xi2 * xi2 * D * D / (y * y * y);
}

/* Partial cooling rate zeta_a of species a (dT_a/dt = -zeta_a T_a) for
 * Maxwellians at T[a], smooth spheres (Garzo & Dufty, PRE 60, 5706 (1999),
 * their leading Sonine approximation, d = 3):
 *   zeta_a = sum_b (8/3) sqrt(2 pi) n_b chi_ab d_ab^2 mu_ba (1+e_ab)
 *            sqrt(T_a/m_a + T_b/m_b)
 *            [1 - (mu_ba/2)(1+e_ab)(1 + m_a T_b / (m_b T_a))],
 * mu_ba = m_b/(m_a+m_b); for one species (1/3)(1-e^2) nu of physics.md. */
static double gd_zeta(int a, const double *n, const double *d, const double *m,
                      double e[2][2], const double *T)
{
    double z = 0.0;
    for (int b = 0; b < 2; b++) {
        double dab = 0.5 * (d[a] + d[b]), mu = m[b] / (m[a] + m[b]);
        double s = sqrt(T[a] / m[a] + T[b] / m[b]);
        z += (8.0 / 3.0) * sqrt(2.0 * M_PI) * n[b] * chi_bmcsl(n, d, a, b) *
             dab * dab * mu * (1.0 + e[a][b]) * s *
             (1.0 - 0.5 * mu * (1.0 + e[a][b]) *
                        (1.0 + m[a] * T[b] / (m[b] * T[a])));
    }
    return z;
}

/* The homogeneous cooling state has zeta_0 = zeta_1: the ratio T_1/T_0
 * solved by bisection (zeta_0 - zeta_1 changes sign once). */
static double gd_ratio(const double *n, const double *d, const double *m,
                       double e[2][2])
{
    double lo = 1e-3, hi = 1e3;
    for (int it = 0; it < 200; it++) {
        double g = sqrt(lo * hi), T[2] = {1.0, g};
        double f = gd_zeta(0, n, d, m, e, T) - gd_zeta(1, n, d, m, e, T);
        /* a hotter species 1 cools faster: f < 0 above the root */
        if (f > 0.0) lo = g;
        else hi = g;
    }
    return sqrt(lo * hi);
}

/* Free cooling of a smooth inelastic binary mixture: after the initial
 * transient the partial temperatures decay at one rate, T_1/T_0 constant
 * and not 1; measured over 15 .. 75 collisions per particle (before the
 * gas clusters) against gd_ratio. */
static void cooling_ratio(double d1, double m1, double x0, double e,
                          double phi, uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 4000, p.phi = phi, p.e = e, p.beta = -1.0, p.shear = 0.0,
    p.seed = seed;
    rg_mixture mx;
    binary(&mx, &p, x0, d1, m1);
    rg_sim *s = make_mix(&p, &mx);
    if (!s) return;
    int N = p.N;
    double L = rgs_L(s), V = L * L * L;
    double n[2] = {x0 * N / V, (1.0 - x0) * N / V}, d[2] = {1.0, d1},
           m[2] = {1.0, m1}, ee[2][2] = {{e, e}, {e, e}};
    double theory = gd_ratio(n, d, m, ee);
    rg_vec3 *v = calloc((size_t)N, sizeof *v), *w = calloc((size_t)N, sizeof *w);
    double sum = 0.0;
    int ns = 0;
    uint64_t next = 15 * (uint64_t)N / 2;
    while (rgs_collisions(s) < 75 * (uint64_t)N / 2) {
        if (rgs_step(s, NULL) != RG_OK) break;
        if (rgs_collisions(s) < next) continue;
        next += (uint64_t)N / 4;
        rgs_state(s, NULL, v, w);
        double T0, T1, th;
        species_T(s, v, w, 0, &T0, &th);
        species_T(s, v, w, 1, &T1, &th);
        sum += T1 / T0;
        ns++;
        if (T0 < 1e-4) rgs_rescale(s, 100.0); /* keep the scales near 1 */
    }
    double ratio = sum / ns;
    fprintf(stderr,
            "  d %g m %g x0 %g e %g phi %g: T_1/T_0 %.4f, Garzo-Dufty %.4f "
            "(%+.2f %%)\n",
            d1, m1, x0, e, phi, ratio, theory, 100.0 * (ratio / theory - 1.0));
    CHECK(fabs(ratio / theory - 1.0) < 0.02, "T_1/T_0 %.4f, theory %.4f",
          ratio, theory);
    free(v), free(w);
    rgs_destroy(s);
}

/* the theory's limits: equal spheres share T; one species gives Haff's
 * cooling rate of physics.md */
static void t_phys_gd_limits(void)
{
    double n[2] = {0.01, 0.02}, d[2] = {1.0, 1.0}, m[2] = {1.0, 1.0},
           e[2][2] = {{0.8, 0.8}, {0.8, 0.8}};
    CHECK_NEAR(gd_ratio(n, d, m, e), 1.0, 1e-9, "equal spheres");
    double T[2] = {2.0, 2.0}, nn[2] = {0.03, 0.0};
    double chi = chi_bmcsl(nn, d, 0, 0);
    double zeta0 = (1.0 - 0.64) / 3.0 * 4.0 * chi * 0.03 * sqrt(M_PI * 2.0);
    CHECK_NEAR(gd_zeta(0, nn, d, m, e, T), zeta0, 1e-12, "Haff's zeta0");
}

static void t_phys_cooling_binary_12(void) { cooling_ratio(2.0, 8.0, 0.5, 0.9, 0.05, 51); }
static void t_phys_cooling_mass4(void) { cooling_ratio(1.0, 4.0, 0.5, 0.8, 0.05, 52); }

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"pair_invariants", t_pair_invariants},
        {"pair_equal_spheres", t_pair_equal_spheres},
        {"pair_hand_case", t_pair_hand_case},
        {"engine_brute_binary", t_engine_brute_binary},
        {"engine_brute_binary_shear", t_engine_brute_binary_shear},
        {"engine_brute_three", t_engine_brute_three},
        {"engine_dense_binary", t_engine_dense_binary},
        {"engine_dense_growth", t_engine_dense_growth},
        {"engine_one_species_table", t_engine_one_species_table},
        {"engine_species_kept", t_engine_species_kept},
        {"phys_equipartition_smooth", t_phys_equipartition_smooth},
        {"phys_equipartition_rough", t_phys_equipartition_rough},
        {"phys_pressure_bmcsl_02", t_phys_pressure_bmcsl_02},
        {"phys_pressure_bmcsl_04", t_phys_pressure_bmcsl_04},
        {"phys_run_invariants", t_phys_run_invariants},
        {"phys_gd_limits", t_phys_gd_limits},
        {"phys_cooling_binary_12", t_phys_cooling_binary_12},
        {"phys_cooling_mass4", t_phys_cooling_mass4},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
