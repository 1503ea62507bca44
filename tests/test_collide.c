/*
 * test_collide.c - unit tests of the rough inelastic collision rule (rgc_).
 *
 * Every invariant of docs/physics.md is checked on thousands of random
 * pre-collision states with random e in [0,1], beta in [-1,1] and
 * kappa in (0, 2/3]: linear and angular momentum (about an arbitrary fixed
 * point), the energy change against the closed formula, the restitution of
 * the normal and tangential contact velocity, and the energy-conserving and
 * smooth limits. Tolerances are relative to the natural scale of each
 * quantity, a few hundred ulps, so a wrong factor or sign fails by many
 * orders of magnitude.
 */
#include <math.h>
#include <stdint.h>

#include "collide.h"
#include "harness.h"
#include "rng.h"
#include "vec.h"

#define NSTATE 4000 /* random states per sweep */
#define EPS 2.220446049250313e-16

/* A random pre-collision state: two spheres at contact, i = j + d n. */
typedef struct {
    rg_material mat;
    rg_vec3 n;      /* unit vector from j to i */
    rg_vec3 ri, rj; /* centres, |ri - rj| = d */
    rg_vec3 vi, vj; /* velocities */
    rg_vec3 wi, wj; /* spins */
} pair_state;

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

/* Random parameters; about one draw in eight hits an end point exactly
 * (e = 0 or 1, beta = -1, 0 or 1, kappa = 2/3) so the limits are exercised
 * inside the sweep as well as in their own tests. */
static rg_material rand_material(rg_rng *g, double d)
{
    rg_material m;
    m.e = rgrng_uniform(g);
    m.beta = 2.0 * rgrng_uniform(g) - 1.0;
    m.kappa = (2.0 / 3.0) * (1.0 - rgrng_uniform(g)); /* (0, 2/3] */
    m.d = d;
    double u = rgrng_uniform(g);
    if (u < 0.03) m.e = 0.0;
    else if (u < 0.06) m.e = 1.0;
    u = rgrng_uniform(g);
    if (u < 0.03) m.beta = -1.0;
    else if (u < 0.06) m.beta = 1.0;
    else if (u < 0.08) m.beta = 0.0;
    if (rgrng_uniform(g) < 0.04) m.kappa = 2.0 / 3.0;
    if (rgrng_uniform(g) < 0.04) m.kappa = 0.0137; /* nearly a point mass */
    return m;
}

/* Centres anywhere, velocities and spins of mixed size; n flipped so that
 * the pair approaches (n.g < 0), as in a real collision. */
static pair_state rand_state(rg_rng *g, const rg_material *m)
{
    pair_state s;
    s.mat = *m;
    s.n = rand_unit(g);
    s.rj = rand_normal3(g, 7.31);
    double vs = 2.385 * exp(2.0 * rgrng_normal(g)); /* spans decades */
    s.vi = rand_normal3(g, vs);
    s.vj = rand_normal3(g, vs);
    double ws = 3.17 * vs / m->d * exp(rgrng_normal(g));
    s.wi = rand_normal3(g, ws);
    s.wj = rand_normal3(g, ws);
    rg_vec3 gg = rgc_contact_velocity(m, s.n, s.vi, s.vj, s.wi, s.wj);
    /* receding: exchange the two spheres' velocities and reverse both
     * spins, which maps g to -g with n unchanged */
    if (rgv_dot(s.n, gg) > 0.0) {
        rg_vec3 t = s.vi;
        s.vi = s.vj;
        s.vj = t;
        t = s.wi;
        s.wi = rgv_scale(s.wj, -1.0);
        s.wj = rgv_scale(t, -1.0);
    }
    s.ri = rgv_axpy(s.rj, m->d, s.n);
    return s;
}

static double inertia(const rg_material *m)
{
    return m->kappa * m->d * m->d / 4.0;
}

static double energy(const rg_material *m, rg_vec3 vi, rg_vec3 vj, rg_vec3 wi,
                     rg_vec3 wj)
{
    double I = inertia(m);
    return 0.5 * (rgv_norm2(vi) + rgv_norm2(vj)) +
           0.5 * I * (rgv_norm2(wi) + rgv_norm2(wj));
}

