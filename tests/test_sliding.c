/*
 * test_sliding.c - Walton's sliding fraction of a gas (rgs_sliding) against
 * the distribution of its contact velocities.
 *
 * A contact slides when eta_t |g_t| >= mu |J_n| / m, |J_n| / m = (1 + e)/2
 * |g_n| (equal spheres, docs/physics.md), i.e. when |g_t| / |g_n| >= X =
 * mu (1 + e) / (2 eta_t), eta_t = kappa (1 + beta0) / (2 (1 + kappa)).
 * In a gas of independent Maxwellian velocities (temperature T) and spins
 * (theta), the pairs that collide have n.g_ij weighted by the approach
 * speed: |g_n| is Rayleigh of variance parameter 2T/m; g_t = v_ij,t +
 * (d/2) n x (w_i + w_j) is an independent 2D Gaussian of variance 2T/m +
 * 2 theta/(kappa m) a component, so |g_t| is Rayleigh too, and
 *   P(slide) = 1 / (1 + X^2 s),   s = T / (T + theta / kappa).
 * The test checks it two ways: the closed form, and a Monte Carlo of
 * Walton's rule over pair states drawn as the gas has them (Gaussian v_i,
 * v_j, w_i, w_j, n uniform, weighted by the approach speed), with the
 * test's own generator.
 *
 * The gas: many fresh states of N spheres (one set of the library's random
 * positions, velocities and spins drawn here at T = theta = 1 for each),
 * each run for its first CPP collisions per particle only, while most
 * colliding pairs still carry their initial, Maxwellian velocities (about
 * CPP of the collisions involve a particle that collided before; with ten
 * times the statistics of this test, 2e5 collisions, the fraction at this
 * CPP agreed with the closed form within 0.002). mu is chosen so that about
 * half of the contacts slide, where the fraction is most sensitive to the
 * threshold: dP / d ln X = -2 P (1 - P) = -1/2, so a threshold 5 % off
 * moves it by 0.025, some 7 of its standard errors (2e4 collisions).
 * About 0.7 s at -O2.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "sim.h"
#include "vec.h"

#ifndef CPP
#define CPP 0.1     /* collisions per particle of each fresh state */
#endif
#ifndef NSTART
#define NSTART 100  /* fresh states */
#endif
#define NPART 4000  /* spheres in each */

static const double E = 0.9, BETA0 = 0.4, KAPPA = 0.4, MU = 0.4;

static rg_vec3 gauss3(uint64_t *s, double sd)
{
    rg_vec3 a = {mix_normal(s), mix_normal(s), mix_normal(s)};
    return rgv_scale(a, sd);
}

/* The threshold ratio X of |g_t| / |g_n|. */
static double threshold(void)
{
    double eta_t = KAPPA * (1.0 + BETA0) / (2.0 * (1.0 + KAPPA));
    return MU * (1.0 + E) / (2.0 * eta_t);
}

/* Walton's rule over weighted pair states drawn here (T = theta = 1, m =
 * d = 1, I = kappa / 4): the fraction that slides, weighted by the
 * approach speed. */
static double monte_carlo(long n, uint64_t seed, double *err)
{
    uint64_t s = seed;
    double sw = 0, sws = 0, sw2 = 0, X = threshold();
    double sdw = sqrt(1.0 / (0.25 * KAPPA)); /* spin: variance theta / I */
    for (long k = 0; k < n; k++) {
        rg_vec3 vi = gauss3(&s, 1.0), vj = gauss3(&s, 1.0);
        rg_vec3 wi = gauss3(&s, sdw), wj = gauss3(&s, sdw);
        rg_vec3 nn = gauss3(&s, 1.0);
        nn = rgv_scale(nn, 1.0 / sqrt(rgv_norm2(nn)));
        rg_vec3 g = rgv_add(rgv_sub(vi, vj),
                            rgv_scale(rgv_cross(nn, rgv_add(wi, wj)), 0.5));
        double gn = rgv_dot(nn, g);
        if (gn >= 0.0) continue; /* receding: no collision */
        rg_vec3 gt = rgv_sub(g, rgv_scale(nn, gn));
        double w = -gn;
        /* eta_t |g_t| >= mu (1+e)/2 |g_n| */
        int slide = sqrt(rgv_norm2(gt)) >= X * fabs(gn);
        sw += w;
        sws += w * slide;
        sw2 += w * w;
    }
    double f = sws / sw;
    /* weighted Bernoulli: var(f) = f (1 - f) sum w^2 / (sum w)^2 */
    *err = sqrt(f * (1.0 - f) * sw2) / sw;
    return f;
}

