/*
 * test_tmode.c - the box's longest-wavelength modes and the shear mode's
 * linear theory (tmode.h) on data whose answer is known:
 *   - a Maxwellian gas (uniform positions, Gaussian velocities, equal and
 *     unequal masses, a drift): every mode energy E_ab and the density
 *     S_a average 1 over many configurations, within 4 standard errors;
 *   - a noise-free lattice carrying u = A sin(2 pi y / L + p) x_hat: the
 *     lattice sums make |w_yx| = A/2 and every other mode 0 exactly, so
 *     E_yx = N A^2 / (4 T) with T = A^2 / 6 (to 1e-10);
 *   - the same shear on random positions with thermal noise sigma: E_yx =
 *     N (A^2/4) / T to sampling error, the other transverse modes near 1;
 *   - a density wave n(x) ~ 1 + eps cos(2 pi x / L): S_x = N eps^2 / 4 to
 *     sampling error;
 *   - bad input refused;
 *   - the theory: the shear stress's rate h in its limits (smooth: (1+e)
 *     (3-e)/5; elastic perfectly rough: Pidduck's 6 (1+kappa)^2 /
 *     (6 + 13 kappa)), the critical size and the growth rate at one point
 *     by hand, no instability without dissipation; and h against the
 *     engine's collision rule: the collision integral of m v_x v_y over a
 *     sheared Maxwellian, sampled by Monte Carlo with the pairs of
 *     rgc_collide, within 1 % at four (e, beta, theta/T).
 * Seeds fixed; about 1 s at -O2.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "collide.h"
#include "harness.h"
#include "rng.h"
#include "tmode.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void positions(rg_rng *g, int N, double L, rg_vec3 *r)
{
    for (int i = 0; i < N; i++) {
        double s = (double)(i % 3 - 1) * L; /* other periodic images */
        r[i] = rgv_make((rgrng_uniform(g) - 0.5) * L + s,
                        (rgrng_uniform(g) - 0.5) * L - s,
                        (rgrng_uniform(g) - 0.5) * L);
    }
}

/* mean E_ab and S_a over many Maxwellian configurations */
static void maxwell_case(int unequal)
{
    enum { N = 3000, CONF = 300 };
    static rg_vec3 r[N], v[N];
    static double m[N];
    const double L = 37.3, T = 0.385;
    rg_rng g;
    rgrng_seed(&g, 2385 + (uint64_t)unequal);
    for (int i = 0; i < N; i++) m[i] = unequal ? (i % 2 ? 2.7 : 0.6) : 1.0;
    double sE[3][3] = {{0}}, sE2[3][3] = {{0}}, sS[3] = {0}, sS2[3] = {0};
    double sT = 0.0;
    char err[200];
    for (int c = 0; c < CONF; c++) {
        positions(&g, N, L, r);
        for (int i = 0; i < N; i++) {
            double sd = sqrt(T / m[i]);
            v[i] = rgv_make(1.3 + sd * rgrng_normal(&g),
                            -0.41 + sd * rgrng_normal(&g),
                            sd * rgrng_normal(&g));
        }
        rga_tmode_result res;
        CHECK(rga_tmode(N, r, v, unequal ? m : NULL, RGT_CUBE(L), &res, err,
                        sizeof err) == RG_OK,
              "%s", err);
        for (int a = 0; a < 3; a++) {
            for (int b = 0; b < 3; b++) {
                sE[a][b] += res.E[a][b];
                sE2[a][b] += res.E[a][b] * res.E[a][b];
            }
            sS[a] += res.S[a];
            sS2[a] += res.S[a] * res.S[a];
        }
        sT += res.T;
    }
    char what[64];
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            double mean = sE[a][b] / CONF;
            double se = sqrt((sE2[a][b] / CONF - mean * mean) / (CONF - 1));
            snprintf(what, sizeof what, "E[%d][%d]%s", a, b,
                     unequal ? " unequal masses" : "");
            CHECK_SIGMA(mean, 1.0, 4.0, se, 0.1, what);
        }
        double mean = sS[a] / CONF;
        double se = sqrt((sS2[a] / CONF - mean * mean) / (CONF - 1));
        snprintf(what, sizeof what, "S[%d]", a);
        CHECK_SIGMA(mean, 1.0, 4.0, se, 0.1, what);
    }
    CHECK_NEAR(sT / CONF, T, 0.01 * T, "T");
    printf("  maxwellian%s: E[1][0] %.4f E[0][0] %.4f S[2] %.4f over %d "
           "configurations\n",
           unequal ? " (unequal masses)" : "", sE[1][0] / CONF,
           sE[0][0] / CONF, sS[2] / CONF, CONF);
}