/* The contact velocity computed from first principles, independently of
 * rgc_contact_velocity: the surface point of i sits at -(d/2) n from its
 * centre, that of j at +(d/2) n; u = v + w x arm. */
static rg_vec3 surface_g(const rg_material *m, rg_vec3 n, rg_vec3 vi,
                         rg_vec3 vj, rg_vec3 wi, rg_vec3 wj)
{
    rg_vec3 arm_i = rgv_scale(n, -0.5 * m->d);
    rg_vec3 arm_j = rgv_scale(n, 0.5 * m->d);
    rg_vec3 ui = rgv_add(vi, rgv_cross(wi, arm_i));
    rg_vec3 uj = rgv_add(vj, rgv_cross(wj, arm_j));
    return rgv_sub(ui, uj);
}

/* docs/physics.md: dE = -(m/4)[(1-e^2)|g_n|^2 + kappa/(1+kappa)(1-beta^2)|g_t|^2] */
static double dE_formula(const rg_material *m, rg_vec3 n, rg_vec3 g)
{
    double gn = rgv_dot(n, g);
    rg_vec3 gt = rgv_axpy(g, -gn, n);
    return -0.25 * ((1.0 - m->e * m->e) * gn * gn +
                    m->kappa / (1.0 + m->kappa) * (1.0 - m->beta * m->beta) *
                        rgv_norm2(gt));
}

/* Velocity scale of a state: the largest of |v| and (d/2)|w|. */
static double vel_scale(const pair_state *s)
{
    double a = fmax(vnorm(s->vi), vnorm(s->vj));
    double b = 0.5 * s->mat.d * fmax(vnorm(s->wi), vnorm(s->wj));
    return fmax(a, b);
}

/* ---------------------------------------------------------------------- */

static void t_contact_velocity(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0001u);
    for (int k = 0; k < NSTATE; k++) {
        rg_material m = rand_material(&g, 1.0);
        pair_state s = rand_state(&g, &m);
        rg_vec3 a = rgc_contact_velocity(&m, s.n, s.vi, s.vj, s.wi, s.wj);
        rg_vec3 b = surface_g(&m, s.n, s.vi, s.vj, s.wi, s.wj);
        double tol = 64 * EPS * vel_scale(&s);
        CHECK(vnorm(rgv_sub(a, b)) <= tol, "state %d: |g - g_surface| = %g",
              k, vnorm(rgv_sub(a, b)));
        if (vnorm(rgv_sub(a, b)) > tol) break;
    }
    /* one hand-made case: pure spin of i about z, n = x: the contact point
     * of i is at -x/2, moving with w x (-x/2) = -(w/2) y */
    rg_material m = {0.731, 0.283, 0.4, 1.0};
    rg_vec3 z0 = rgv_make(0, 0, 0);
    rg_vec3 gg = rgc_contact_velocity(&m, rgv_make(1, 0, 0), z0, z0,
                                      rgv_make(0, 0, 2.385), z0);
    CHECK_NEAR(gg.x, 0.0, 0.0, "g.x");
    CHECK_NEAR(gg.y, -1.1925, 1e-15, "g.y");
    CHECK_NEAR(gg.z, 0.0, 0.0, "g.z");
}

