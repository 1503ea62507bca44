/*
 * test_paperstart.c - the start of the paper's runs: the spin
 * relaxation rate of the warm-up rule, the steady-T estimate and the
 * (T0, theta0) each point is given.
 *
 * The relaxation rate is checked against the collision rule itself, not
 * against its own formula: pairs drawn from Maxwellians at (T, theta), a
 * random contact normal, each pair weighted by its approach speed |n.v_ij|
 * (how often such a pair collides), rgc_collide applied, and the mean
 * change of one partner's rotational temperature per collision compared
 * with (4/3) q [eta_t T - (1 - q) theta], q = eta_t / kappa, within 4
 * standard errors, at several beta; the rate rgp_spin_relaxation is its
 * slope in theta. The BGK estimate of T is checked for what it must do
 * whatever its constants: T scales as shear^2, grows without bound as the
 * dissipation vanishes (as 1/(1-e^2) for smooth spheres), and is NaN with
 * none; the start of a point has theta0/T0 the closure's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "collide.h"
#include "harness.h"
#include "paper.h"
#include "rng.h"

/* Mean change of particle i's theta per collision and its standard error,
 * n pairs at (T, theta). */
static void mc_dtheta(double kappa, double beta, double T, double theta,
                      int n, unsigned long long seed, double *mean,
                      double *err)
{
    rg_rng g;
    rgrng_seed(&g, seed);
    rg_material mat = {1.0, beta, kappa, 1.0};
    double I = kappa / 4, sv = sqrt(T), sw = sqrt(theta / I);
    double sw0 = 0, s1 = 0, s2 = 0, sww = 0;
    for (int k = 0; k < n; k++) {
        rg_vec3 vi = rgv_make(sv * rgrng_normal(&g), sv * rgrng_normal(&g),
                              sv * rgrng_normal(&g));
        rg_vec3 vj = rgv_make(sv * rgrng_normal(&g), sv * rgrng_normal(&g),
                              sv * rgrng_normal(&g));
        rg_vec3 wi = rgv_make(sw * rgrng_normal(&g), sw * rgrng_normal(&g),
                              sw * rgrng_normal(&g));
        rg_vec3 wj = rgv_make(sw * rgrng_normal(&g), sw * rgrng_normal(&g),
                              sw * rgrng_normal(&g));
        rg_vec3 nn = rgv_make(rgrng_normal(&g), rgrng_normal(&g),
                              rgrng_normal(&g));
        nn = rgv_scale(nn, 1 / sqrt(rgv_norm2(nn)));
        double gn = rgv_dot(nn, rgv_sub(vi, vj));
        if (!(gn < 0)) continue; /* receding: no collision */
        double w = -gn, e0 = rgv_norm2(wi);
        rgc_collide(&mat, nn, &vi, &vj, &wi, &wj, NULL);
        double d = I * (rgv_norm2(wi) - e0) / 3; /* theta = I <w.w> / 3 */
        sw0 += w;
        s1 += w * d;
        s2 += w * d * d;
        sww += w * w;
    }
    *mean = s1 / sw0;
    /* weighted mean's error, samples independent */
    double var = s2 / sw0 - *mean * *mean;
    *err = sqrt(var * sww) / sw0;
}

static void spin_relaxation_from_the_rule(void)
{
    const double kappa = 0.4, B[4] = {-0.999, -0.5, 0.3, 1.0};
    for (int k = 0; k < 4; k++) {
        double eta = kappa * (1 + B[k]) / (2 * (1 + kappa)), q = eta / kappa;
        double T = 1.0, th = 0.3, m, e;
        mc_dtheta(kappa, B[k], T, th, 400000, 11 + (unsigned)k, &m, &e);
        double want = 4.0 / 3.0 * q * (eta * T - (1 - q) * th);
        char what[64];
        snprintf(what, sizeof what, "d theta per collision, beta %g", B[k]);
        CHECK_SIGMA(m, want, 4.0, e, 0.05 * fabs(want) + 1e-6, what);
        /* no translation: the decay rate of theta is the relaxation rate */
        mc_dtheta(kappa, B[k], 1e-12, 1.0, 400000, 21 + (unsigned)k, &m, &e);
        snprintf(what, sizeof what, "relaxation rate, beta %g", B[k]);
        CHECK_SIGMA(-m, rgp_spin_relaxation(kappa, B[k]), 4.0, e,
                    0.05 * rgp_spin_relaxation(kappa, B[k]) + 1e-6, what);
    }
    CHECK(rgp_spin_relaxation(0.4, -1.0) == 0.0, "smooth spins never relax");
}