static void t_maxwellian(void)
{
    maxwell_case(0);
    maxwell_case(1);
}

/* u = A sin(k y + p) x_hat on an M^3 lattice, no noise: exact */
static void t_lattice(void)
{
    enum { M = 12, N = M * M * M };
    static rg_vec3 r[N], v[N];
    const double L = 23.85, A = 0.73, p = 0.4;
    int i = 0;
    for (int a = 0; a < M; a++)
        for (int b = 0; b < M; b++)
            for (int c = 0; c < M; c++, i++) {
                double y = (b + 0.3) * L / M - 0.5 * L;
                r[i] = rgv_make((a + 0.1) * L / M - 0.5 * L + (a % 2) * L, y,
                                (c + 0.6) * L / M - 0.5 * L);
                v[i] = rgv_make(A * sin(2 * M_PI * y / L + p), 0.0, 0.0);
            }
    rga_tmode_result res;
    char err[200];
    CHECK(rga_tmode(N, r, v, NULL, RGT_CUBE(L), &res, err, sizeof err) == RG_OK,
          "%s",
          err);
    double T = A * A / 6.0;
    CHECK_NEAR(res.T, T, 1e-12, "T of the shear flow");
    CHECK_NEAR(hypot(res.re[1][0], res.im[1][0]), A / 2, 1e-12, "|w_yx|");
    CHECK_NEAR(res.E[1][0], N * A * A / (4 * T), 1e-10 * N, "E_yx");
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++)
            if (!(a == 1 && b == 0))
                CHECK_NEAR(res.E[a][b], 0.0, 1e-10, "the other modes");
        CHECK_NEAR(res.S[a], 0.0, 1e-10, "a lattice's density modes");
    }
    CHECK_NEAR(res.perp, N * A * A / (4 * T) / 6, 1e-10 * N, "perp");
}

/* A box of unequal sides: u = A sin(k_y y + p) x_hat along the long axis y
 * and u = B sin(k_z z) y_hat along z on an Mx x My x Mz lattice, each k_a =
 * 2 pi / L_a of its own side; exact */
static void t_lattice_box(void)
{
    enum { MX = 6, MY = 15, MZ = 9, N = MX * MY * MZ };
    static rg_vec3 r[N], v[N];
    const double box[3] = {7.35, 18.6, 11.1}, A = 0.73, B = 0.41, p = 0.4;
    int i = 0;
    for (int a = 0; a < MX; a++)
        for (int b = 0; b < MY; b++)
            for (int c = 0; c < MZ; c++, i++) {
                double x = (a + 0.1) * box[0] / MX - 0.5 * box[0];
                double y = (b + 0.3) * box[1] / MY - 0.5 * box[1];
                double z = (c + 0.6) * box[2] / MZ - 0.5 * box[2];
                r[i] = rgv_make(x, y, z);
                v[i] = rgv_make(A * sin(2 * M_PI * y / box[1] + p),
                                B * sin(2 * M_PI * z / box[2]), 0.0);
            }
    rga_tmode_result res;
    char err[200];
    CHECK(rga_tmode(N, r, v, NULL, box, &res, err, sizeof err) == RG_OK,
          "%s", err);
    double T = (A * A + B * B) / 6.0;
    CHECK_NEAR(res.T, T, 1e-12, "T of the two shear flows");
    CHECK_NEAR(res.E[1][0], N * A * A / (4 * T), 1e-10 * N,
               "E_yx at k = 2 pi / LY");
    CHECK_NEAR(res.E[2][1], N * B * B / (4 * T), 1e-10 * N,
               "E_zy at k = 2 pi / LZ");
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++)
            if (!(a == 1 && b == 0) && !(a == 2 && b == 1))
                CHECK_NEAR(res.E[a][b], 0.0, 1e-10, "the other modes");
        CHECK_NEAR(res.S[a], 0.0, 1e-10, "a lattice's density modes");
    }
}

