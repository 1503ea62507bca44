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

/* ---------------------------------------------------------------------- */
/* Walton's rule (Coulomb friction)                                        */

/* A random friction coefficient: 0 now and then, else log-uniform over
 * 1e-3 .. 30, so that both branches occur often. */
static double rand_mu(rg_rng *g)
{
    if (rgrng_uniform(g) < 0.05) return 0.0;
    return 1e-3 * pow(3e4, rgrng_uniform(g));
}

/* The closed form of dE derived in collide.c, written here from g_n, g_t:
 * sticking, docs/physics.md's constant-beta formula with beta0; sliding,
 * -(1-e^2) gn^2 / 4 - mu (1+e) |gn| |gt| / 2 + mu^2 (1+e)^2 (1+k) gn^2 /
 * (4 k). */
static double dE_walton(const rg_material *m, double mu, int slid, double gn,
                        double gt)
{
    double e = m->e, k = m->kappa;
    if (!slid)
        return -0.25 * ((1 - e * e) * gn * gn +
                        k / (1 + k) * (1 - m->beta * m->beta) * gt * gt);
    return -0.25 * (1 - e * e) * gn * gn - 0.5 * mu * (1 + e) * fabs(gn) * gt +
           0.25 * mu * mu * (1 + e) * (1 + e) * (1 + k) / k * gn * gn;
}

/* Linear momentum, angular momentum about a fixed point and, for each sphere
 * alone, about the contact point (the impulse acts there: no torque); energy
 * never rises and changes by the closed form; J_n = -(1+e)/2 g_n; sliding:
 * |J_t| = mu |J_n| and J_t against g_t; sticking: g_t' = -beta0 g_t. */