static void steady_T_estimate(void)
{
    double T1 = rgp_steady_T(0.01, 0.4, 1.0, 0.9, 0.0);
    double T2 = rgp_steady_T(0.01, 0.4, 2.0, 0.9, 0.0);
    CHECK(T1 > 0 && isfinite(T1), "T %g", T1);
    CHECK_NEAR(T2 / T1, 4.0, 1e-12, "T scales as shear^2");
    /* smooth spheres near e = 1: T (1 - e^2) tends to a constant */
    double a = rgp_steady_T(0.01, 0.4, 1.0, 0.999, -1.0) * (1 - 0.999 * 0.999);
    double b = rgp_steady_T(0.01, 0.4, 1.0, 0.9999, -1.0) * (1 - 0.9999 * 0.9999);
    CHECK_NEAR(a / b, 1.0, 2e-3, "T ~ 1/(1-e^2) as e -> 1");
    /* more dissipation, colder: T falls with 1 - e^2 */
    CHECK(rgp_steady_T(0.01, 0.4, 1.0, 0.5, 0.0) < T1, "T falls with e");
    CHECK(isnan(rgp_steady_T(0.01, 0.4, 1.0, 1.0, 1.0)), "no dissipation: NaN");
    CHECK(isnan(rgp_steady_T(0.01, 0.4, 1.0, 1.0, -1.0)), "smooth elastic: NaN");
}

static void point_start_and_warmup(void)
{
    rgp_cfg c;
    rgp_cfg_init(&c, &RGP_MODES[0], 8000, NAN, NAN, 1);
    double T0, th0;
    rgp_point_start(&c, 0.5, -0.999, &T0, &th0);
    CHECK(T0 > 1 && fabs(th0 / T0 - 0.4 * 0.001 / (1.8 + 0.999)) < 1e-3 * th0 / T0,
          "theta0/T0 the closure's: %g / %g", th0, T0);
    rgp_point_start(&c, 1.0, 1.0, &T0, &th0);
    CHECK(T0 == 1 && th0 == 1, "heating point: the default start");
    /* beta = -0.999: the spins' 5 / rate exceeds the quick cap */
    CHECK(rgp_point_warmup(&c, 0.5, -0.999) == c.warmup_cap, "quick, smooth");
    CHECK(rgp_point_warmup(&c, 0.5, 0.0) == c.warmup, "quick, beta 0");
    rgp_cfg f;
    rgp_cfg_init(&f, &RGP_MODES[1], 8000, NAN, NAN, 1);
    CHECK_NEAR(rgp_point_warmup(&f, 0.5, -0.999),
               ceil(5 / rgp_spin_relaxation(0.4, -0.999)), 0, "full, smooth");
    /* the tails preset: 8 points at N only, e outer */
    rgp_cfg t;
    rgp_cfg_init_tails(&t, 8000, NAN, NAN, 1);
    CHECK(rgp_npoints(&t) == 8 && rgp_is_tails(&t), "tails points");
    long N;
    const char *e, *b;
    rgp_point(&t, 6, &N, &e, &b);
    CHECK(N == 8000 && strcmp(e, "0.5") == 0 && strcmp(b, "-0.999") == 0,
          "point 6: %ld %s %s", N, e, b);
    CHECK(t.collisions == 60000 && strcmp(t.mode, "tails") == 0, "preset");
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"spin_relaxation_from_the_rule", spin_relaxation_from_the_rule},
        {"steady_T_estimate", steady_T_estimate},
        {"point_start_and_warmup", point_start_and_warmup},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}