/* the same shear on random positions with noise sigma */
static void t_noisy_shear(void)
{
    enum { N = 20000 };
    static rg_vec3 r[N], v[N];
    const double L = 51.7, A = 0.1, sigma = 0.62;
    rg_rng g;
    rgrng_seed(&g, 77);
    positions(&g, N, L, r);
    for (int i = 0; i < N; i++)
        v[i] = rgv_make(A * sin(2 * M_PI * r[i].y / L) + sigma * rgrng_normal(&g),
                        sigma * rgrng_normal(&g), sigma * rgrng_normal(&g));
    rga_tmode_result res;
    char err[200];
    CHECK(rga_tmode(N, r, v, NULL, RGT_CUBE(L), &res, err, sizeof err) == RG_OK,
          "%s",
          err);
    double T = sigma * sigma + A * A / 6.0;
    double want = N * A * A / (4 * T);
    /* |w|^2 = |A/2 + z|^2 with z complex Gaussian of variance T / N:
     * E = want + 2 sqrt(want) Re z' + |z'|^2, z' of unit variance */
    CHECK_NEAR(res.E[1][0], want, 4 * sqrt(2 * want) + 10, "E_yx, noisy");
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            if (!(a == 1 && b == 0))
                CHECK(res.E[a][b] < 12.0, "noise mode E[%d][%d] = %g", a, b,
                      res.E[a][b]);
    printf("  noisy shear: E_yx %.1f (want %.1f), E_zx %.3f\n", res.E[1][0],
           want, res.E[2][0]);
}

/* positions with density 1 + eps cos(k x), by rejection */
static void t_density(void)
{
    enum { N = 20000 };
    static rg_vec3 r[N], v[N];
    const double L = 44.0, eps = 0.3;
    rg_rng g;
    rgrng_seed(&g, 91);
    for (int i = 0; i < N;) {
        double x = (rgrng_uniform(&g) - 0.5) * L;
        if (rgrng_uniform(&g) * (1 + eps) > 1 + eps * cos(2 * M_PI * x / L))
            continue;
        r[i] = rgv_make(x, (rgrng_uniform(&g) - 0.5) * L,
                        (rgrng_uniform(&g) - 0.5) * L);
        v[i] = rgv_make(rgrng_normal(&g), rgrng_normal(&g), rgrng_normal(&g));
        i++;
    }
    rga_tmode_result res;
    char err[200];
    CHECK(rga_tmode(N, r, v, NULL, RGT_CUBE(L), &res, err, sizeof err) == RG_OK,
          "%s",
          err);
    double want = N * eps * eps / 4;
    CHECK_NEAR(res.S[0], want, 4 * sqrt(2 * want) + 10, "S_x of the wave");
    CHECK(res.S[1] < 12 && res.S[2] < 12, "S_y %g S_z %g", res.S[1], res.S[2]);
    printf("  density wave: S_x %.1f (want %.1f)\n", res.S[0], want);
}