/* Runs the momentum, angular-momentum and energy checks for diameter d. */
static void sweep_conservation(uint64_t seed, double d)
{
    rg_rng g;
    rgrng_seed(&g, seed);
    int bad_p = 0, bad_l = 0, bad_e = 0, bad_out = 0, bad_imp = 0;
    double worst_p = 0, worst_l = 0, worst_e = 0;
    for (int k = 0; k < NSTATE; k++) {
        rg_material m = rand_material(&g, d);
        pair_state s = rand_state(&g, &m);
        double I = inertia(&m);
        rg_vec3 P = rand_normal3(&g, 11.3); /* arbitrary fixed point */
        rg_vec3 g0 = surface_g(&m, s.n, s.vi, s.vj, s.wi, s.wj);

        rg_vec3 p0 = rgv_add(s.vi, s.vj);
        rg_vec3 L0 = rgv_add(
            rgv_add(rgv_cross(rgv_sub(s.ri, P), s.vi),
                    rgv_cross(rgv_sub(s.rj, P), s.vj)),
            rgv_scale(rgv_add(s.wi, s.wj), I));
        double E0 = energy(&m, s.vi, s.vj, s.wi, s.wj);

        rg_vec3 vi = s.vi, vj = s.vj, wi = s.wi, wj = s.wj;
        rg_collision out;
        rgc_collide(&m, s.n, &vi, &vj, &wi, &wj, &out);

        rg_vec3 p1 = rgv_add(vi, vj);
        rg_vec3 L1 = rgv_add(rgv_add(rgv_cross(rgv_sub(s.ri, P), vi),
                                     rgv_cross(rgv_sub(s.rj, P), vj)),
                             rgv_scale(rgv_add(wi, wj), I));
        double E1 = energy(&m, vi, vj, wi, wj);

        double vsc = vel_scale(&s);
        double rsc = fmax(vnorm(rgv_sub(s.ri, P)), vnorm(rgv_sub(s.rj, P)));
        double esc = E0 + vsc * vsc; /* energy scale of the state */

        double ep = vnorm(rgv_sub(p1, p0)) / vsc;
        double el = vnorm(rgv_sub(L1, L0)) / (vsc * (rsc + d));
        double dEf = dE_formula(&m, s.n, g0);
        double ee = fabs((E1 - E0) - dEf) / esc;
        worst_p = fmax(worst_p, ep);
        worst_l = fmax(worst_l, el);
        worst_e = fmax(worst_e, ee);
        if (ep > 64 * EPS) bad_p++;
        if (el > 256 * EPS) bad_l++;
        if (ee > 1e-12) bad_e++;
        /* the reported dE and n.g */
        if (fabs(out.dE - dEf) > 1e-13 * esc ||
            fabs(out.gn - rgv_dot(s.n, g0)) > 64 * EPS * vsc ||
            !(out.gn < 0.0) || !(out.dE <= 0.0))
            bad_out++;
        /* impulse = m (v_i' - v_i), and j received minus it */
        rg_vec3 di = rgv_sub(vi, s.vi), dj = rgv_sub(vj, s.vj);
        if (vnorm(rgv_sub(out.impulse, di)) > 16 * EPS * vsc ||
            vnorm(rgv_add(out.impulse, dj)) > 16 * EPS * vsc)
            bad_imp++;
    }
    CHECK(bad_p == 0, "d=%g: %d states break momentum (worst %g)", d, bad_p,
          worst_p);
    CHECK(bad_l == 0, "d=%g: %d states break angular momentum (worst %g)", d,
          bad_l, worst_l);
    CHECK(bad_e == 0, "d=%g: %d states break the dE formula (worst %g)", d,
          bad_e, worst_e);
    CHECK(bad_out == 0, "d=%g: %d states report wrong dE or gn", d, bad_out);
    CHECK(bad_imp == 0, "d=%g: %d states report a wrong impulse", d, bad_imp);
    fprintf(stderr, "  d=%g worst relative errors: p %.2g, L %.2g, E %.2g\n",
            d, worst_p, worst_l, worst_e);
}

static void t_conservation_d1(void) { sweep_conservation(0x5eed0002u, 1.0); }
static void t_conservation_d_other(void)
{
    sweep_conservation(0x5eed0003u, 1.7383);
}

/* n.g' = -e n.g and g_t' = -beta g_t, with g' from rgc_contact_velocity
 * and, independently, from the surface velocities. */
