/*
 * test_walls.c - walls and gravity in the engine (docs/walls.md).
 *
 * The wall rule against the invariants of a sphere meeting an infinitely
 * heavy plane (the restitutions of the contact velocity, the angular
 * momentum about the contact point, the energy split, the wall's work);
 * the thermal wall's draw against the moments of the Maxwellian flux;
 * whole runs against mechanics and equilibrium statistical mechanics:
 * elastic smooth spheres under gravity between flat elastic walls conserve
 * kinetic plus potential energy to round-off, the walls' mean force
 * balances the weight N m g (momentum), the dilute column is barometric
 * with the contact density n(0) T = N m g / A (contact theorem), and so is
 * each species of a binary mixture with its own mass; thermal
 * walls at one temperature bring the gas to it; a saved state's future is
 * the uninterrupted one bit for bit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "rng.h"
#include "sim.h"
#include "wall.h"

static rg_vec3 rand_vec(rg_rng *g, double s)
{
    return rgv_make(s * rgrng_normal(g), s * rgrng_normal(g),
                    s * rgrng_normal(g));
}

/* the contact-point velocity relative to the wall */
static rg_vec3 contact_g(const rg_body *b, rg_vec3 n, rg_vec3 V, rg_vec3 v,
                         rg_vec3 w)
{
    return rgv_add(rgv_sub(v, V), rgv_scale(rgv_cross(n, w), 0.5 * b->d));
}

/* Random flat-wall collisions: n.g' = -e n.g, g_t' = -beta g_t (sticking)
 * or |J_t| = mu |J_n| (sliding), angular momentum about the contact point
 * unchanged, dE = dE_n + dE_t + J.V (what the moving wall works). */
static void wall_rule(void)
{
    rg_rng g;
    rgrng_seed(&g, 7);
    int nslid = 0, nstick = 0;
    for (int k = 0; k < 4000; k++) {
        rg_body b = {0.5 + rgrng_uniform(&g), 0.5 + rgrng_uniform(&g),
                     0.05 + 0.6 * rgrng_uniform(&g)};
        rg_contact law = {rgrng_uniform(&g), 2.0 * rgrng_uniform(&g) - 1.0,
                          k % 2 ? HUGE_VAL : 0.5 * rgrng_uniform(&g)};
        rg_vec3 n = rgv_make(0, k % 3 ? 1.0 : -1.0, 0);
        rg_vec3 V = rgv_make(rgrng_normal(&g), 0, rgrng_normal(&g));
        rg_vec3 v = rand_vec(&g, 1.0), w = rand_vec(&g, 2.0);
        /* approaching the wall */
        if (rgv_dot(n, contact_g(&b, n, V, v, w)) > 0.0) v = rgv_axpy(v, -2.0 * rgv_dot(n, v), n);
        rg_vec3 g0 = contact_g(&b, n, V, v, w);
        double gn0 = rgv_dot(n, g0);
        if (!(gn0 < 0.0)) continue;
        double I = 0.25 * b.kappa * b.m * b.d * b.d;
        rg_vec3 arm = rgv_scale(n, 0.5 * b.d); /* centre minus contact */
        rg_vec3 L0 = rgv_add(rgv_scale(w, I), rgv_scale(rgv_cross(arm, v), b.m));
        double E0 = rgwl_energy(&b, v, w);
        rg_collision out;
        rg_vec3 v1 = v, w1 = w;
        rgwl_flat(&law, &b, n, V, &v1, &w1, &out);
        rg_vec3 g1 = contact_g(&b, n, V, v1, w1);
        double gn1 = rgv_dot(n, g1);
        rg_vec3 gt0 = rgv_axpy(g0, -gn0, n), gt1 = rgv_axpy(g1, -gn1, n);
        double s = 1.0 + sqrt(rgv_norm2(g0));
        CHECK(fabs(gn1 + law.e * gn0) < 1e-12 * s, "n.g' %g vs %g", gn1,
              -law.e * gn0);
        rg_vec3 L1 = rgv_add(rgv_scale(w1, I), rgv_scale(rgv_cross(arm, v1), b.m));
        CHECK(sqrt(rgv_norm2(rgv_sub(L1, L0))) < 1e-12 * (1.0 + sqrt(rgv_norm2(L0))) * 10,
              "angular momentum about the contact point changed by %g",
              sqrt(rgv_norm2(rgv_sub(L1, L0))));
        rg_vec3 J = rgv_scale(rgv_sub(v1, v), b.m);
        CHECK(sqrt(rgv_norm2(rgv_sub(J, out.impulse))) < 1e-12 * s * 10,
              "impulse %g", sqrt(rgv_norm2(rgv_sub(J, out.impulse))));
        double Jn = rgv_dot(n, J);
        rg_vec3 Jt = rgv_axpy(J, -Jn, n);
        if (out.slid) {
            nslid++;
            CHECK(fabs(sqrt(rgv_norm2(Jt)) - law.mu * fabs(Jn)) < 1e-12 * s * 10,
                  "sliding |J_t| %g vs mu |J_n| %g", sqrt(rgv_norm2(Jt)),
                  law.mu * fabs(Jn));
        } else {
            nstick++;
            CHECK(sqrt(rgv_norm2(rgv_axpy(gt1, law.beta, gt0))) < 1e-11 * s,
                  "g_t' + beta g_t = %g", sqrt(rgv_norm2(rgv_axpy(gt1, law.beta, gt0))));
        }
        double E1 = rgwl_energy(&b, v1, w1);
        CHECK(fabs(E1 - E0 - out.dE) < 1e-12 * (1.0 + E0) * 10, "dE %g vs %g",
              out.dE, E1 - E0);
        CHECK(fabs(out.dE - (out.dE_n + out.dE_t + rgv_dot(J, V))) <
                  1e-11 * (1.0 + E0),
              "dE %g vs dissipation + work %g", out.dE,
              out.dE_n + out.dE_t + rgv_dot(J, V));
        CHECK(out.dE_n <= 0.0 && out.dE_t <= 1e-15 * (1.0 + E0),
              "dissipation of a sign: %g %g", out.dE_n, out.dE_t);
    }
    CHECK(nslid > 200 && nstick > 200, "both branches: %d slid, %d stuck",
          nslid, nstick);
}

/* The thermal wall's draws: <u_n> = sqrt(pi T / 2m), <u_n^2> = 2 T / m of
 * the flux; tangential and spin components of variance T/m and T/I. */