static void t_walton_invariants(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0101u);
    int bad_p = 0, bad_l = 0, bad_lc = 0, bad_up = 0, bad_e = 0, bad_jn = 0,
        bad_slide = 0, bad_stick = 0, bad_parts = 0, nslid = 0, nstuck = 0;
    double worst_e = 0, worst_slide = 0;
    for (int k = 0; k < 4 * NSTATE; k++) {
        double d = k % 2 ? 1.0 : 0.8317;
        rg_material m = rand_material(&g, d);
        double mu = rand_mu(&g);
        pair_state s = rand_state(&g, &m);
        double I = inertia(&m);
        rg_vec3 P = rand_normal3(&g, 11.3);
        rg_vec3 rc = rgv_axpy(s.rj, 0.5 * d, s.n); /* the contact point */
        rg_vec3 g0 = surface_g(&m, s.n, s.vi, s.vj, s.wi, s.wj);
        double gn0 = rgv_dot(s.n, g0);
        rg_vec3 gt0 = rgv_axpy(g0, -gn0, s.n);
        rg_vec3 vi = s.vi, vj = s.vj, wi = s.wi, wj = s.wj;
        rg_collision out;
        rgc_collide_walton(&m, mu, s.n, &vi, &vj, &wi, &wj, &out);
        double vsc = vel_scale(&s);
        double rsc = fmax(vnorm(rgv_sub(s.ri, P)), vnorm(rgv_sub(s.rj, P)));
        double E0 = energy(&m, s.vi, s.vj, s.wi, s.wj);
        double E1 = energy(&m, vi, vj, wi, wj);
        double esc = E0 + vsc * vsc;

        if (vnorm(rgv_sub(rgv_add(vi, vj), rgv_add(s.vi, s.vj))) >
            64 * EPS * vsc)
            bad_p++;
        rg_vec3 L0 = rgv_add(rgv_add(rgv_cross(rgv_sub(s.ri, P), s.vi),
                                     rgv_cross(rgv_sub(s.rj, P), s.vj)),
                             rgv_scale(rgv_add(s.wi, s.wj), I));
        rg_vec3 L1 = rgv_add(rgv_add(rgv_cross(rgv_sub(s.ri, P), vi),
                                     rgv_cross(rgv_sub(s.rj, P), vj)),
                             rgv_scale(rgv_add(wi, wj), I));
        if (vnorm(rgv_sub(L1, L0)) > 256 * EPS * vsc * (rsc + d)) bad_l++;
        /* each sphere about the contact point */
        rg_vec3 Li0 = rgv_add(rgv_cross(rgv_sub(s.ri, rc), s.vi),
                              rgv_scale(s.wi, I));
        rg_vec3 Li1 = rgv_add(rgv_cross(rgv_sub(s.ri, rc), vi),
                              rgv_scale(wi, I));
        rg_vec3 Lj0 = rgv_add(rgv_cross(rgv_sub(s.rj, rc), s.vj),
                              rgv_scale(s.wj, I));
        rg_vec3 Lj1 = rgv_add(rgv_cross(rgv_sub(s.rj, rc), vj),
                              rgv_scale(wj, I));
        if (vnorm(rgv_sub(Li1, Li0)) > 256 * EPS * vsc * d ||
            vnorm(rgv_sub(Lj1, Lj0)) > 256 * EPS * vsc * d)
            bad_lc++;
        if (E1 - E0 > 1e-13 * esc) bad_up++;
        double dEf = dE_walton(&m, mu, out.slid, gn0, vnorm(gt0));
        double ee = fabs((E1 - E0) - dEf) / esc;
        worst_e = fmax(worst_e, ee);
        if (ee > 1e-12 || fabs(out.dE - dEf) > 1e-12 * esc) bad_e++;
        if (!(out.dE_n <= 0.0) || !(out.dE_t <= 1e-15 * esc) ||
            out.dE != out.dE_n + out.dE_t ||
            fabs(out.dE_n + 0.25 * (1 - m.e * m.e) * gn0 * gn0) >
                1e-13 * esc)
            bad_parts++;
        /* the impulse, split along n */
        rg_vec3 J = out.impulse;
        double Jn = rgv_dot(J, s.n);
        rg_vec3 Jt = rgv_axpy(J, -Jn, s.n);
        if (fabs(Jn + 0.5 * (1 + m.e) * gn0) > 64 * EPS * vsc) bad_jn++;
        if (out.slid) {
            nslid++;
            double want = mu * fabs(Jn);
            double gtn = vnorm(gt0);
            double err = fabs(vnorm(Jt) - want);
            /* against g_t: J_t + (|J_t| / |g_t|) g_t = 0; J_t is taken from
             * the impulse by a subtraction, so its round-off is that of
             * |J_n| (and of g_t, measured independently, amplified by
             * |J_t| / |g_t|) */
            double tj = vnorm(Jt);
            double dev = gtn > 0.0
                             ? vnorm(rgv_axpy(Jt, tj / gtn, gt0))
                             : tj;
            double tol = 64 * EPS * (want + fabs(Jn));
            worst_slide = fmax(worst_slide, err / (want + fabs(Jn)));
            if (err > tol ||
                dev > 256 * EPS * (fabs(Jn) + tj * vsc / fmax(gtn, 1e-300)))
                bad_slide++;
            if (mu > 0.0 && gtn > 0.0 &&
                !(m.kappa * (1 + m.beta) / (2 * (1 + m.kappa)) * gtn >=
                  mu * fabs(Jn) * (1 - 1e-12)))
                bad_slide++; /* it must not slide below the threshold */
        } else {
            nstuck++;
            rg_vec3 g1 = surface_g(&m, s.n, vi, vj, wi, wj);
            rg_vec3 gt1 = rgv_axpy(g1, -rgv_dot(s.n, g1), s.n);
            if (vnorm(rgv_axpy(gt1, m.beta, gt0)) > 256 * EPS * vsc ||
                vnorm(Jt) > mu * fabs(Jn) * (1 + 1e-12))
                bad_stick++;
        }
    }
    CHECK(bad_p == 0, "%d states break momentum", bad_p);
    CHECK(bad_l == 0, "%d states break angular momentum about P", bad_l);
    CHECK(bad_lc == 0, "%d states break angular momentum about the contact",
          bad_lc);
    CHECK(bad_up == 0, "%d states gain energy", bad_up);
    CHECK(bad_e == 0, "%d states break the closed-form dE (worst %g)", bad_e,
          worst_e);
    CHECK(bad_parts == 0, "%d states report wrong dE_n / dE_t", bad_parts);
    CHECK(bad_jn == 0, "%d states have J_n != -(1+e)/2 g_n", bad_jn);
    CHECK(bad_slide == 0, "%d sliding states break |J_t| = mu |J_n| or its "
                          "direction (worst %g)",
          bad_slide, worst_slide);
    CHECK(bad_stick == 0, "%d sticking states break g_t' = -beta0 g_t",
          bad_stick);
    CHECK(nslid > 1000 && nstuck > 1000, "branches: %d slid, %d stuck",
          nslid, nstuck);
    fprintf(stderr, "  %d slid, %d stuck; worst dE %.2g, |J_t| %.2g\n", nslid,
            nstuck, worst_e, worst_slide);
}

