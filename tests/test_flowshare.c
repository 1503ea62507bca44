/*
 * test_flowshare.c - the box-scale flow's share of the kinetic energy
 * (flowshare.h) on configurations whose answer is known:
 *   - a homogeneous gas (uniform positions, Gaussian velocities at one
 *     temperature, equal or unequal masses, any drift): the mean share over
 *     many configurations is (K - 1)/(N - 1), within 4 standard errors;
 *   - a lattice gas carrying the mode v = A sin(2 pi y / L) x_hat with no
 *     noise: every cell of 2 or 4 per side along y averages the mode over
 *     M/2 or M/4 lattice rows, sum_j sin((2 j + 1) pi / M) over half a
 *     wavelength being 1 / sin(pi / M), so the share is exactly
 *     8 / (M sin(pi / M))^2 (-> 8 / pi^2 as M grows);
 *   - the same mode on random positions with thermal noise sigma: share
 *     ((4/pi^2) A^2 + 3 sigma^2 (K-1)/N) / (A^2/2 + 3 sigma^2) to sampling
 *     error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "flowshare.h"
#include "harness.h"
#include "rng.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* N uniform positions in a box of side L, shifted by whole boxes so that
 * the periodic wrap is exercised */
static void positions(rg_rng *g, int N, double L, rg_vec3 *r)
{
    for (int i = 0; i < N; i++) {
        double s = (double)(i % 3 - 1) * L;
        r[i] = rgv_make((rgrng_uniform(g) - 0.5) * L + s,
                        (rgrng_uniform(g) - 0.5) * L - s,
                        (rgrng_uniform(g) - 0.5) * L);
    }
}

/* mean share / expected over many homogeneous configurations, with masses
 * m (NULL: 1) and velocities of variance T / m */
static void homogeneous_case(const double *m, int n, const char *what)
{
    enum { N = 2000, CONF = 400 };
    static rg_vec3 r[N], v[N];
    const double L = 41.7, T = 0.385;
    const rg_vec3 drift = {2.385, -1.13, 0.27};
    rg_rng g;
    rgrng_seed(&g, 2385);
    double s = 0.0, s2 = 0.0, expected = 0.0;
    char err[200];
    for (int c = 0; c < CONF; c++) {
        positions(&g, N, L, r);
        for (int i = 0; i < N; i++) {
            double sd = sqrt(T / (m ? m[i] : 1.0));
            v[i] = rgv_make(drift.x + sd * rgrng_normal(&g),
                            drift.y + sd * rgrng_normal(&g),
                            drift.z + sd * rgrng_normal(&g));
        }
        rga_flowshare_result res;
        CHECK(rga_flowshare(N, r, v, m, L, n, &res, err, sizeof err) == RG_OK,
              "%s", err);
        CHECK(res.occupied == n * n * n, "%s: %d cells occupied", what,
              res.occupied);
        expected = res.expected;
        double x = res.share / res.expected;
        s += x;
        s2 += x * x;
    }
    double mean = s / CONF, sd = sqrt((s2 / CONF - mean * mean) / (CONF - 1));
    CHECK_NEAR(expected, (n * n * n - 1.0) / (N - 1.0), 1e-15, what);
    CHECK_SIGMA(mean, 1.0, 4.0, sd, 0.05, what);
}

static void homogeneous(void)
{
    homogeneous_case(NULL, 2, "unit masses, 2^3 cells");
    homogeneous_case(NULL, 4, "unit masses, 4^3 cells");
    static double m[2000];
    for (int i = 0; i < 2000; i++) m[i] = i % 2 ? 4.2 : 0.73;
    homogeneous_case(m, 2, "masses 0.73 and 4.2, 2^3 cells");
}

/* the lattice mode: M rows along `along` (y or z), 4 x 4 across; the
 * mode's velocity along `comp` */