static void t_bad(void)
{
    rg_vec3 r[2] = {{0, 0, 0}, {1, 0, 0}}, v[2] = {{1, 0, 0}, {-1, 0, 0}};
    double m[2] = {1, 0};
    rga_tmode_result res;
    char err[200];
    CHECK(rga_tmode(1, r, v, NULL, RGT_CUBE(5), &res, err,
                    sizeof err) == RG_ERR_PARAM,
          "N 1");
    CHECK(rga_tmode(2, r, v, NULL, RGT_CUBE(0), &res, err,
                    sizeof err) == RG_ERR_PARAM,
          "L 0");
    CHECK(rga_tmode(2, r, v, m, RGT_CUBE(5), &res, err,
                    sizeof err) == RG_ERR_PARAM,
          "mass 0");
    v[1].y = NAN;
    CHECK(rga_tmode(2, r, v, NULL, RGT_CUBE(5), &res, err,
                    sizeof err) == RG_ERR_PARAM,
          "NaN");
    v[0] = v[1] = rgv_make(0.3, 0, 0);
    CHECK(rga_tmode(2, r, v, NULL, RGT_CUBE(5), &res, err,
                    sizeof err) == RG_ERR_PARAM,
          "T 0");
    rga_tmode_theory_result th;
    CHECK(rga_tmode_theory(1.1, 0, 0.4, 0.01, 100, &th, err, sizeof err) ==
              RG_ERR_PARAM,
          "e 1.1");
    CHECK(rga_tmode_theory(0.9, 0, 0.4, 0.6, 100, &th, err, sizeof err) ==
              RG_ERR_PARAM,
          "phi 0.6");
}

/* The collision rate of the shear stress by Monte Carlo: pairs from a
 * Maxwellian with <v_x v_y> = eps T and spins of temperature r T, collided
 * by rgc_collide at a uniformly random n with weight |g.n| when they
 * approach. The production of sum m v_x v_y over the collision frequency
 * gives h = -<w d(v_x v_y)> / (2 <w> eps T). The sheared and mirrored
 * (-eps) distributions share their random numbers, which cancels most of
 * the isotropic noise. */
static double mc_stress_rate(double e, double beta, double kappa, double r,
                             long samples, uint64_t seed)
{
    const double T = 1.0, eps = 0.05, I = kappa / 4;
    rg_material mat = {e, beta, kappa, 1.0};
    rg_rng g;
    rgrng_seed(&g, seed);
    double sw = 0.0, swd = 0.0;
    for (long s = 0; s < samples; s++) {
        double z[2][3], o[2][3];
        for (int p = 0; p < 2; p++)
            for (int c = 0; c < 3; c++) {
                z[p][c] = sqrt(T) * rgrng_normal(&g);
                o[p][c] = sqrt(r * T / I) * rgrng_normal(&g);
            }
        double ct = 2 * rgrng_uniform(&g) - 1, ph = 2 * M_PI * rgrng_uniform(&g);
        double st = sqrt(1 - ct * ct);
        rg_vec3 n = rgv_make(st * cos(ph), st * sin(ph), ct);
        for (int sign = -1; sign <= 1; sign += 2) {
            double h = 0.5 * sign * eps; /* v = (1 + h (xy + yx)) z */
            rg_vec3 vi = rgv_make(z[0][0] + h * z[0][1], z[0][1] + h * z[0][0],
                                  z[0][2]);
            rg_vec3 vj = rgv_make(z[1][0] + h * z[1][1], z[1][1] + h * z[1][0],
                                  z[1][2]);
            rg_vec3 wi = rgv_make(o[0][0], o[0][1], o[0][2]);
            rg_vec3 wj = rgv_make(o[1][0], o[1][1], o[1][2]);
            double gn = rgv_dot(rgv_sub(vi, vj), n);
            if (!(gn < 0)) continue; /* n from j to i: approaching */
            double before = vi.x * vi.y + vj.x * vj.y;
            rgc_collide(&mat, n, &vi, &vj, &wi, &wj, NULL);
            double d = vi.x * vi.y + vj.x * vj.y - before;
            sw += -gn;
            swd += sign * (-gn) * d; /* the mirrored case counts with -1 */
        }
    }
    /* sw sums both signs (2 <w> per sample), swd = <w d>_+ - <w d>_- */
    return -swd / (2 * sw * eps * T);
}