static void thermal_draw(void)
{
    rg_rng g;
    rgrng_seed(&g, 11);
    rg_body b = {2.0, 1.0, 0.4};
    double T = 1.7, I = 0.25 * b.kappa * b.m;
    rg_vec3 n = rgv_make(0, -1, 0), V = rgv_make(0.3, 0, 0);
    int M = 200000;
    double su = 0, su2 = 0, st2 = 0, sw2 = 0, stx = 0;
    for (int k = 0; k < M; k++) {
        rg_vec3 v = rgv_make(0, 1, 0), w = rgv_make(0, 0, 0);
        rg_collision out;
        rgwl_thermal(T, &b, n, V, &g, &v, &w, &out);
        double un = rgv_dot(n, v);
        CHECK(un > 0.0, "leaves the wall: u_n %g", un);
        if (!(un > 0.0)) return;
        su += un;
        su2 += un * un;
        stx += v.x - V.x;
        st2 += (v.x - V.x) * (v.x - V.x) + v.z * v.z;
        sw2 += rgv_norm2(w);
    }
    double mu = su / M, mu2 = su2 / M;
    CHECK_NEAR(mu, sqrt(M_PI * T / (2.0 * b.m)), 4.0 * sqrt(T / b.m / M),
               "<u_n>");
    CHECK_NEAR(mu2, 2.0 * T / b.m, 4.0 * 2.0 * T / b.m / sqrt(M), "<u_n^2>");
    CHECK_NEAR(stx / M, 0.0, 4.0 * sqrt(T / b.m / M), "<u_x - V>");
    CHECK_NEAR(st2 / (2.0 * M), T / b.m, 4.0 * sqrt(2.0 / (2.0 * M)) * T / b.m,
               "<u_t^2>");
    CHECK_NEAR(sw2 / (3.0 * M), T / I, 4.0 * sqrt(2.0 / (3.0 * M)) * T / I,
               "<w^2>");
}

/* A new engine for p (NULL after a failed check). */
static rg_sim *make_sim(const rg_params *p)
{
    rg_sim *s = NULL;
    char err[256];
    CHECK(rgs_create(p, &s, err, sizeof err) == RG_OK, "%s", err);
    return s;
}

static rg_params walled(int N, double phi, int kind, double g, uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = N;
    p.phi = phi;
    p.shear = 0.0;
    p.seed = seed;
    p.walls = kind;
    p.gravity = g;
    return p;
}

/* kinetic (translation and spin) plus potential energy; heights above the
 * floor at y = -L/2 */
static double total_energy(const rg_sim *s, rg_vec3 *r, rg_vec3 *v,
                           rg_vec3 *w, double g, double kappa)
{
    int N = rgs_N(s);
    rgs_state(s, r, v, w);
    double E = 0.0, h = 0.5 * rgs_L(s);
    for (int i = 0; i < N; i++)
        E += 0.5 * rgv_norm2(v[i]) + 0.125 * kappa * rgv_norm2(w[i]) +
             g * (r[i].y + h);
    return E;
}

/* Elastic smooth spheres, flat elastic walls, gravity: energy with the
 * potential conserved; every particle between the walls (rgs_check);
 * the walls' impulse per unit time balances the weight. */
static void gravity_energy(void)
{
    rg_params p = walled(400, 0.05, RG_WALLS_FLAT, 0.3, 3);
    p.e = 1.0;
    p.beta = -1.0;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    double E0 = total_energy(s, r, v, w, p.gravity, p.kappa), Emax = 0.0;
    double Jy = 0.0, t0 = rgs_time(s);
    rg_vec3 P0 = rgv_make(0, 0, 0);
    for (int i = 0; i < N; i++) P0 = rgv_add(P0, v[i]);
    rg_event ev;
    uint64_t nw = 0;
    double LY = rgs_LY(s), y0 = rgs_floor_y(s), worst = 0.0;
    for (int k = 0; k < 400000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "step %d: %s", k, rgs_error(s));
        if (ev.kind == RG_EV_WALL) {
            Jy += ev.impulse.y;
            nw++;
            /* the sphere touches the wall it met */
            if (nw % 16 == 0) {
                rgs_state(s, r, v, w);
                double h = r[ev.i].y - y0;
                double gap = ev.image == 0 ? h - 0.5 : LY - 0.5 - h;
                if (fabs(gap) > worst) worst = fabs(gap);
            }
            CHECK(fabs(ev.dE) < 1e-12 * (1.0 + fabs(ev.gn) * fabs(ev.gn)), "an elastic wall changed the energy by %g", ev.dE);
        }
        if (k % 50000 == 49999) {
            char msg[256];
            CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s", msg);
            double E = total_energy(s, r, v, w, p.gravity, p.kappa);
            if (fabs(E - E0) > Emax) Emax = fabs(E - E0);
            rgs_rebase(s);
        }
    }
    CHECK(Emax < 1e-10 * E0, "energy drifted by %g of %g", Emax, E0);
    CHECK(worst < 1e-9, "a wall contact %g away from the wall", worst);
    CHECK(nw > 5000, "%llu wall collisions", (unsigned long long)nw);
    /* momentum balance: the walls' impulse less the weight's equals the
     * change of the total momentum */
    rgs_state(s, r, v, w);
    rg_vec3 P1 = rgv_make(0, 0, 0);
    for (int i = 0; i < N; i++) P1 = rgv_add(P1, v[i]);
    double T = rgs_time(s) - t0;
    double bal = Jy - N * p.gravity * T - (P1.y - P0.y);
    CHECK(fabs(bal) < 1e-9 * N * p.gravity * T,
          "impulse %g - weight %g - dP %g = %g", Jy, N * p.gravity * T,
          P1.y - P0.y, bal);
    CHECK(fabs(Jy / (N * p.gravity * T) - 1.0) < 0.02,
          "mean force over the weight: %g", Jy / (N * p.gravity * T));
    free(r);
    rgs_destroy(s);
}

/* A dilute elastic column: heights barometric, n(y) = n(0) exp(-m g y /
 * T), with n(0) T = N m g / A at the floor (contact theorem). Measured
 * from states every few collisions per particle. */
static void barometric(void)
{
    double g = 0.1;
    rg_params p = walled(1000, 0.005, RG_WALLS_FLAT, g, 5);
    p.e = 1.0;
    p.beta = -1.0;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    double L = rgs_L(s), LY = rgs_LY(s);
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    enum { NB = 8 };
    double hist[NB] = {0}, T = 0.0;
    int nsamp = 0;
    rg_event ev;
    for (int k = 0; k < 60; k++) {
        uint64_t c0 = rgs_collisions(s);
        while (rgs_collisions(s) < c0 + (uint64_t)N)
            CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        rgs_rebase(s);
        if (k < 20) continue; /* settle from the uniform start */
        rgs_state(s, r, v, w);
        double K = 0.0;
        for (int i = 0; i < N; i++) {
            K += rgv_norm2(v[i]);
            double y = r[i].y + 0.5 * L - 0.5; /* centre above its lowest */
            int b = (int)(y / ((LY - 1.0) / NB));
            if (b >= 0 && b < NB) hist[b] += 1.0;
        }
        T += K / (3.0 * N);
        nsamp++;
    }
    T /= nsamp;
    /* the barometric law over [0, LY - 1] of the centre's height */
    double H = LY - 1.0, dh = H / NB, lam = g / T;
    double Z = (1.0 - exp(-lam * H)) / lam, chi2 = 0.0;
    for (int b = 0; b < NB; b++) {
        double want = nsamp * N * (exp(-lam * b * dh) - exp(-lam * (b + 1) * dh)) / lam / Z;
        /* states a few collisions apart are correlated: a generous
         * variance, ten times Poisson's */
        chi2 += (hist[b] - want) * (hist[b] - want) / (10.0 * want);
    }
    CHECK(chi2 < 3.0 * NB, "barometric profile: chi2 %g over %d bins", chi2, NB);
    /* contact density: n(0) = N lam / (A (1 - exp(-lam H))) against N g /
     * (A T) from the first bin's */
    double n0 = hist[0] / (nsamp * L * L * dh) * lam * dh / (1.0 - exp(-lam * dh));
    CHECK(fabs(n0 * T / (N * g / (L * L)) - 1.0) < 0.06,
          "n(0) T / (N m g / A) = %g", n0 * T / (N * g / (L * L)));
    CHECK(lam * H > 1.0, "the column is not flat: m g H / T = %g", lam * H);
    free(r);
    rgs_destroy(s);
}

