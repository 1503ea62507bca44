/*
 * test_drivemix.c - white-noise driving of mixtures (docs/walls.md,
 * "White-noise driving").
 *
 * Every sphere's velocity gets a kick of variance chi^2 dt per component
 * whatever its mass, less the kicks' mass-weighted mean, and its spin one
 * of variance chi^2 dt / I. Per kick the translations gain on average
 * (3/2) chi^2 dt (M - sum m^2 / M) (M = sum m: each sphere's m E|dv|^2 =
 * 3 var (m - 2 m^2 / M + m sum m^2 / M^2)), the spins (3/2) chi^2 dt N. A
 * binary rough mixture (N 500, masses 1 and 4) in the periodic box and between
 * thermal walls: the energy put in against that expectation, the steady
 * state's dissipation against the input (which only holds when the
 * engine's moments of inertia are the spheres'), the total momentum sum m
 * v zero to round-off.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "sim.h"

static void driven_mixture_in(int walls)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 500;
    p.phi = 0.05;
    p.shear = 0.0;
    p.e = 0.8;
    p.beta = 0.0;
    p.seed = 23;
    p.drive_white = 0.5;
    p.drive_spin = 1;
    p.walls = walls;
    rg_mixture m;
    rgs_mixture_init(&m, 2, &p);
    m.sp[0].fraction = 0.5;
    m.sp[1].fraction = 0.5;
    m.sp[1].diameter = 1.5;
    m.sp[1].mass = 4.0;
    p.mix = &m;
    rg_sim *s = NULL;
    char err[256];
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    double M = 0.0, M2 = 0.0;
    for (int i = 0; i < N; i++) {
        M += rgs_mass(s, i);
        M2 += rgs_mass(s, i) * rgs_mass(s, i);
    }
    rg_event ev;
    double diss = 0.0, heat = 0.0, in0 = 0.0, t0 = 0.0, Pmax = 0.0;
    double Tsp[2] = {0}, nsp[2] = {0};
    enum { WARM = 60, NB = 10, PER = 16 };
    double bin_in[NB] = {0}, bin_t[NB] = {0};
    for (int k = 0; k < WARM + NB * PER; k++) {
        if (k == WARM) {
            in0 = rgs_drive_energy(s);
            t0 = rgs_time(s);
            diss = heat = 0.0;
        }
        double e0 = rgs_drive_energy(s), ta = rgs_time(s);
        uint64_t c0 = rgs_collisions(s);
        while (rgs_collisions(s) < c0 + (uint64_t)N) {
            CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
            if (ev.kind == RG_EV_COLLISION) diss -= ev.dE;
            if (ev.kind == RG_EV_WALL) heat += ev.dE;
        }
        rgs_rebase(s);
        if (k < WARM) continue;
        int b = (k - WARM) / PER;
        bin_in[b] += rgs_drive_energy(s) - e0;
        bin_t[b] += rgs_time(s) - ta;
        rgs_state(s, r, v, w);
        rg_vec3 P = rgv_make(0, 0, 0);
        double K = 0.0;
        for (int i = 0; i < N; i++) {
            double mi = rgs_mass(s, i);
            P = rgv_add(P, rgv_scale(v[i], mi));
            K += mi * rgv_norm2(v[i]);
            int a = rgs_species(s, i);
            Tsp[a] += mi * rgv_norm2(v[i]) / 3.0;
            nsp[a] += 1.0;
        }
        double Pn = sqrt(rgv_norm2(P) / (M * K));
        if (Pn > Pmax) Pmax = Pn;
    }
    double tt = rgs_time(s) - t0, in = rgs_drive_energy(s) - in0;
    double m1 = 0, m2 = 0;
    for (int b = 0; b < NB; b++) {
        double x = bin_in[b] / bin_t[b] / N;
        m1 += x;
        m2 += x * x;
    }
    double mean = m1 / NB, sd = sqrt((m2 / NB - mean * mean) / (NB - 1));
    double want = 1.5 * p.drive_white * ((M - M2 / M) + N) / N;
    printf("  %s: input %.5f +- %.5f per sphere and time against %.5f; "
           "dissipated/put in %.4f; T_heavy/T_light %.3f; |P| %.2g\n",
           walls ? "thermal walls" : "periodic", in / tt / N, sd, want,
           (diss - heat) / in, (Tsp[1] / nsp[1]) / (Tsp[0] / nsp[0]), Pmax);
    CHECK_SIGMA(in / tt / N, want, 4.0, sd, 0.02 * want,
                "energy input against 3 chi^2 (M - sum m^2/M + N) / 2N");
    if (!walls) /* the walls take up momentum */
        CHECK(Pmax < 1e-9, "total momentum %g of sqrt(M K)", Pmax);
    /* the steady state dissipates what the kicks (and the walls) put in */
    CHECK(fabs((diss - heat) / in - 1.0) < 0.03, "dissipated %g, walls' heat %g, put in %g",
          diss, heat, in);
    free(r);
    rgs_destroy(s);
}

static void driven_mixture(void) { driven_mixture_in(RG_WALLS_NONE); }
static void driven_mixture_walls(void) { driven_mixture_in(RG_WALLS_THERMAL); }

static const rgt_case cases[] = {
    {"driven_mixture", driven_mixture},
    {"driven_mixture_walls", driven_mixture_walls},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