static void t_theory(void)
{
    const double kappa = 0.4;
    for (double e = 0.0; e <= 1.0; e += 0.25)
        CHECK_NEAR(rga_tmode_stress_rate(kappa, e, -1.0, 3.7),
                   (1 + e) * (3 - e) / 5, 1e-14, "smooth h");
    CHECK_NEAR(rga_tmode_stress_rate(kappa, 1.0, 1.0, 1.0),
               0.8 * (6 + 13 * kappa) / (6 * (1 + kappa) * (1 + kappa)),
               1e-14, "Pidduck");
    char err[200];
    rga_tmode_theory_result th;
    CHECK(rga_tmode_theory(1.0, -1.0, kappa, 0.01, 300, &th, err,
                           sizeof err) == RG_OK,
          "%s", err);
    CHECK(th.zeta == 0 && th.kc == 0 && isinf(th.Lc) && th.s_perp < 0,
          "elastic smooth: zeta %g kc %g", th.zeta, th.kc);
    CHECK(rga_tmode_theory(1.0, 1.0, kappa, 0.01, 300, &th, err,
                           sizeof err) == RG_OK,
          "%s", err);
    CHECK_NEAR(th.zeta, 0.0, 1e-15, "elastic perfectly rough zeta");
    /* e 0.8, beta 0, phi 0.01 by hand: r = 0.84604, zeta = 0.22572,
     * h = 0.80429, chi = 1.02546, F = 1.0341 */
    CHECK(rga_tmode_theory(0.8, 0.0, kappa, 0.01, 374.11, &th, err,
                           sizeof err) == RG_OK,
          "%s", err);
    double n = 0.06 / M_PI, chi = 0.995 / pow(0.99, 3);
    double F = 1 + 3.2 * 0.01 * chi + 12.18 * pow(0.01 * chi, 2);
    double D = F / (16 * M_PI * chi * chi * n * n * (th.h - th.zeta / 2));
    CHECK_NEAR(th.theta_over_T, 0.84604, 1e-4, "r");
    CHECK_NEAR(th.zeta, 0.22572, 1e-4, "zeta");
    CHECK_NEAR(th.h, 0.80429, 1e-4, "h");
    CHECK_NEAR(th.D, D, 1e-12 * D, "D");
    CHECK_NEAR(th.kc, sqrt(th.zeta / (2 * D)), 1e-12, "kc");
    double k = 2 * M_PI / 374.11;
    CHECK_NEAR(th.s_perp, th.zeta / 2 - D * k * k, 1e-14, "s_perp");
    printf("  e 0.8 beta 0 phi 0.01: zeta %.5f h %.5f D %.2f kc %.5f Lc %.1f "
           "k/kc %.3f s_perp %.5f\n",
           th.zeta, th.h, th.D, th.kc, th.Lc, k / th.kc, th.s_perp);
    /* h against the collision rule itself */
    const double pts[4][3] = {
        {0.8, 0.0, 0.846}, {0.9, 0.6, 1.3}, {0.5, -0.5, 0.2}, {1.0, 1.0, 1.0}};
    for (int p = 0; p < 4; p++) {
        double mc = mc_stress_rate(pts[p][0], pts[p][1], kappa, pts[p][2],
                                   400000, 11 + (uint64_t)p);
        double h = rga_tmode_stress_rate(kappa, pts[p][0], pts[p][1], pts[p][2]);
        printf("  h at e %.2f beta %.2f theta/T %.3f: %.5f, Monte Carlo "
               "%.5f\n",
               pts[p][0], pts[p][1], pts[p][2], h, mc);
        CHECK_NEAR(mc, h, 0.01 * h, "h against the collision rule");
    }
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"maxwellian", t_maxwellian}, {"lattice", t_lattice},
        {"lattice_box", t_lattice_box},
        {"noisy_shear", t_noisy_shear}, {"density", t_density},
        {"bad", t_bad},               {"theory", t_theory}};
    return rgt_main(argc, argv, cases, sizeof cases / sizeof *cases);
}
