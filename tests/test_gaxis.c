/*
 * test_gaxis.c - gravity along the walls (gravity_axis x or z,
 * docs/walls.md) in the engine.
 *
 * Elastic smooth spheres between flat elastic, perfectly rough walls under
 * gravity along x or z: the total momentum along the axis changes by the
 * walls' impulse less N m g t (momentum balance, to round-off), the
 * kinetic energy by the work gravity did (rgs_gravity_work, the integral
 * of -g P along the axis: energy with the potential conserved), the lab's
 * positions fall by g t^2 / 2 between events and a collision's dE_i is the
 * lab's change of energy; a saved state's
 * future is the uninterrupted one bit for bit; the refused combinations.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "sim.h"

static rg_params channel(int N, double phi, int kind, double g, int axis,
                         uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = N;
    p.phi = phi;
    p.shear = 0.0;
    p.seed = seed;
    p.walls = kind;
    p.gravity = g;
    p.gravity_axis = axis;
    return p;
}

static double comp(rg_vec3 v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }

/* total momentum (unit masses) and kinetic energy, translation and spin */
static void totals(const rg_sim *s, rg_vec3 *r, rg_vec3 *v, rg_vec3 *w,
                   double kappa, rg_vec3 *P, double *K)
{
    int N = rgs_N(s);
    rgs_state(s, r, v, w);
    *P = rgv_make(0, 0, 0);
    *K = 0.0;
    for (int i = 0; i < N; i++) {
        *P = rgv_add(*P, v[i]);
        *K += 0.5 * rgv_norm2(v[i]) + 0.125 * kappa * rgv_norm2(w[i]);
    }
}

/* Elastic smooth spheres between flat walls of e 1 and beta 1 (which
 * conserve energy and take up momentum along the walls), gravity g along
 * -axis: momentum and energy balances over a run with re-bases. */
static void balance_on(int axis)
{
    rg_params p = channel(300, 0.05, RG_WALLS_FLAT, 0.3, axis, 7);
    p.e = 1.0;
    p.beta = -1.0;
    p.wall_beta = 1.0;
    char err[256];
    rg_sim *s = NULL;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rg_vec3 P0, P1;
    double K0, K1, t0 = rgs_time(s), W0 = rgs_gravity_work(s);
    totals(s, r, v, w, p.kappa, &P0, &K0);
    rg_vec3 J = rgv_make(0, 0, 0);
    double Kmax = 0.0, worst = 0.0, LY = rgs_LY(s), y0 = rgs_floor_y(s);
    uint64_t nw = 0;
    rg_event ev;
    for (int k = 0; k < 200000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "step %d: %s", k, rgs_error(s));
        if (ev.kind == RG_EV_WALL) {
            J = rgv_add(J, ev.impulse);
            nw++;
            if (nw % 16 == 0) { /* the sphere touches the wall it met */
                rgs_state(s, r, v, w);
                double h = r[ev.i].y - y0;
                double gap = ev.image == 0 ? h - 0.5 : LY - 0.5 - h;
                if (fabs(gap) > worst) worst = fabs(gap);
            }
        }
        if (k % 40000 == 39999) {
            char msg[256];
            CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s", msg);
            rg_vec3 P;
            double K;
            totals(s, r, v, w, p.kappa, &P, &K);
            double bal = K - K0 - (rgs_gravity_work(s) - W0);
            if (fabs(bal) > Kmax) Kmax = fabs(bal);
            rgs_rebase(s);
        }
    }
    totals(s, r, v, w, p.kappa, &P1, &K1);
    double T = rgs_time(s) - t0, W = rgs_gravity_work(s) - W0;
    double weight = N * p.gravity * T;
    /* along the axis: the walls' impulse less the weight's */
    double bal = comp(J, axis) - weight - (comp(P1, axis) - comp(P0, axis));
    CHECK(fabs(bal) < 1e-9 * weight, "axis %d: impulse %g - weight %g - dP %g = %g",
          axis, comp(J, axis), weight, comp(P1, axis) - comp(P0, axis), bal);
    /* across the walls (no weight there) and along the other axis */
    CHECK(fabs(J.y - (P1.y - P0.y)) < 1e-9 * weight, "y: impulse %g, dP %g",
          J.y, P1.y - P0.y);
    int o = 2 - axis;
    CHECK(fabs(comp(J, o) - (comp(P1, o) - comp(P0, o))) < 1e-9 * weight,
          "other axis: impulse %g, dP %g", comp(J, o), comp(P1, o) - comp(P0, o));
    /* the kinetic energy gained is gravity's work: energy with the
     * potential conserved */
    CHECK(fabs(K1 - K0 - W) < 1e-9 * (K0 + fabs(W)) && Kmax < 1e-9 * (K0 + fabs(W)),
          "axis %d: kinetic energy %g -> %g, gravity's work %g (worst %g)",
          axis, K0, K1, W, Kmax);
    printf("  axis %c: momentum balance %.3g of the weight's impulse, energy "
           "balance %.3g of gravity's work %.6g\n",
           "xyz"[axis], bal / weight, (K1 - K0 - W) / W, W);
    CHECK(W > 0.01 * K0, "gravity did little work: %g of %g", W, K0);
    CHECK(worst < 1e-9, "a wall contact %g away from the wall", worst);
    CHECK(nw > 5000, "%llu wall collisions", (unsigned long long)nw);
    free(r);
    rgs_destroy(s);
}

