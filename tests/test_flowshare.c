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
 * And the run's flow watch in its blob (run.h): a free-cooling run's
 * shares survive a checkpoint exactly, a 1RGSRUN6 blob (the same without
 * the watch) reads with the watch unset and goes on bit for bit, and a
 * sheared run watches nothing.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flowshare.h"
#include "harness.h"
#include "rng.h"
#include "run.h"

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
        rga_flowshare_result res, fine, coarse;
        CHECK(rga_flowshare(N, r, v, m, RGT_CUBE(L), n, &res, NULL, err,
                            sizeof err) == RG_OK,
              "%s", err);
        /* the same grid as the coarse one of twice the cells per side */
        CHECK(rga_flowshare(N, r, v, m, RGT_CUBE(L), 2 * n, &fine, &coarse, err,
                            sizeof err) == RG_OK,
              "%s", err);
        CHECK(fabs(coarse.share - res.share) <= 1e-12 * res.share &&
                  coarse.expected == res.expected &&
                  coarse.occupied == res.occupied &&
                  fabs(coarse.energy - fine.energy) <= 1e-12 * fine.energy &&
                  fine.share >= coarse.share,
              "%s: coarse grid %.17g vs %.17g", what, coarse.share, res.share);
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
            CHECK(rga_flowshare(N, r, v, NULL, RGT_CUBE(L), n, &res, NULL, err,
                                sizeof err) ==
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
    CHECK(rga_flowshare(N, r, v, NULL, RGT_CUBE(L), 1, &res, NULL, err,
                        sizeof err) == RG_OK,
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
        CHECK(rga_flowshare(N, r, v, NULL, RGT_CUBE(L), n, &res, NULL, err,
                            sizeof err) ==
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
    CHECK(rga_flowshare(3, r, v, NULL, RGT_CUBE(10), 3, &res, &res, err,
                        sizeof err) ==
              RG_ERR_PARAM, "a coarse grid of an odd one");
    CHECK(rga_flowshare(3, r, v, NULL, RGT_CUBE(10), 0, &res, NULL, err,
                        sizeof err) ==
              RG_ERR_PARAM, "n = 0");
    CHECK(rga_flowshare(3, r, v, NULL, RGT_CUBE(10), RGA_FLOWSHARE_MAXN + 1,
                        &res, NULL, err,
                        sizeof err) == RG_ERR_PARAM, "n too large");
    CHECK(rga_flowshare(1, r, v, NULL, RGT_CUBE(10), 2, &res, NULL, err,
                        sizeof err) ==
              RG_ERR_PARAM, "N = 1");
    CHECK(rga_flowshare(3, r, v, NULL, RGT_CUBE(0), 2, &res, NULL, err,
                        sizeof err) ==
              RG_ERR_PARAM, "L = 0");
    CHECK(rga_flowshare(3, r, v, m, RGT_CUBE(10), 2, &res, NULL, err,
                        sizeof err) ==
              RG_ERR_PARAM, "mass 0");
    v[2].z = NAN;
    CHECK(rga_flowshare(3, r, v, NULL, RGT_CUBE(10), 2, &res, NULL, err,
                        sizeof err) ==
              RG_ERR_PARAM, "NaN velocity");
    /* at rest: no share (NaN), not an error */
    for (int i = 0; i < 3; i++) v[i] = rgv_make(0.5, 0.5, 0.5);
    CHECK(rga_flowshare(3, r, v, NULL, RGT_CUBE(10), 2, &res, NULL, err,
                        sizeof err) == RG_OK,
          "%s", err);
    CHECK(isnan(res.share), "at rest: share %g", res.share);
}

/* a free-cooling run at 6 collisions per particle, and its blob */
static rg_run *cooling_run(double shear, unsigned char **blob, size_t *len)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 300, c.p.phi = 0.05, c.p.shear = shear, c.p.seed = 7;
    c.warmup = 2, c.collisions = 10, c.sample_every = 0.5;
    char err[300] = "";
    rg_run *a = NULL;
    CHECK(rgrun_create(&c, &a, err, sizeof err) == RG_OK, "%s", err);
    if (!a) return NULL;
    while (rgrun_cpp(a) < 6.0)
        if (rgrun_advance(a, 200) != RG_OK) break;
    *len = rgrun_raw_size(a);
    *blob = malloc(*len);
    rgrun_raw_write(a, *blob);
    return a;
}

static void run_blob(void)
{
    unsigned char *v7;
    size_t len;
    rg_run *a = cooling_run(0.0, &v7, &len);
    if (!a) return;
    double s[2][4], t[2][4];
    for (int k = 0; k < 2; k++)
        CHECK(rgrun_flow(a, 2 + 2 * k, &s[k][0], &s[k][1], &s[k][2],
                         &s[k][3]) == 1,
              "a free-cooling run watches its flow");
    CHECK(s[0][1] == 7.0 / 299.0 && s[1][1] == 63.0 / 299.0 &&
              s[0][0] > 0 && s[0][0] <= s[0][2] && s[0][3] <= 6.0,
          "2^3: share %g of %g, max %g at %g", s[0][0], s[0][1], s[0][2],
          s[0][3]);
    char err[300] = "";
    rg_run *b = NULL, *c6 = NULL;
    CHECK(rgrun_raw_read(v7, len, &b, err, sizeof err) == RG_OK, "%s", err);
    for (int k = 0; b && k < 2; k++) {
        rgrun_flow(b, 2 + 2 * k, &t[k][0], &t[k][1], &t[k][2], &t[k][3]);
        CHECK(memcmp(s[k], t[k], sizeof s[k]) == 0, "restored %d^3", 2 + 2 * k);
    }
    /* format 6: the magic, and no flow watch after the profile sums (the
     * configuration records, the sizes flag, the initial state's kind, 46
     * driver fields and the profile sums before it) */
    uint64_t nrec, kl, vl;
    size_t at = 8;
    memcpy(&nrec, v7 + at, 8);
    at += 8;
    for (uint64_t k = 0; k < nrec && at < len; k++) {
        memcpy(&kl, v7 + at, 8);
        memcpy(&vl, v7 + at + 8 + kl, 8);
        at += 8 + kl + 8 + vl;
    }
    size_t flow = at + 8 * (1 + 1 + 46 + 2 * (size_t)rgrun_config(a)->profile_bins);
    unsigned char *v6 = malloc(len);
    memcpy(v6, v7, flow);
    memcpy(v6 + flow, v7 + flow + 72, len - flow - 72);
    const uint64_t magic6 = 0x364e555253475231ULL; /* "1RGSRUN6" */
    memcpy(v6, &magic6, 8);
    CHECK(rgrun_raw_read(v6, len - 72, &c6, err, sizeof err) == RG_OK,
          "format 6: %s", err);
    if (c6) {
        CHECK(rgrun_flow(c6, 2, NULL, NULL, NULL, NULL) == 0,
              "format 6: no flow watch yet");
        while (rgrun_advance(a, 1000) == RG_OK) {}
        while (rgrun_advance(c6, 1000) == RG_OK) {}
        size_t n = 300, na, nc;
        rg_vec3 *x = malloc(2 * n * sizeof *x);
        rgs_state(rgrun_sim(a), x, NULL, NULL);
        rgs_state(rgrun_sim(c6), x + n, NULL, NULL);
        const rg_sample *sa = rgrun_samples(a, &na), *sc = rgrun_samples(c6, &nc);
        CHECK(memcmp(x, x + n, n * sizeof *x) == 0 && na == nc &&
                  memcmp(&sa[na - 1].o, &sc[nc - 1].o, sizeof sa->o) == 0,
              "format 6 goes on bit for bit");
        double m6;
        CHECK(rgrun_flow(c6, 2, NULL, NULL, &m6, NULL) == 1 && m6 > 0,
              "format 6: watched after the resume");
        free(x);
    }
    rgrun_destroy(a);
    rgrun_destroy(b);
    rgrun_destroy(c6);
    free(v6);
    free(v7);
    /* under shear the profile is no box-scale fluctuation: not watched */
    rg_run *sh = cooling_run(1.0, &v7, &len);
    CHECK(sh && rgrun_flow(sh, 2, NULL, NULL, NULL, NULL) == 0 &&
              rgrun_flow_warning(sh)[0] == '\0',
          "a sheared run watches nothing");
    rgrun_destroy(sh);
    free(v7);
}

/* A box of sides 4 x 8 x 12 cut 4 x 4 x 4, each axis by its own side:
 * particles spread over each cell, all moving with that cell's own
 * velocity, carry all of their energy in the coarse flow (share 1, every
 * cell occupied); a particle counted in a neighbour cell lowers it. */
static void box_cells(void)
{
    enum { n = 4, PER = 5, N = n * n * n * PER };
    static rg_vec3 r[N], v[N];
    const double box[3] = {4.0, 8.0, 12.0};
    rg_rng g;
    rgrng_seed(&g, 4812);
    int i = 0;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            for (int c = 0; c < n; c++) {
                rg_vec3 u = rgv_make(rgrng_normal(&g), rgrng_normal(&g),
                                     rgrng_normal(&g));
                for (int k = 0; k < PER; k++, i++) {
                    double q[3] = {a + 0.02 + 0.96 * rgrng_uniform(&g),
                                   b + 0.02 + 0.96 * rgrng_uniform(&g),
                                   c + 0.02 + 0.96 * rgrng_uniform(&g)};
                    r[i] = rgv_make((q[0] / n - 0.5) * box[0],
                                    (q[1] / n - 0.5) * box[1],
                                    (q[2] / n - 0.5) * box[2]);
                    v[i] = u;
                }
            }
    rga_flowshare_result res;
    char err[200];
    CHECK(rga_flowshare(N, r, v, NULL, box, n, &res, NULL, err, sizeof err) ==
              RG_OK,
          "%s", err);
    CHECK(res.occupied == n * n * n, "%d cells occupied", res.occupied);
    CHECK_NEAR(res.share, 1.0, 1e-12, "share of cell-wise motion");
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"homogeneous", homogeneous},
        {"lattice_mode", lattice_mode},
        {"noisy_mode", noisy_mode},
        {"bad_input", bad_input},
        {"box_cells", box_cells},
        {"run_blob", run_blob},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}