/* At the threshold mu* = |J_t*| / |J_n| the branches meet: mu just above
 * sticks, just below slides, and velocities, spins and dE agree to the
 * relative distance of the two mu. */
static void t_walton_continuity(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0102u);
    int bad = 0, bad_branch = 0, n = 0;
    double worst = 0;
    for (int k = 0; k < NSTATE; k++) {
        rg_material m = rand_material(&g, 1.0);
        if (m.beta == -1.0) m.beta = 0.3127; /* no tangential impulse at all */
        pair_state s = rand_state(&g, &m);
        rg_vec3 g0 = surface_g(&m, s.n, s.vi, s.vj, s.wi, s.wj);
        double gn = rgv_dot(s.n, g0);
        double gt = vnorm(rgv_axpy(g0, -gn, s.n));
        double eta0 = m.kappa * (1 + m.beta) / (2 * (1 + m.kappa));
        double jn = 0.5 * (1 + m.e) * fabs(gn);
        if (!(jn > 1e-8 * vel_scale(&s)) || !(gt > 1e-8 * vel_scale(&s)))
            continue;
        double mus = eta0 * gt / jn, h = 1e-9;
        rg_vec3 a[4] = {s.vi, s.vj, s.wi, s.wj}, b[4] = {s.vi, s.vj, s.wi, s.wj};
        rg_collision oa, ob;
        rgc_collide_walton(&m, mus * (1 + h), s.n, &a[0], &a[1], &a[2], &a[3],
                           &oa);
        rgc_collide_walton(&m, mus * (1 - h), s.n, &b[0], &b[1], &b[2], &b[3],
                           &ob);
        n++;
        if (oa.slid != 0 || ob.slid != 1) bad_branch++;
        double vsc = vel_scale(&s), dmax = 0;
        for (int q = 0; q < 4; q++) {
            double sc = q < 2 ? 1.0 : 0.5 * m.d;
            dmax = fmax(dmax, sc * vnorm(rgv_sub(a[q], b[q])) / vsc);
        }
        double de = fabs(oa.dE - ob.dE) / (vsc * vsc);
        worst = fmax(worst, fmax(dmax, de));
        if (dmax > 10 * h || de > 10 * h) bad++;
    }
    CHECK(n > NSTATE / 2, "only %d usable states", n);
    CHECK(bad_branch == 0, "%d states: wrong branch next to the threshold",
          bad_branch);
    CHECK(bad == 0, "%d states jump at the threshold (worst %g)", bad, worst);
    fprintf(stderr, "  %d states, worst jump %.2g (mu step 2e-9)\n", n, worst);
}

/* mu = inf is the constant-beta rule bit for bit (record included); a huge
 * finite mu sticks and runs the same arithmetic, the same bits too. */
static void t_walton_inf_is_constant_beta(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0103u);
    int bad_inf = 0, bad_big = 0;
    for (int k = 0; k < NSTATE; k++) {
        rg_material m = rand_material(&g, k % 3 ? 1.0 : 1.4142);
        pair_state s = rand_state(&g, &m);
        rg_vec3 a[4] = {s.vi, s.vj, s.wi, s.wj}, b[4] = {s.vi, s.vj, s.wi, s.wj},
                c[4] = {s.vi, s.vj, s.wi, s.wj};
        rg_collision oa, ob, oc;
        memset(&oa, 0, sizeof oa);
        memset(&ob, 0, sizeof ob);
        memset(&oc, 0, sizeof oc);
        rgc_collide(&m, s.n, &a[0], &a[1], &a[2], &a[3], &oa);
        rgc_collide_walton(&m, HUGE_VAL, s.n, &b[0], &b[1], &b[2], &b[3], &ob);
        rgc_collide_walton(&m, 1e250, s.n, &c[0], &c[1], &c[2], &c[3], &oc);
        if (memcmp(a, b, sizeof a) != 0 || memcmp(&oa, &ob, sizeof oa) != 0)
            bad_inf++;
        if (memcmp(a, c, sizeof a) != 0 || oc.slid != 0 ||
            memcmp(&oa.impulse, &oc.impulse, sizeof oa.impulse) != 0 ||
            oa.dE != oc.dE)
            bad_big++;
    }
    CHECK(bad_inf == 0, "%d states: mu = inf differs from constant beta",
          bad_inf);
    CHECK(bad_big == 0, "%d states: mu = 1e250 differs from constant beta",
          bad_big);
}