static void sweep_restitution(uint64_t seed, double d)
{
    rg_rng g;
    rgrng_seed(&g, seed);
    int bad_n = 0, bad_t = 0;
    double worst_n = 0, worst_t = 0;
    for (int k = 0; k < NSTATE; k++) {
        rg_material m = rand_material(&g, d);
        pair_state s = rand_state(&g, &m);
        rg_vec3 g0 = rgc_contact_velocity(&m, s.n, s.vi, s.vj, s.wi, s.wj);
        rg_vec3 vi = s.vi, vj = s.vj, wi = s.wi, wj = s.wj;
        rgc_collide(&m, s.n, &vi, &vj, &wi, &wj, NULL);
        rg_vec3 g1 = rgc_contact_velocity(&m, s.n, vi, vj, wi, wj);
        rg_vec3 g1s = surface_g(&m, s.n, vi, vj, wi, wj);
        double gn0 = rgv_dot(s.n, g0);
        rg_vec3 gt0 = rgv_axpy(g0, -gn0, s.n);
        double vsc = vel_scale(&s);
        for (int w = 0; w < 2; w++) {
            rg_vec3 gg = w ? g1s : g1;
            double gn1 = rgv_dot(s.n, gg);
            rg_vec3 gt1 = rgv_axpy(gg, -gn1, s.n);
            double en = fabs(gn1 + m.e * gn0) / vsc;
            double et = vnorm(rgv_axpy(gt1, m.beta, gt0)) / vsc;
            worst_n = fmax(worst_n, en);
            worst_t = fmax(worst_t, et);
            if (en > 256 * EPS) bad_n++;
            if (et > 256 * EPS) bad_t++;
        }
    }
    CHECK(bad_n == 0, "d=%g: %d states: n.g' != -e n.g (worst %g)", d, bad_n,
          worst_n);
    CHECK(bad_t == 0, "d=%g: %d states: g_t' != -beta g_t (worst %g)", d,
          bad_t, worst_t);
    fprintf(stderr, "  d=%g worst relative errors: n.g %.2g, g_t %.2g\n", d,
            worst_n, worst_t);
}

static void t_restitution_d1(void) { sweep_restitution(0x5eed0004u, 1.0); }
static void t_restitution_d_other(void)
{
    sweep_restitution(0x5eed0005u, 0.6121);
}

/* e = 1 and beta = +-1 conserve energy to round-off; the reported dE is 0. */
static void t_elastic_limits(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0006u);
    const double betas[2] = {1.0, -1.0};
    for (int b = 0; b < 2; b++) {
        int bad = 0;
        double worst = 0;
        for (int k = 0; k < NSTATE; k++) {
            rg_material m = rand_material(&g, 1.0);
            m.e = 1.0;
            m.beta = betas[b];
            pair_state s = rand_state(&g, &m);
            double E0 = energy(&m, s.vi, s.vj, s.wi, s.wj);
            rg_vec3 vi = s.vi, vj = s.vj, wi = s.wi, wj = s.wj;
            rg_collision out;
            rgc_collide(&m, s.n, &vi, &vj, &wi, &wj, &out);
            double E1 = energy(&m, vi, vj, wi, wj);
            double rel = fabs(E1 - E0) / E0;
            worst = fmax(worst, rel);
            if (rel > 64 * EPS || out.dE != 0.0) bad++;
        }
        CHECK(bad == 0, "beta=%g: %d states change the energy (worst %g)",
              betas[b], bad, worst);
    }
}

/* beta = -1 (smooth) leaves both spins bit-identical and changes only the
 * normal velocity component. */
static void t_smooth_spins_untouched(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0007u);
    int bad_w = 0, bad_t = 0;
    for (int k = 0; k < NSTATE; k++) {
        rg_material m = rand_material(&g, 1.0);
        m.beta = -1.0;
        pair_state s = rand_state(&g, &m);
        rg_vec3 vi = s.vi, vj = s.vj, wi = s.wi, wj = s.wj;
        rgc_collide(&m, s.n, &vi, &vj, &wi, &wj, NULL);
        if (memcmp(&wi, &s.wi, sizeof wi) != 0 ||
            memcmp(&wj, &s.wj, sizeof wj) != 0)
            bad_w++;
        /* the impulse is along n: tangential velocities are unchanged */
        rg_vec3 di = rgv_sub(vi, s.vi);
        rg_vec3 dit = rgv_axpy(di, -rgv_dot(di, s.n), s.n);
        if (vnorm(dit) > 16 * EPS * vel_scale(&s)) bad_t++;
    }
    CHECK(bad_w == 0, "%d smooth collisions changed a spin", bad_w);
    CHECK(bad_t == 0, "%d smooth collisions changed v_t", bad_t);
}

/* Hand-computed case: head-on normal collision, no spin, e = 0.6. With
 * g = (v_i - v_j) = (-3, 0, 0) along n = x, v_i' = v_i + 0.8*3 x. */