static void balance_x(void) { balance_on(0); }
static void balance_z(void) { balance_on(2); }

/* The lab's positions along the axis fall by g t^2 / 2 in free flight:
 * the states at two consecutive events, for the spheres neither moved;
 * a collision's dE_i is the change of i's kinetic energy in the lab (the
 * profiles' heat flux takes it), its velocity before the collision the
 * previous event's less g dt. */
static void free_fall(void)
{
    rg_params p = channel(200, 0.05, RG_WALLS_THERMAL, 0.7, 0, 3);
    char err[256];
    rg_sim *s = NULL;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 6 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rg_vec3 *r1 = r + 3 * N, *v1 = r + 4 * N, *w1 = r + 5 * N;
    rg_event ev;
    int ncoll = 0;
    double L = rgs_L(s), worst = 0.0, worstE = 0.0, I = 0.25 * p.kappa;
    rgs_state(s, r, v, w);
    for (int k = 0; k < 3000; k++) {
        double t = rgs_time(s);
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
        double dt = rgs_time(s) - t;
        rgs_state(s, r1, v1, w1);
        for (int i = 0; i < N; i++) {
            if (i == ev.i || (ev.kind == RG_EV_COLLISION && i == ev.j))
                continue;
            double want = r[i].x + v[i].x * dt - 0.5 * p.gravity * dt * dt;
            double d = remainder(r1[i].x - want, L);
            double dv = v1[i].x - (v[i].x - p.gravity * dt);
            if (fabs(d) > worst) worst = fabs(d);
            if (fabs(dv) > worst) worst = fabs(dv);
        }
        if (ev.kind == RG_EV_COLLISION) {
            int i = ev.i;
            rg_vec3 vb = v[i];
            vb.x -= p.gravity * dt;
            double E0 = 0.5 * rgv_norm2(vb) + 0.5 * I * rgv_norm2(w[i]);
            double E1 = 0.5 * rgv_norm2(v1[i]) + 0.5 * I * rgv_norm2(w1[i]);
            double x = fabs(ev.dE_i - (E1 - E0)) / (1.0 + E0);
            if (x > worstE) worstE = x;
            ncoll++;
        }
        rg_vec3 *q;
        q = r, r = r1, r1 = q;
        q = v, v = v1, v1 = q;
        q = w, w = w1, w1 = q;
    }
    CHECK(ncoll >= 100, "%d collisions", ncoll);
    CHECK(worst < 1e-9, "a lab flight along x %g from the parabola", worst);
    CHECK(worstE < 1e-9, "a collision's dE_i %g from the lab's change", worstE);
    free(r < r1 ? r : r1);
    rgs_destroy(s);
}

/* A saved state (thermal walls, gravity along z, a moving ceiling): the
 * restored engine's future is the saved one's, and so is gravity's work. */
static void raw_resume(void)
{
    rg_params p = channel(300, 0.03, RG_WALLS_THERMAL, 0.4, 2, 13);
    p.wall_T_top = 0.5;
    p.wall_speed = 0.7;
    rg_sim *a = NULL, *b = NULL;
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
    int same = rgs_gravity_work(a) == rgs_gravity_work(b);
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
    CHECK(same && rgs_gravity_work(a) == rgs_gravity_work(b),
          "the restored engine parted from the saved one");
    CHECK(rgs_gravity_work(a) != 0.0, "gravity did no work");
    free(buf);
    rgs_destroy(a);
    rgs_destroy(b);
}

/* what gravity along the walls cannot go with: one line each */
static void refused(void)
{
    static const struct {
        int walls, axis;
        double wall_beta, wall_mu, vib;
        const char *what;
    } bad[] = {
        {RG_WALLS_NONE, 0, NAN, NAN, 0.0, "gravity needs walls"},
        {RG_WALLS_NONE, 2, NAN, NAN, 0.0, "gravity needs walls"},
        {RG_WALLS_FLAT, 0, -1.0, NAN, 0.0, "needs walls with friction"},
        {RG_WALLS_FLAT, 2, 0.5, 0.0, 0.0, "needs walls with friction"},
        {RG_WALLS_THERMAL, 0, NAN, NAN, 0.3, "vibrated floor needs gravity along y"},
        {RG_WALLS_FLAT, 3, NAN, NAN, 0.0, "gravity-axis = 3 is out of range"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        rg_params p = channel(200, 0.02, bad[k].walls, 0.5, bad[k].axis, 1);
        p.wall_beta = bad[k].wall_beta;
        p.wall_mu = bad[k].wall_mu;
        p.vibrate_A = bad[k].vib;
        p.vibrate_F = bad[k].vib > 0.0 ? 1.0 : 0.0;
        char err[256] = "";
        rg_status st = rgs_params_check(&p, err, sizeof err);
        CHECK(st == RG_ERR_PARAM && strstr(err, bad[k].what),
              "case %zu: status %d, '%s'", k, (int)st, err);
    }
    /* gravity along x held by thermal walls, or by the particles' own
     * friction at flat walls, is fine */
    rg_params p = channel(200, 0.02, RG_WALLS_THERMAL, 0.5, 0, 1);
    char err[256] = "";
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_OK, "%s", err);
    p = channel(200, 0.02, RG_WALLS_FLAT, 0.5, 2, 1);
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_OK, "%s", err);
}

static const rgt_case cases[] = {
    {"balance_x", balance_x},
    {"balance_z", balance_z},
    {"free_fall", free_fall},
    {"raw_resume", raw_resume},
    {"refused", refused},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