/* A dilute elastic binary mixture under gravity (species 1 of diameter
 * 1.4 and mass 3): each species' heights barometric with its own mass,
 * n_a(y) ~ exp(-m_a g y / T), over the heights its centres can reach,
 * [d_a/2, LY - d_a/2]; the mean height above the lowest against
 * 1/lam - H / (exp(lam H) - 1), lam = m_a g / T, H = LY - d_a. Every wall
 * contact has the sphere's centre its own radius from the wall. */
static void barometric_mixture(void)
{
    double g = 0.03, d1 = 1.4, m1 = 3.0;
    rg_params p = walled(600, 0.001, RG_WALLS_FLAT, g, 9);
    p.e = 1.0;
    p.beta = -1.0;
    rg_mixture m;
    rgs_mixture_init(&m, 2, &p);
    m.sp[0].fraction = 0.5;
    m.sp[1].fraction = 0.5;
    m.sp[1].diameter = d1;
    m.sp[1].mass = m1;
    p.mix = &m;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    double LY = rgs_LY(s), y0 = rgs_floor_y(s);
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    double hsum[2] = {0}, cnt[2] = {0}, T = 0.0, worst = 0.0, M = 0.0;
    double Jy = 0.0, P0 = 0.0, t0 = 0.0;
    int nsamp = 0;
    uint64_t nw = 0;
    rg_event ev;
    for (int i = 0; i < N; i++) M += rgs_mass(s, i);
    for (int k = 0; k < 150; k++) {
        if (k == 50) { /* the momentum balance from here on */
            rgs_state(s, r, v, w);
            for (int i = 0; i < N; i++) P0 += rgs_mass(s, i) * v[i].y;
            t0 = rgs_time(s);
        }
        uint64_t c0 = rgs_collisions(s);
        while (rgs_collisions(s) < c0 + (uint64_t)N) {
            if (rgs_step(s, &ev) != RG_OK) {
                CHECK(0, "%s", rgs_error(s));
                goto done;
            }
            if (ev.kind != RG_EV_WALL) continue;
            if (k >= 50) Jy += ev.impulse.y;
            if (++nw % 16 == 0) {
                double a = 0.5 * rgs_diameter(s, ev.i);
                rgs_state(s, r, v, w);
                double h = r[ev.i].y - y0;
                double gap = ev.image == 0 ? h - a : LY - a - h;
                gap = fmax(fabs(gap), fabs(fabs(ev.rij.y) - a));
                if (gap > worst) worst = gap;
            }
        }
        rgs_rebase(s);
        if (k < 50) continue; /* settle from the uniform start */
        rgs_state(s, r, v, w);
        double K = 0.0;
        for (int i = 0; i < N; i++) {
            int a = rgs_species(s, i);
            K += rgs_mass(s, i) * rgv_norm2(v[i]);
            hsum[a] += r[i].y - y0 - 0.5 * rgs_diameter(s, i);
            cnt[a] += 1.0;
        }
        T += K / (3.0 * N);
        nsamp++;
    }
    T /= nsamp;
    for (int a = 0; a < 2; a++) {
        double ma = a ? m1 : 1.0, H = LY - (a ? d1 : 1.0), lam = ma * g / T;
        double want = 1.0 / lam - H / expm1(lam * H), got = hsum[a] / cnt[a];
        printf("  species %d (m %g): mean height %.4f, barometric %.4f "
               "(m g H / T = %.2f)\n", a, ma, got, want, lam * H);
        CHECK(fabs(got / want - 1.0) < 0.02,
              "species %d: mean height %g against %g", a, got, want);
    }
    /* the walls' impulse less the weight's is the momentum's change */
    rgs_state(s, r, v, w);
    double P1 = 0.0, dt = rgs_time(s) - t0;
    for (int i = 0; i < N; i++) P1 += rgs_mass(s, i) * v[i].y;
    double bal = Jy - M * g * dt - (P1 - P0);
    CHECK(fabs(bal) < 1e-9 * M * g * dt, "impulse %g - weight %g - dP %g = %g",
          Jy, M * g * dt, P1 - P0, bal);
    CHECK(worst < 1e-9, "a wall contact %g away from the sphere's radius",
          worst);
    CHECK(nw > 2000, "%llu wall collisions", (unsigned long long)nw);
done:
    free(r);
    rgs_destroy(s);
}

/* Thermal walls at one temperature: an elastic rough gas comes to it, in
 * translation and in spin. */
static void equilibrium_of(const rg_mixture *mix)
{
    rg_params p = walled(500, 0.02, RG_WALLS_THERMAL, 0.0, 9);
    p.e = 1.0;
    p.beta = 1.0; /* perfectly rough, elastic: spins exchange energy */
    p.wall_T = 2.5;
    p.T0 = 0.5;
    p.mix = mix;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rg_event ev;
    double T = 0, th = 0, M = 0;
    int n = 0;
    for (int i = 0; i < N; i++) M += rgs_mass(s, i);
    for (int k = 0; k < 100; k++) {
        uint64_t c0 = rgs_collisions(s);
        while (rgs_collisions(s) < c0 + (uint64_t)N / 2)
            CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        rgs_rebase(s);
        if (k < 30) continue;
        rgs_state(s, r, v, w);
        rg_vec3 P = rgv_make(0, 0, 0);
        for (int i = 0; i < N; i++) P = rgv_axpy(P, rgs_mass(s, i), v[i]);
        P = rgv_scale(P, 1.0 / M);
        double K = 0, R = 0;
        for (int i = 0; i < N; i++) {
            K += rgs_mass(s, i) * rgv_norm2(rgv_sub(v[i], P));
            R += rgs_inertia(s, i) * rgv_norm2(w[i]);
        }
        T += K / (3.0 * N);
        th += R / (3.0 * N);
        n++;
    }
    T /= n;
    th /= n;
    CHECK(fabs(T / p.wall_T - 1.0) < 0.03, "T %g vs the walls' %g", T, p.wall_T);
    CHECK(fabs(th / p.wall_T - 1.0) < 0.03, "theta %g vs the walls' %g", th,
          p.wall_T);
    free(r);
    rgs_destroy(s);
}

static void thermal_equilibrium(void) { equilibrium_of(NULL); }