static void t_hand_case(void)
{
    rg_material m = {0.6, 0.35, 0.4, 1.0};
    rg_vec3 vi = rgv_make(-1.0, 0.0, 0.0), vj = rgv_make(2.0, 0.0, 0.0);
    rg_vec3 wi = rgv_make(0, 0, 0), wj = rgv_make(0, 0, 0);
    rg_collision out;
    rgc_collide(&m, rgv_make(1, 0, 0), &vi, &vj, &wi, &wj, &out);
    CHECK_NEAR(vi.x, 1.4, 1e-15, "v_i'.x");
    CHECK_NEAR(vj.x, -0.4, 1e-15, "v_j'.x");
    CHECK_NEAR(out.gn, -3.0, 0.0, "gn");
    CHECK_NEAR(out.dE, -0.25 * (1 - 0.36) * 9.0, 1e-15, "dE");
    CHECK(wi.x == 0 && wi.y == 0 && wi.z == 0, "spin appeared");

    /* Pure sliding, perfectly rough (beta = 1), kappa = 2/5: i slides with
     * v_i = (0, 1, 0) on resting j, n = x. g_t = y, eta_t = 0.4*2/2.8 = 2/7.
     * v_i' = (0, 5/7, 0), v_j' = (0, 2/7, 0), dw = (2 eta_t/kappa) n x g =
     * (10/7) z for both. g_t' = 5/7 - 2/7 + (1/2) x x (20/7 z) = -y. */
    rg_material r = {1.0, 1.0, 0.4, 1.0};
    vi = rgv_make(0, 1, 0);
    vj = rgv_make(0, 0, 0);
    wi = rgv_make(0, 0, 0);
    wj = rgv_make(0, 0, 0);
    rgc_collide(&r, rgv_make(1, 0, 0), &vi, &vj, &wi, &wj, &out);
    CHECK_NEAR(vi.y, 5.0 / 7.0, 1e-15, "v_i'.y");
    CHECK_NEAR(vj.y, 2.0 / 7.0, 1e-15, "v_j'.y");
    CHECK_NEAR(wi.z, 10.0 / 7.0, 1e-15, "w_i'.z");
    CHECK_NEAR(wj.z, 10.0 / 7.0, 1e-15, "w_j'.z");
    CHECK_NEAR(vi.x, 0.0, 0.0, "v_i'.x");
    CHECK_NEAR(out.dE, 0.0, 0.0, "dE");
}

/* out may be NULL and gives the same result as with out. */
static void t_null_out(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0008u);
    for (int k = 0; k < 100; k++) {
        rg_material m = rand_material(&g, 1.0);
        pair_state s = rand_state(&g, &m);
        rg_vec3 a[4] = {s.vi, s.vj, s.wi, s.wj};
        rg_vec3 b[4] = {s.vi, s.vj, s.wi, s.wj};
        rg_collision out;
        rgc_collide(&m, s.n, &a[0], &a[1], &a[2], &a[3], &out);
        rgc_collide(&m, s.n, &b[0], &b[1], &b[2], &b[3], NULL);
        CHECK(memcmp(a, b, sizeof a) == 0, "state %d differs with out NULL",
              k);
    }
}

/* docs/physics.md: at kappa = 2/5, theta/(theta+T) = 0, 0.182, 0.316, 0.5 at
 * beta = -1, 0, 0.5, 1. */
static void t_theta_theory(void)
{
    const double beta[4] = {-1.0, 0.0, 0.5, 1.0};
    const double want[4] = {0.0, 0.182, 0.316, 0.5};
    for (int k = 0; k < 4; k++) {
        double r = rgc_theta_over_T_theory(0.4, beta[k]);
        double frac = r / (1.0 + r);
        CHECK_NEAR(frac, want[k], 5e-4, "theta/(theta+T)");
    }
    /* the formula itself at a generic point */
    CHECK_NEAR(rgc_theta_over_T_theory(0.5813, 0.2731),
               0.5813 * 1.2731 / (1.0 + 2 * 0.5813 - 0.2731), 1e-15,
               "kappa(1+beta)/(1+2kappa-beta)");
}

static const rgt_case cases[] = {
    {"contact_velocity", t_contact_velocity},
    {"conservation_d1", t_conservation_d1},
    {"conservation_d_other", t_conservation_d_other},
    {"restitution_d1", t_restitution_d1},
    {"restitution_d_other", t_restitution_d_other},
    {"elastic_limits", t_elastic_limits},
    {"smooth_spins_untouched", t_smooth_spins_untouched},
    {"hand_case", t_hand_case},
    {"null_out", t_null_out},
    {"theta_theory", t_theta_theory},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