static void t_sliding_fraction(void)
{
    double X = threshold();
    double closed = 1.0 / (1.0 + X * X * KAPPA / (1.0 + KAPPA));
    double mc_err, mc = monte_carlo(400000, 0x5eed511dULL, &mc_err);
    fprintf(stderr, "  threshold |g_t|/|g_n| %.5f: closed form %.5f, Monte "
                    "Carlo %.5f +- %.5f\n",
            X, closed, mc, mc_err);
    CHECK_SIGMA(mc, closed, 4.0, mc_err, 0.002, "Monte Carlo against the "
                "closed form");

    rg_params p;
    rgs_params_default(&p);
    p.N = NPART, p.phi = 0.01, p.e = E, p.beta = BETA0, p.kappa = KAPPA;
    p.mu = MU, p.shear = 0.0, p.T0 = 1.0;
    uint64_t gen = 0x51d1e5ULL, ncoll = 0, nslid = 0;
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *v = malloc((size_t)N * sizeof *v),
            *w = malloc((size_t)N * sizeof *w);
    double sdw = sqrt(p.T0 / (0.25 * KAPPA));
    char err[256] = "";
    /* one set of positions for every start: which pairs meet first
     * depends on them, but given the contact normal the pair's velocities
     * are weighted by the approach speed alone, whatever the positions,
     * as long as they do not depend on the velocities */
    p.seed = 1000;
    rg_sim *s0 = NULL;
    CHECK(rgs_create(&p, &s0, err, sizeof err) == RG_OK, "%s", err);
    if (!s0) return;
    rgs_state(s0, r, NULL, NULL);
    rgs_destroy(s0);
    for (int k = 0; k < NSTART; k++) {
        rg_sim *s = NULL;
        for (int i = 0; i < N; i++) {
            v[i] = gauss3(&gen, sqrt(p.T0));
            w[i] = gauss3(&gen, sdw);
        }
        s = NULL;
        CHECK(rgs_create_state(&p, r, v, w, &s, err, sizeof err) == RG_OK,
              "%s", err);
        if (!s) break;
        uint64_t end = (uint64_t)(CPP * N / 2);
        while (rgs_collisions(s) < end)
            if (rgs_step(s, NULL) != RG_OK) break;
        CHECK(rgs_collisions(s) == end, "start %d: %llu collisions", k,
              (unsigned long long)rgs_collisions(s));
        ncoll += rgs_collisions(s);
        nslid += rgs_sliding(s);
        rgs_destroy(s);
    }
    free(r), free(v), free(w);
    double f = (double)nslid / (double)ncoll;
    double ferr = sqrt(closed * (1.0 - closed) / (double)ncoll);
    fprintf(stderr, "  the gas: %llu of %llu collisions slid: %.5f +- %.5f "
                    "(%+.2f sigma); a threshold 5 %% off would give %.5f or "
                    "%.5f\n",
            (unsigned long long)nslid, (unsigned long long)ncoll, f, ferr,
            (f - closed) / ferr,
            1.0 / (1.0 + 1.05 * 1.05 * X * X * KAPPA / (1.0 + KAPPA)),
            1.0 / (1.0 + X * X / 1.1025 * KAPPA / (1.0 + KAPPA)));
    /* at most 0.005, a fifth of what a 5 % error of the threshold moves */
    CHECK_SIGMA(f, closed, 3.0, ferr, 0.005, "sliding fraction of the gas");
}

static const rgt_case cases[] = {
    {"sliding_fraction", t_sliding_fraction},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