/* the same for a polydisperse gas (log-normal diameters, width 0.3): every
 * sphere meets the walls as its own body */
static void thermal_equilibrium_poly(void)
{
    rg_params p = walled(500, 0.02, RG_WALLS_THERMAL, 0.0, 9);
    p.e = 1.0; /* the table's pair law, as equilibrium_of's */
    p.beta = 1.0;
    rg_mixture m;
    rgs_mixture_init(&m, 1, &p);
    m.sp[0].dist = RG_DIST_LOGNORMAL;
    m.sp[0].width = 0.3;
    m.sp[0].mass_law = RG_MASS_VOLUME;
    equilibrium_of(&m);
}

/* A saved walled state under gravity (thermal walls: their generator
 * too) goes on as the uninterrupted run, event for event. */
static void raw_resume_of(const rg_params *pp)
{
    rg_params p = *pp;
    rg_sim *a, *b;
    char err[256];
    CHECK(rgs_create(&p, &a, err, sizeof err) == RG_OK, "%s", err);
    CHECK(rgs_create(&p, &b, err, sizeof err) == RG_OK, "%s", err);
    if (!a || !b) return;
    rg_event ev, eb;
    for (int k = 0; k < 30000; k++) {
        rgs_step(a, &ev);
        if (k % 7000 == 6999) rgs_rebase(a);
    }
    size_t n = rgs_raw_size(a);
    void *buf = malloc(n);
    rgs_raw_write(a, buf);
    CHECK(rgs_raw_read(b, buf, n, err, sizeof err) == RG_OK, "%s", err);
    int same = 1;
    for (int k = 0; k < 30000 && same; k++) {
        rgs_step(a, &ev);
        rgs_step(b, &eb);
        same = ev.kind == eb.kind && ev.t == eb.t && ev.i == eb.i &&
               ev.j == eb.j &&
               (ev.kind != RG_EV_WALL || (ev.dE == eb.dE && ev.image == eb.image));
        if (k % 7000 == 6999) {
            rgs_rebase(a);
            rgs_rebase(b);
        }
    }
    CHECK(same, "the restored engine parted from the saved one");
    CHECK(rgs_wall_collisions(a) == rgs_wall_collisions(b) &&
              rgs_wall_collisions(a) > 1000,
          "wall collisions %llu, %llu", (unsigned long long)rgs_wall_collisions(a),
          (unsigned long long)rgs_wall_collisions(b));
    free(buf);
    rgs_destroy(a);
    rgs_destroy(b);
}

static void raw_resume(void)
{
    rg_params p = walled(300, 0.03, RG_WALLS_THERMAL, 0.4, 13);
    p.wall_T = 1.0;
    p.wall_T_top = 0.5;
    p.wall_speed = 0.7;
    raw_resume_of(&p);
    /* moving bumps (hexagonal), with their state and partners */
    p = walled(300, 0.05, RG_WALLS_BUMPY, 0.0, 13);
    p.wall_speed = 1.9;
    p.wall_bump_lattice = 1;
    p.wall_bump_shift = 2.71;
    raw_resume_of(&p);
}

/* White-noise driving of a periodic rough gas: the kicks put in 3 chi^2
 * / 2 (1 - 1/N) per sphere and unit time (their expectation, exact: the
 * kicks' mean is taken out), the steady
 * state dissipates what they put in, the total momentum stays zero, and
 * theta/T is near the Maxwellian balance of the spins, eta kappa / (kappa
 * - eta) (printed, with its distance). */
static void driven_balance(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000;
    p.phi = 0.05;
    p.shear = 0.0;
    p.e = 0.8;
    p.beta = 0.0;
    p.seed = 17;
    p.drive_white = 0.5;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rg_event ev;
    double diss = 0.0, in0 = 0.0, t0 = 0.0, T = 0.0, th = 0.0;
    int n = 0;
    enum { NB = 10 };
    double bin_in[NB] = {0}, bin_t[NB] = {0};
    for (int k = 0; k < 100 + NB * 20; k++) {
        if (k == 100) {
            in0 = rgs_drive_energy(s);
            t0 = rgs_time(s);
            diss = 0.0;
        }
        double e0 = rgs_drive_energy(s), ta = rgs_time(s);
        uint64_t c0 = rgs_collisions(s);
        while (rgs_collisions(s) < c0 + (uint64_t)N) {
            CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
            if (ev.kind == RG_EV_COLLISION) diss -= ev.dE;
        }
        rgs_rebase(s);
        if (k < 100) continue;
        int b = (k - 100) / 20;
        bin_in[b] += rgs_drive_energy(s) - e0;
        bin_t[b] += rgs_time(s) - ta;
        rgs_state(s, r, v, w);
        rg_vec3 P = rgv_make(0, 0, 0);
        double K = 0, R = 0;
        for (int i = 0; i < N; i++) {
            P = rgv_add(P, v[i]);
            K += rgv_norm2(v[i]);
            R += 0.25 * p.kappa * rgv_norm2(w[i]);
        }
        CHECK(sqrt(rgv_norm2(P)) < 1e-9 * sqrt(K), "total momentum %g",
              sqrt(rgv_norm2(P)));
        T += K / (3.0 * N);
        th += R / (3.0 * N);
        n++;
    }
    double tt = rgs_time(s) - t0, in = rgs_drive_energy(s) - in0;
    double m1 = 0, m2 = 0;
    for (int b = 0; b < NB; b++) {
        double x = bin_in[b] / bin_t[b] / N;
        m1 += x;
        m2 += x * x;
    }
    double mean = m1 / NB, sd = sqrt((m2 / NB - mean * mean) / (NB - 1));
    CHECK_SIGMA(in / tt / N, 1.5 * p.drive_white * (1.0 - 1.0 / N), 4.0, sd, 0.02,
                "energy input per sphere and time against 3 chi^2 / 2");
    CHECK(fabs(diss / in - 1.0) < 0.02, "dissipated %g of %g put in",
          diss, in);
    double eta = p.kappa * (1.0 + p.beta) / (2.0 * (1.0 + p.kappa));
    double want = eta * p.kappa / (p.kappa - eta);
    printf("  driven: theta/T %.4f, Maxwellian balance %.4f (%+.1f %%)\n",
           th / T, want, 100.0 * (th / T / want - 1.0));
    CHECK(fabs(th / T / want - 1.0) < 0.05, "theta/T %g vs %g", th / T, want);
    free(r);
    rgs_destroy(s);
}

/* A sine-vibrated floor under gravity: no contact is missed (between
 * every two events each sphere's parabola, walked in small steps, stays
 * above the moving floor) and, once steady, the walls put in what the
 * collisions dissipate (the energy with the potential balanced). */