static void lattice_mode(void)
{
    enum { M = 20, Q = 4, N = M * Q * Q };
    static rg_vec3 r[N], v[N];
    const double L = 17.3, A = 2.385;
    char err[200];
    for (int along = 1; along <= 2; along++) {
        int k = 0;
        for (int a = 0; a < Q; a++)
            for (int b = 0; b < Q; b++)
                for (int j = 0; j < M; j++, k++) {
                    double q = -L / 2 + (j + 0.5) * L / M;
                    double p1 = -L / 2 + (a + 0.5) * L / Q;
                    double p2 = -L / 2 + (b + 0.5) * L / Q;
                    double u = A * sin(2 * M_PI * q / L);
                    /* along y: v_x = u; along z: v_y = u; plus a drift */
                    r[k] = along == 1 ? rgv_make(p1, q, p2)
                                      : rgv_make(p1, p2, q);
                    v[k] = along == 1 ? rgv_make(u - 0.61, 1.7, 0.0)
                                      : rgv_make(-0.61, u + 1.7, 0.0);
                }
        double want = 8.0 / pow(M * sin(M_PI / M), 2);
        for (int n = 2; n <= 4; n += 2) {
            rga_flowshare_result res;
            CHECK(rga_flowshare(N, r, v, NULL, L, n, &res, err, sizeof err) ==
                      RG_OK,
                  "%s", err);
            CHECK_NEAR(res.share, want, 1e-12, "lattice mode share");
            CHECK_NEAR(res.energy, 0.5 * N * A * A / 2, 1e-9 * N,
                       "lattice mode energy");
            CHECK(res.occupied == n * n * n, "%d occupied", res.occupied);
        }
    }
    /* one cell: no flow beyond the mean, and a homogeneous value of 0 */
    rga_flowshare_result res;
    CHECK(rga_flowshare(N, r, v, NULL, L, 1, &res, err, sizeof err) == RG_OK,
          "%s", err);
    CHECK(fabs(res.share) < 1e-14 && res.expected == 0.0,
          "one cell: share %g, expected %g", res.share, res.expected);
}

static void noisy_mode(void)
{
    enum { N = 40000 };
    static rg_vec3 r[N], v[N];
    const double L = 74.8, A = 2.385, sig = 0.7;
    rg_rng g;
    rgrng_seed(&g, 77);
    positions(&g, N, L, r);
    for (int i = 0; i < N; i++) {
        double y = r[i].y; /* any image: the mode is periodic */
        v[i] = rgv_make(A * sin(2 * M_PI * y / L) + sig * rgrng_normal(&g),
                        sig * rgrng_normal(&g), sig * rgrng_normal(&g));
    }
    char err[200];
    for (int n = 2; n <= 4; n += 2) {
        rga_flowshare_result res;
        CHECK(rga_flowshare(N, r, v, NULL, L, n, &res, err, sizeof err) ==
                  RG_OK,
              "%s", err);
        double K = n * n * n;
        double want = (4 / (M_PI * M_PI) * A * A + 3 * sig * sig * (K - 1) / N) /
                      (A * A / 2 + 3 * sig * sig);
        CHECK_NEAR(res.share, want, 0.005, "noisy mode share");
        CHECK(res.share > 50 * res.expected, "share %g vs homogeneous %g",
              res.share, res.expected);
    }
}

static void bad_input(void)
{
    rg_vec3 r[3] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
    rg_vec3 v[3] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 0}};
    double m[3] = {1, 0, 1};
    rga_flowshare_result res;
    char err[200];
    CHECK(rga_flowshare(3, r, v, NULL, 10, 0, &res, err, sizeof err) ==
              RG_ERR_PARAM, "n = 0");
    CHECK(rga_flowshare(3, r, v, NULL, 10, RGA_FLOWSHARE_MAXN + 1, &res, err,
                        sizeof err) == RG_ERR_PARAM, "n too large");
    CHECK(rga_flowshare(1, r, v, NULL, 10, 2, &res, err, sizeof err) ==
              RG_ERR_PARAM, "N = 1");
    CHECK(rga_flowshare(3, r, v, NULL, 0, 2, &res, err, sizeof err) ==
              RG_ERR_PARAM, "L = 0");
    CHECK(rga_flowshare(3, r, v, m, 10, 2, &res, err, sizeof err) ==
              RG_ERR_PARAM, "mass 0");
    v[2].z = NAN;
    CHECK(rga_flowshare(3, r, v, NULL, 10, 2, &res, err, sizeof err) ==
              RG_ERR_PARAM, "NaN velocity");
    /* at rest: no share (NaN), not an error */
    for (int i = 0; i < 3; i++) v[i] = rgv_make(0.5, 0.5, 0.5);
    CHECK(rga_flowshare(3, r, v, NULL, 10, 2, &res, err, sizeof err) == RG_OK,
          "%s", err);
    CHECK(isnan(res.share), "at rest: share %g", res.share);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"homogeneous", homogeneous},
        {"lattice_mode", lattice_mode},
        {"noisy_mode", noisy_mode},
        {"bad_input", bad_input},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}