/* mu = 0: smooth spheres whatever beta0; spins keep their bits, v_t is
 * unchanged and every contact counts as sliding. */
static void t_walton_mu0(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x5eed0104u);
    int bad_w = 0, bad_t = 0, bad_s = 0, bad_e = 0;
    for (int k = 0; k < NSTATE; k++) {
        rg_material m = rand_material(&g, 1.0);
        pair_state s = rand_state(&g, &m);
        rg_vec3 vi = s.vi, vj = s.vj, wi = s.wi, wj = s.wj;
        rg_collision out;
        rgc_collide_walton(&m, 0.0, s.n, &vi, &vj, &wi, &wj, &out);
        if (memcmp(&wi, &s.wi, sizeof wi) != 0 ||
            memcmp(&wj, &s.wj, sizeof wj) != 0)
            bad_w++;
        rg_vec3 di = rgv_sub(vi, s.vi);
        rg_vec3 dit = rgv_axpy(di, -rgv_dot(di, s.n), s.n);
        if (vnorm(dit) > 16 * EPS * vel_scale(&s)) bad_t++;
        if (out.slid != 1) bad_s++;
        if (out.dE_t != 0.0) bad_e++;
    }
    CHECK(bad_w == 0, "%d frictionless collisions changed a spin", bad_w);
    CHECK(bad_t == 0, "%d frictionless collisions changed v_t", bad_t);
    CHECK(bad_s == 0, "%d frictionless collisions did not count as sliding",
          bad_s);
    CHECK(bad_e == 0, "%d frictionless collisions report dE_t != 0", bad_e);
}

/* Hand-computed sliding case: n = x, v_i = (-1, 1, 0), j at rest, no spin,
 * e 0.5, beta0 0.4, kappa 0.4, mu 0.1. g_n = -1, g_t = y; |J_n| = 0.75,
 * |J_t*| = eta0 = 0.2 > 0.075: slides with J_t = -0.075 y;
 * v_i' = (-0.25, 0.925, 0), v_j' = (-0.75, 0.075, 0), dw = (2 0.075 / 0.4) z;
 * dE_n = -0.1875, dE_t = -0.075 (1 - 0.075 * 3.5) = -0.0553125. */
static void t_walton_hand_case(void)
{
    rg_material m = {0.5, 0.4, 0.4, 1.0};
    rg_vec3 vi = rgv_make(-1, 1, 0), vj = rgv_make(0, 0, 0);
    rg_vec3 wi = rgv_make(0, 0, 0), wj = rgv_make(0, 0, 0);
    rg_collision out;
    rgc_collide_walton(&m, 0.1, rgv_make(1, 0, 0), &vi, &vj, &wi, &wj, &out);
    CHECK(out.slid == 1, "did not slide");
    CHECK_NEAR(vi.x, -0.25, 1e-15, "v_i'.x");
    CHECK_NEAR(vi.y, 0.925, 1e-15, "v_i'.y");
    CHECK_NEAR(vj.x, -0.75, 1e-15, "v_j'.x");
    CHECK_NEAR(vj.y, 0.075, 1e-15, "v_j'.y");
    CHECK_NEAR(wi.z, 0.375, 1e-15, "w_i'.z");
    CHECK_NEAR(wj.z, 0.375, 1e-15, "w_j'.z");
    CHECK_NEAR(out.dE_n, -0.1875, 1e-16, "dE_n");
    CHECK_NEAR(out.dE_t, -0.0553125, 1e-16, "dE_t");
    /* the same contact at mu 0.5 sticks: J_t = -0.2 y */
    vi = rgv_make(-1, 1, 0), vj = rgv_make(0, 0, 0);
    wi = rgv_make(0, 0, 0), wj = rgv_make(0, 0, 0);
    rgc_collide_walton(&m, 0.5, rgv_make(1, 0, 0), &vi, &vj, &wi, &wj, &out);
    CHECK(out.slid == 0, "slid at mu 0.5");
    CHECK_NEAR(vi.y, 0.8, 1e-15, "v_i'.y sticking");
    CHECK_NEAR(out.dE_t, -0.25 * (0.4 / 1.4) * (1 - 0.16), 1e-16,
               "dE_t sticking");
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
    {"walton_invariants", t_walton_invariants},
    {"walton_continuity", t_walton_continuity},
    {"walton_inf_is_constant_beta", t_walton_inf_is_constant_beta},
    {"walton_mu0", t_walton_mu0},
    {"walton_hand_case", t_walton_hand_case},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