static void vibrated_floor(void)
{
    rg_params p = walled(60, 0.01, RG_WALLS_FLAT, 1.0, 21);
    p.e = 0.9;
    p.beta = 0.0;
    p.vibrate_A = 0.6;
    p.vibrate_F = 1.5;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    double A = p.vibrate_A, w = 2.0 * M_PI * p.vibrate_F, g = p.gravity;
    double y0 = rgs_floor_y(s);
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *wv = r + 2 * N;
    rg_event ev;
    double worst = HUGE_VAL, heat = 0.0, diss = 0.0, E0 = 0.0, t0 = 0.0;
    long walked = 0, nfloor = 0;
    for (int k = 0; k < 300000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        if (k < 20000) { /* brute force, every event, while it settles */
            double t = rgs_time(s), tn = rgs_next_time(s);
            rgs_state(s, r, v, wv);
            for (int i = 0; i < N; i++)
                for (int q = 1; q <= 16; q++) {
                    double tau = (tn - t) * q / 16.0;
                    double h = r[i].y - y0 + v[i].y * tau - 0.5 * g * tau * tau;
                    double gap = h - 0.5 - A * sin(w * (t + tau));
                    if (gap < worst) worst = gap;
                    walked++;
                }
        }
        if (k == 100000) {
            rgs_state(s, r, v, wv);
            E0 = total_energy(s, r, v, wv, g, p.kappa);
            t0 = rgs_time(s);
        }
        if (k > 100000) {
            if (ev.kind == RG_EV_WALL) heat += ev.dE, nfloor += ev.image == 0;
            if (ev.kind == RG_EV_COLLISION) diss -= ev.dE;
        }
        if (k % 10000 == 9999) rgs_rebase(s);
    }
    CHECK(worst > -1e-9, "a sphere passed %g into the floor", -worst);
    double E1 = total_energy(s, r, v, wv, g, p.kappa);
    rgs_state(s, r, v, wv);
    E1 = total_energy(s, r, v, wv, g, p.kappa);
    double T = rgs_time(s) - t0;
    CHECK(nfloor > 1000, "%ld floor contacts", nfloor);
    /* heat in = dissipated + the change of the energy, to round-off */
    CHECK(fabs(heat - diss - (E1 - E0)) < 1e-8 * (heat + diss + fabs(E0)),
          "heat %g, dissipated %g, energy change %g", heat, diss, E1 - E0);
    CHECK(fabs(diss / heat - 1.0) < 0.1,
          "over %g time units the collisions dissipated %g of the %g the "
          "walls put in", T, diss, heat);
    CHECK(walked > 100000, "%ld points walked", walked);
    free(r);
    rgs_destroy(s);
}

/* Impossible walled systems get one line each. */
static void bad_params(void)
{
    char err[256];
    rg_sim *s = NULL;
    rg_params p = walled(400, 0.05, RG_WALLS_FLAT, 0.0, 1);
    p.shear = 1.0;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "shear"), "%s", err);
    p = walled(400, 0.05, RG_WALLS_NONE, 1.0, 1);
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "gravity needs walls"), "%s", err);
    p = walled(400, 0.05, RG_WALLS_FLAT, 0.0, 1);
    p.wall_e = 1.5;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "wall-e"), "%s", err);
    p = walled(400, 0.05, RG_WALLS_THERMAL, 0.0, 1);
    p.wall_T = 0.0;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "wall-T"), "%s", err);
    p = walled(400, 0.72, RG_WALLS_FLAT, 0.0, 1);
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_DENSITY, "%s", err);
    p = walled(8, 0.3, RG_WALLS_FLAT, 0.0, 1);
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM, "%s", err);
    p = walled(400, 0.05, RG_WALLS_FLAT, 1.0, 1);
    p.vibrate_A = 30.0;
    p.vibrate_F = 1.0;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "leaves the box"), "%s", err);
    p.vibrate_A = 0.5;
    p.vibrate_F = 0.0;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "vibrate-F"), "%s", err);
    p = walled(400, 0.05, RG_WALLS_NONE, 0.0, 1);
    p.drive_white = 1.0;
    p.shear = 1.0;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "shear"), "%s", err);
    p = walled(400, 0.05, RG_WALLS_BUMPY, 0.0, 1);
    p.wall_bump_d = 0.0;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "wall-bump-d"), "%s", err);
    p.wall_bump_d = 15.0; /* L 16.5: one bump a side */
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "does not fit"), "%s", err);
    p.wall_bump_d = 1.0;
    p.wall_bump_lattice = 2;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "wall-bump-lattice"), "%s", err);
    p = walled(400, 0.05, RG_WALLS_BUMPY, 1.0, 1);
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "under gravity"), "%s", err);
    CHECK(s == NULL, "no engine from a refused system");
}

/* Dense starts between walls (the FCC layers): every sphere clear of the
 * others and of the walls (rgs_create's check), and a few thousand events
 * on. */
static void dense_start(void)
{
    const double dense[] = {0.3, 0.45, 0.6};
    for (int k = 0; k < 3; k++) {
        rg_params p = walled(1000, dense[k], RG_WALLS_FLAT, 0.5, 1);
        rg_sim *s = NULL;
        char err[256];
        rg_status st = rgs_create(&p, &s, err, sizeof err);
        CHECK(st == RG_OK, "phi %g between walls: %s", dense[k], err);
        if (st != RG_OK) continue;
        rg_event ev;
        for (int e = 0; e < 20000; e++)
            if (rgs_step(s, &ev) != RG_OK) {
                CHECK(0, "phi %g: %s", dense[k], rgs_error(s));
                break;
            }
        char msg[256];
        CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "phi %g: %s", dense[k],
              msg);
        rgs_destroy(s);
    }
}

/* Neighbour lists between walls: a dense inelastic rough gas on lists
 * (under gravity on a flat floor; between moving bumpy walls) follows the
 * cell engine's event for event (the same partners, the times to
 * round-off) until chaos parts them, and keeps its invariants (rgs_check)
 * and its spheres off the walls' planes over a longer run. */
static void nlist_walls_of(int kind)
{
    rg_params p = walled(1000, kind == RG_WALLS_FLAT ? 0.4 : 0.3, kind,
                         kind == RG_WALLS_FLAT ? 0.5 : 0.0, 5);
    p.e = 0.9;
    p.beta = 0.2;
    if (kind == RG_WALLS_BUMPY) p.wall_speed = 1.0;
    rg_sim *sc = NULL, *sl = NULL;
    char err[256];
    p.nlist = -1;
    CHECK(rgs_create(&p, &sc, err, sizeof err) == RG_OK, "cells: %s", err);
    p.nlist = 1;
    CHECK(rgs_create(&p, &sl, err, sizeof err) == RG_OK, "lists: %s", err);
    if (!sc || !sl) {
        rgs_destroy(sc);
        rgs_destroy(sl);
        return;
    }
    CHECK(rgs_nlist(sl) && !rgs_nlist(sc), "lists %d, cells %d", rgs_nlist(sl),
          rgs_nlist(sc));
    int same = 0, nwall = 0;
    double worst = 0.0;
    rg_event a, b;
    for (int k = 0; k < 3000; k++) {
        do
            CHECK(rgs_step(sc, &a) == RG_OK, "cells: %s", rgs_error(sc));
        while (a.kind != RG_EV_COLLISION && a.kind != RG_EV_WALL);
        do
            CHECK(rgs_step(sl, &b) == RG_OK, "lists: %s", rgs_error(sl));
        while (b.kind != RG_EV_COLLISION && b.kind != RG_EV_WALL);
        int ai = a.i < a.j || a.j < 0 ? a.i : a.j, aj = a.i ^ a.j ^ ai;
        int bi = b.i < b.j || b.j < 0 ? b.i : b.j, bj = b.i ^ b.j ^ bi;
        if (a.kind != b.kind || ai != bi || aj != bj) break;
        worst = fmax(worst, fabs(a.t - b.t) / (1.0 + a.t));
        if (worst > 1e-6) break;
        nwall += a.kind == RG_EV_WALL;
        same++;
    }
    CHECK(same >= 500 && nwall >= 20, "the engines agree for %d contacts (%d "
          "with the walls), the times to %.3g", same, nwall, worst);
    fprintf(stderr, "  lists and cells: the same %d contacts (%d with the "
            "walls), times to %.2g\n", same, nwall, worst);
    rg_vec3 *r = malloc((size_t)p.N * 3 * sizeof *r), *v = r + p.N,
            *w = r + 2 * p.N;
    double LY = rgs_LY(sl), y0 = rgs_floor_y(sl), deep = 0.0;
    for (int k = 0; k < 200000; k++) {
        if (rgs_step(sl, &b) != RG_OK) {
            CHECK(0, "lists, event %d: %s", k, rgs_error(sl));
            break;
        }
        if (k % 20000 == 19999) {
            char msg[256];
            CHECK(rgs_check(sl, msg, sizeof msg) == RG_OK, "%s", msg);
            rgs_state(sl, r, v, w);
            for (int i = 0; i < p.N; i++) {
                double h = r[i].y - y0;
                deep = fmax(deep, fmax(0.5 - h, h - (LY - 0.5)));
            }
            rgs_rebase(sl);
        }
    }
    CHECK(deep < 1e-9, "a sphere %g into a wall", deep);
    free(r);
    rgs_destroy(sc);
    rgs_destroy(sl);
}

static void nlist_walls(void)
{
    nlist_walls_of(RG_WALLS_FLAT);
    nlist_walls_of(RG_WALLS_BUMPY);
}

/* ---- bumpy walls ---- */

/* The test's own bump lattice, from docs/walls.md: nx = floor(L / d) a
 * row at sx = L / nx; square: nx rows; hex: odd rows offset by sx / 2, the
 * even number of rows at least sx sqrt(3) / 2 apart; wall k's bumps moved
 * along x by its speed times the time. */
typedef struct {
    int nx, nz, hex;
    double sx, sz, L, r;
} tlat;

static tlat tlat_make(double L, double d, int hex)
{
    tlat b;
    b.nx = (int)floor(L / d);
    b.sx = L / b.nx;
    b.nz = hex ? 2 * (int)floor(L / (b.sx * sqrt(3.0))) : b.nx;
    b.sz = L / b.nz;
    b.L = L;
    b.r = 0.5 * d;
    b.hex = hex;
    return b;
}

/* The distance from (x, y, z) (public x and z, y above the wall's plane)
 * to the nearest bump's centre, over every bump, shifted by shift in x;
 * the vector from that centre into *dv unless NULL. */
static double tlat_near(const tlat *b, double shift, double x, double y,
                        double z, rg_vec3 *dv)
{
    double best = HUGE_VAL, L = b->L;
    for (int j = 0; j < b->nz; j++)
        for (int i = 0; i < b->nx; i++) {
            double bx = -0.5 * L + i * b->sx +
                        (b->hex && j % 2 ? 0.5 * b->sx : 0.0) + shift;
            double bz = -0.5 * L + j * b->sz;
            double dx = x - bx, dz = z - bz;
            dx -= L * floor(dx / L + 0.5);
            dz -= L * floor(dz / L + 0.5);
            double d2 = dx * dx + y * y + dz * dz;
            if (d2 < best) {
                best = d2;
                if (dv) *dv = rgv_make(dx, y, dz);
            }
        }
    return sqrt(best);
}

static double tlat_dist(const tlat *b, double shift, double x, double y,
                        double z)
{
    return tlat_near(b, shift, x, y, z, NULL);
}

/* Bumpy walls in flight and at contact, brute force: every sphere, walked
 * in 8 steps along each flight between two events, stays clear of every
 * bump and of the planes behind them (no contact missed); at each bump
 * contact the centre is a contact distance from a bump, n.g' = -e n.g
 * with the bump's velocity, and the angular momentum about the contact
 * point is unchanged. One species on a hexagonal lattice (the plane out
 * of reach), and a binary mixture on a square one whose small spheres
 * (d 0.45 against bumps of 1.2) reach the plane between the bumps. */
static void bumpy_geometry_of(int mixed, double g)
{
    rg_params p = walled(150, 0.05, RG_WALLS_BUMPY, g, mixed ? 31 : 29);
    p.tc = g > 0.0 ? 1e-3 : 0.0; /* under gravity the TC model */
    p.e = 0.85;
    p.beta = 0.4;
    p.wall_speed = 1.7;
    p.wall_bump_d = mixed ? 1.2 : 1.0;
    p.wall_bump_lattice = !mixed;
    rg_mixture m;
    if (mixed) {
        rgs_mixture_init(&m, 2, &p);
        m.sp[0].fraction = 0.5;
        m.sp[1].fraction = 0.5;
        m.sp[1].diameter = 0.45;
        m.sp[1].mass = 0.2;
        p.mix = &m;
    }
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    double L = rgs_L(s), LY = rgs_LY(s), y0 = rgs_floor_y(s);
    tlat b = tlat_make(L, p.wall_bump_d, p.wall_bump_lattice);
    if (!mixed) CHECK(b.nz != b.nx, "a hexagonal lattice of %d rows", b.nz);
    /* each sphere's last contact: within tc of it the TC model makes a
     * contact elastic and smooth */
    double *last = malloc((size_t)N * sizeof *last);
    for (int q = 0; q < N; q++) last[q] = -HUGE_VAL;
    rg_event ev;
    for (int k = 0; g > 0.0 && k < 100000; k++) { /* settled on the floor */
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        if (ev.kind == RG_EV_WALL || ev.kind == RG_EV_COLLISION)
            last[ev.i] = rgs_time(s);
        if (ev.kind == RG_EV_COLLISION) last[ev.j] = rgs_time(s);
    }
    double U[2] = {-0.5 * p.wall_speed, 0.5 * p.wall_speed};
    rg_vec3 *r = malloc((size_t)N * 6 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rg_vec3 *v0 = r + 3 * N, *w0 = r + 4 * N;
    double *rad = malloc((size_t)N * sizeof *rad);
    for (int i = 0; i < N; i++)
        rad[i] = 0.5 * (mixed ? m.sp[rgs_species(s, i)].diameter : 1.0);
    double worst = HUGE_VAL, worst_plane = HUGE_VAL, at = 0.0, gerr = 0.0,
           lerr = 0.0, minh = HUGE_VAL;
    long walked = 0, nbump = 0, nplane = 0, nelastic = 0;
    rgs_state(s, r, v0, w0);
    double tprev = rgs_time(s);
    for (int k = 0; k < 10000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        double t = rgs_time(s), tn = rgs_next_time(s);
        rgs_state(s, r, v, w);
        int i = ev.i;
        for (int q = 0; q < N; q++) v0[q].y -= g * (t - tprev); /* fallen */
        tprev = t;
        /* new falling frames now and then (the engine's crossings move) */
        if (g > 0.0 && k % 1500 == 1499) rgs_rebase(s);
        if (ev.kind == RG_EV_WALL && ev.rij.x * ev.rij.x + ev.rij.z * ev.rij.z > 0.0) {
            int kw = ev.image;
            double h = r[i].y - y0 - (kw ? LY : 0.0);
            /* the bump met: the nearest to the contact point (a sphere in
             * a hollow may touch several) */
            rg_vec3 dv;
            double dc = tlat_near(&b, U[kw] * t, r[i].x - ev.rij.x,
                                  h - ev.rij.y, r[i].z - ev.rij.z, &dv);
            double dist = tlat_dist(&b, U[kw] * t, r[i].x, h, r[i].z);
            rg_vec3 n = rgv_scale(rgv_add(dv, ev.rij), 1.0 / (b.r + rad[i]));
            /* the centre a contact distance from the bumps, the contact
             * point a radius from the centre along the line of the
             * centres */
            double dev = fabs(dist - b.r - rad[i]) + fabs(dc - b.r) +
                         sqrt(rgv_norm2(rgv_axpy(ev.rij, -rad[i], n)));
            if (dev > at) at = dev;
            rg_body bd = {rgs_mass(s, i), 2.0 * rad[i], p.kappa};
            rg_vec3 V = rgv_make(U[kw], 0, 0);
            double gn0 = rgv_dot(n, contact_g(&bd, n, V, v0[i], w0[i]));
            double gn1 = rgv_dot(n, contact_g(&bd, n, V, v[i], w[i]));
            /* elastic: within tc of i's last contact, or on the floor
             * slower than a bounce of WALL_REST_HEIGHT (docs/walls.md) */
            int el = (p.tc > 0.0 && t - last[i] < p.tc) ||
                     (kw == 0 && gn0 * gn0 < 2.0 * g * 1e-6);
            nelastic += el;
            double en = el ? 1.0 : p.e;
            double e = gerr, ge = fabs(gn1 + en * gn0) / (1.0 + fabs(gn0));
            gerr = ge > e ? ge : e;
            double I = 0.25 * bd.kappa * bd.m * bd.d * bd.d;
            rg_vec3 dL = rgv_add(rgv_scale(rgv_sub(w[i], w0[i]), I),
                                 rgv_scale(rgv_cross(ev.rij, rgv_sub(v[i], v0[i])), bd.m));
            double le = sqrt(rgv_norm2(dL)) / (1.0 + I * sqrt(rgv_norm2(w0[i])) + bd.m * sqrt(rgv_norm2(v0[i])));
            if (le > lerr) lerr = le;
            nbump++;
        } else if (ev.kind == RG_EV_WALL)
            nplane++;
        if (ev.kind == RG_EV_WALL || ev.kind == RG_EV_COLLISION) last[i] = t;
        if (ev.kind == RG_EV_COLLISION) last[ev.j] = t;
        for (int q = 0; q < N; q++) {
            double h = r[q].y - y0;
            if (h < minh) minh = h - rad[q];
            double reach = b.r + rad[q] + sqrt(rgv_norm2(v[q])) * (tn - t) +
                           0.5 * g * (tn - t) * (tn - t);
            int kw = h < reach ? 0 : h > LY - reach ? 1 : -1;
            double gp = fmin(h - rad[q], LY - rad[q] - h);
            if (gp < worst_plane) worst_plane = gp;
            if (kw < 0) continue;
            for (int st = 1; st <= 8; st++) {
                double tau = (tn - t) * st / 8.0;
                double hy = h + v[q].y * tau - 0.5 * g * tau * tau -
                            (kw ? LY : 0.0);
                double d = tlat_dist(&b, U[kw] * (t + tau), r[q].x + v[q].x * tau,
                                     hy, r[q].z + v[q].z * tau);
                double gap = d - b.r - rad[q];
                if (gap < worst) worst = gap;
                double hp = kw ? -hy - rad[q] : hy - rad[q];
                if (hp < worst_plane) worst_plane = hp;
                walked++;
            }
        }
        memcpy(v0, v, (size_t)N * sizeof *v);
        memcpy(w0, w, (size_t)N * sizeof *w);
    }
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s", msg);
    printf("  %s, g %g: %ld bump (%ld elastic) and %ld plane contacts, %ld "
           "points walked, nearest %.3g, at contact %.2g off, n.g' %.2g, L "
           "%.2g\n",
           mixed ? "mixture, square" : "one species, hex", g, nbump, nelastic,
           nplane, walked, worst, at, gerr, lerr);
    CHECK(worst > -1e-9, "a sphere passed %g into a bump", -worst);
    CHECK(worst_plane > -1e-9, "a sphere passed %g into a wall's plane",
          -worst_plane);
    CHECK(at < 1e-9, "a bump contact %g off the contact distance", at);
    CHECK(gerr < 1e-12, "n.g' + e n.g = %g at a bump", gerr);
    CHECK(lerr < 1e-12, "angular momentum about the contact point changed "
          "by %g", lerr);
    CHECK(nbump > 300 && walked > 100000, "%ld bump contacts, %ld points",
          nbump, walked);
    /* the small spheres reach the plane between the bumps; the large ones
     * cannot */
    if (mixed)
        CHECK(nplane > 0, "no sphere reached a plane: %ld contacts", nplane);
    else
        CHECK(nplane == 0 && minh > (g > 0.0 ? 0.1 : 0.2),
              "%ld plane contacts, lowest %g above the plane", nplane, minh);
    free(last);
    free(r);
    free(rad);
    rgs_destroy(s);
}

static void bumpy_geometry(void)
{
    bumpy_geometry_of(0, 0.0);
    bumpy_geometry_of(1, 0.0);
    bumpy_geometry_of(0, 0.4); /* parabolas, new falling frames */
    bumpy_geometry_of(1, 0.4);
}

/* Elastic smooth spheres between still elastic bumpy walls: the kinetic
 * energy conserved to round-off. */
static void bumpy_energy(void)
{
    rg_params p = walled(300, 0.08, RG_WALLS_BUMPY, 0.0, 33);
    p.e = 1.0;
    p.beta = -1.0;
    p.wall_bump_d = 1.3;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    double E0 = total_energy(s, r, v, w, 0.0, p.kappa), Emax = 0.0;
    rg_event ev;
    long nw = 0;
    for (int k = 0; k < 300000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        nw += ev.kind == RG_EV_WALL;
        if (k % 50000 == 49999) {
            char msg[256];
            CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s", msg);
            double E = total_energy(s, r, v, w, 0.0, p.kappa);
            if (fabs(E - E0) > Emax) Emax = fabs(E - E0);
        }
    }
    printf("  %ld wall contacts, energy drift %.2g relative\n", nw, Emax / E0);
    CHECK(Emax < 1e-10 * E0, "energy drifted by %g of %g", Emax, E0);
    CHECK(nw > 5000, "%ld wall contacts", nw);
    free(r);
    rgs_destroy(s);
}

/* Inelastic rough spheres (e 0.9, beta 0) sheared between bumpy walls
 * moving apart at U 2: what the walls put in (the heat of their
 * contacts, their work less what the contacts dissipate) less what the
 * collisions dissipate is the change of the energy, to round-off; in the
 * steady state the collisions dissipate what the walls put in, and each
 * wall puts in half. */
static void bumpy_balance(void)
{
    rg_params p = walled(300, 0.05, RG_WALLS_BUMPY, 0.0, 35);
    p.e = 0.9;
    p.beta = 0.0;
    p.wall_speed = 2.0;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rg_event ev;
    double heat[2] = {0.0, 0.0}, diss = 0.0, E0 = 0.0, work = 0.0;
    for (int k = 0; k < 700000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        if (k == 200000) E0 = total_energy(s, r, v, w, 0.0, p.kappa);
        if (k <= 200000) continue;
        if (ev.kind == RG_EV_WALL) {
            heat[ev.image] += ev.dE;
            work += ev.impulse.x * 0.5 * p.wall_speed * (ev.image ? 1 : -1);
        }
        if (ev.kind == RG_EV_COLLISION) diss -= ev.dE;
    }
    double E1 = total_energy(s, r, v, w, 0.0, p.kappa);
    double in = heat[0] + heat[1];
    printf("  walls' heat %.6g (%.6g + %.6g), work %.6g, dissipated %.6g: "
           "%.4f of the heat; balance off by %.2g\n", in, heat[0], heat[1],
           work, diss, diss / in, (in - diss - (E1 - E0)) / in);
    CHECK(fabs(in - diss - (E1 - E0)) < 1e-9 * (in + diss + E0),
          "heat %g, dissipated %g, energy change %g", in, diss, E1 - E0);
    CHECK(fabs(diss / in - 1.0) < 0.05,
          "the collisions dissipated %g of the %g the walls put in", diss, in);
    CHECK(fabs(heat[0] / heat[1] - 1.0) < 0.1, "the walls put in %g and %g",
          heat[0], heat[1]);
    CHECK(work > in, "the walls' work %g, below their heat %g", work, in);
    free(r);
    rgs_destroy(s);
}

/* Under gravity (with the TC model the walls need there): elastic smooth
 * spheres on still elastic smooth bumps keep their energy with the
 * potential, and the walls' impulse along y balances the weight; then
 * inelastic rough spheres sheared by moving bumpy walls: the walls' heat
 * less the collisions' dissipation is the change of the energy with the
 * potential, to round-off, and the bed runs on at a bounded number of
 * events a collision (no lasting contacts in the hollows). */
static void bumpy_gravity(void)
{
    rg_params p = walled(300, 0.08, RG_WALLS_BUMPY, 0.3, 37);
    p.e = 1.0;
    p.beta = -1.0;
    p.wall_e = 1.0;
    p.wall_beta = -1.0;
    p.wall_bump_d = 1.3;
    p.tc = 1e-3;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    double E0 = total_energy(s, r, v, w, p.gravity, p.kappa), Emax = 0.0;
    double P0 = 0.0, J = 0.0, t0 = rgs_time(s);
    for (int i = 0; i < N; i++) P0 += v[i].y;
    rg_event ev;
    long nw = 0;
    for (int k = 0; k < 300000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        if (ev.kind == RG_EV_WALL) nw++, J += ev.impulse.y;
        if (k % 50000 == 49999) {
            char msg[256];
            CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s", msg);
            double E = total_energy(s, r, v, w, p.gravity, p.kappa);
            if (fabs(E - E0) > Emax) Emax = fabs(E - E0);
        }
    }
    total_energy(s, r, v, w, p.gravity, p.kappa);
    double P1 = 0.0;
    for (int i = 0; i < N; i++) P1 += v[i].y;
    double weight = N * p.gravity * (rgs_time(s) - t0);
    double bal = J - weight - (P1 - P0);
    printf("  elastic on bumps: %ld wall contacts, energy drift %.2g, "
           "momentum balance %.2g of the weight's impulse\n", nw, Emax / E0,
           bal / weight);
    CHECK(Emax < 1e-9 * E0, "energy with the potential drifted by %g of %g",
          Emax, E0);
    CHECK(fabs(bal) < 1e-9 * weight, "impulse %g, weight %g, dP %g", J,
          weight, P1 - P0);
    CHECK(nw > 5000, "%ld wall contacts", nw);
    rgs_destroy(s);

    p = walled(300, 0.05, RG_WALLS_BUMPY, 0.3, 39);
    p.e = 0.9;
    p.beta = 0.0;
    p.wall_speed = 2.0;
    p.tc = 1e-3;
    s = make_sim(&p);
    if (!s) {
        free(r);
        return;
    }
    double heat = 0.0, diss = 0.0;
    E0 = total_energy(s, r, v, w, p.gravity, p.kappa);
    uint64_t c0 = rgs_collisions(s), n0 = rgs_events(s);
    for (int k = 0; k < 400000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        if (ev.kind == RG_EV_WALL) heat += ev.dE;
        if (ev.kind == RG_EV_COLLISION) diss -= ev.dE;
    }
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s", msg);
    double E1 = total_energy(s, r, v, w, p.gravity, p.kappa);
    double per = (double)(rgs_events(s) - n0) /
                 (double)(rgs_collisions(s) - c0 + 1);
    printf("  sheared on bumps: heat %.6g, dissipated %.6g, energy change "
           "%.6g, off by %.2g; %.3g events a collision\n", heat, diss,
           E1 - E0, (heat - diss - (E1 - E0)) / heat, per);
    CHECK(fabs(heat - diss - (E1 - E0)) < 1e-9 * (heat + diss + E0),
          "heat %g, dissipated %g, energy change %g", heat, diss, E1 - E0);
    CHECK(per < 20.0, "%g events a collision: lasting contacts", per);
    free(r);
    rgs_destroy(s);
}

static const rgt_case cases[] = {
    {"wall_rule", wall_rule},
    {"thermal_draw", thermal_draw},
    {"gravity_energy", gravity_energy},
    {"barometric", barometric},
    {"barometric_mixture", barometric_mixture},
    {"thermal_equilibrium", thermal_equilibrium},
    {"thermal_equilibrium_poly", thermal_equilibrium_poly},
    {"raw_resume", raw_resume},
    {"driven_balance", driven_balance},
    {"vibrated_floor", vibrated_floor},
    {"bad_params", bad_params},
    {"dense_start", dense_start},
    {"nlist_walls", nlist_walls},
    {"bumpy_geometry", bumpy_geometry},
    {"bumpy_energy", bumpy_energy},
    {"bumpy_balance", bumpy_balance},
    {"bumpy_gravity", bumpy_gravity},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
