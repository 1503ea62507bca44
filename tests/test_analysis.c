/*
 * test_analysis.c - unit tests of the paper's estimators (rga_).
 *
 * Every estimator is fed data whose answer is known: exact fields (cell
 * means of piecewise-constant and sheared velocities, G of a hand-made pair
 * across the Lees-Edwards boundary, coordination shells of simple cubic and
 * FCC lattices, with and without a shear offset that breaks the lattice),
 * exact expected counts (a Gaussian histogram filled with its expectation:
 * P and dP to 1e-9 of the peak, alpha = 2 to 1e-3), and random samples with
 * fixed seeds (Gaussian, stretched-exponential by an exact Gamma-variate
 * construction, uniform, Laplace, isotropic vectors, an ideal gas), where
 * the estimate must lie within a few of its own error bars of the truth.
 * The cell-list pair search is compared pair for pair with the O(N^2) loop
 * for box sizes that give 3, 4 and more cells and arbitrary offsets.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "harness.h"
#include "observe.h"
#include "rng.h"
#include "vec.h"
#include "yprofile.h"

#define PI 3.14159265358979323846

static rg_vec3 rand_normal3(rg_rng *g, double s)
{
    double x = rgrng_normal(g), y = rgrng_normal(g), z = rgrng_normal(g);
    return rgv_make(s * x, s * y, s * z);
}

static rg_vec3 rand_box(rg_rng *g, double L)
{
    double x = rgrng_uniform(g), y = rgrng_uniform(g), z = rgrng_uniform(g);
    return rgv_make(L * (x - 0.5), L * (y - 0.5), L * (z - 0.5));
}

/* Gamma(a, 1) variate: Marsaglia & Tsang, ACM TOMS 26, 363 (2000), with the
 * boost G(a) = G(a + 1) U^(1/a) for a < 1. */
static double gamma_draw(rg_rng *g, double a)
{
    if (a < 1.0) {
        double u = rgrng_uniform(g);
        return gamma_draw(g, a + 1.0) * pow(u, 1.0 / a);
    }
    double d = a - 1.0 / 3.0, c = 1.0 / sqrt(9.0 * d);
    for (;;) {
        double x, v;
        do {
            x = rgrng_normal(g);
            v = 1.0 + c * x;
        } while (v <= 0.0);
        v = v * v * v;
        double u = rgrng_uniform(g);
        if (u < 1.0 - 0.0331 * x * x * x * x) return d * v;
        if (log(u) < 0.5 * x * x + d * (1.0 - v + log(v))) return d * v;
    }
}

/* density proportional to exp(-gam |x|^al): |x| = (G / gam)^(1/al) with
 * G ~ Gamma(1/al, 1), random sign */
static double stretched_draw(rg_rng *g, double al, double gam)
{
    double x = pow(gamma_draw(g, 1.0 / al) / gam, 1.0 / al);
    return rgrng_uniform(g) < 0.5 ? -x : x;
}

static int isnan3(rg_vec3 a)
{
    return isnan(a.x) && isnan(a.y) && isnan(a.z);
}

static double dist3(rg_vec3 a, rg_vec3 b)
{
    return sqrt(rgv_norm2(rgv_sub(a, b)));
}

/* ---------------------------------------------------------------- hist */
static void test_hist(void)
{
    rga_hist *h = NULL;
    CHECK(rga_hist_create(1.0, 1.0, 4, &h) == RG_ERR_PARAM && !h, "empty range");
    CHECK(rga_hist_create(0.0, 1.0, 0, &h) == RG_ERR_PARAM, "no bins");
    CHECK(rga_hist_create(-1.5, 2.5, 8, &h) == RG_OK && h, "create");
    if (!h) return;
    CHECK_NEAR(h->width, 0.5, 1e-15, "width");
    rga_hist_add(h, -1.5, 1.0);          /* bin 0 (closed lower edge) */
    rga_hist_add(h, 0.0, 2.0);           /* bin 3, weight 2 */
    rga_hist_add(h, 2.4999999, 1.0);     /* bin 7 */
    rga_hist_add(h, 2.5, 1.0);           /* overflow (open upper edge) */
    rga_hist_add(h, -1.5000001, 0.25);   /* underflow */
    rga_hist_add(h, (double)NAN, 1.0);
    rga_hist_add(h, (double)INFINITY, 1.0);      /* overflow */
    CHECK(h->count[0] == 1.0 && h->count[3] == 2.0 && h->count[7] == 1.0,
          "bins %g %g %g", h->count[0], h->count[3], h->count[7]);
    CHECK(h->over == 2.0 && h->under == 0.25 && h->nan == 1.0, "outliers");
    CHECK_NEAR(h->total, 6.25, 1e-15, "total");
    CHECK(rga_hist_bin(h, 0.7499) == 4 && rga_hist_bin(h, 0.75) == 4 &&
              rga_hist_bin(h, -2.0) == -1 && rga_hist_bin(h, 3.0) == 8 &&
              rga_hist_bin(h, (double)NAN) == -2,
          "bin lookup");
    CHECK_NEAR(rga_hist_center(h, 3), 0.25, 1e-15, "centre");
    double in = 0.0;
    for (int k = 0; k < h->nbin; k++) in += rga_hist_density(h, k) * h->width;
    CHECK_NEAR(in, 4.0 / 6.25, 1e-15, "density normalised over all samples");
    rga_hist *h2 = NULL, *h3 = NULL;
    CHECK(rga_hist_create(-1.5, 2.5, 8, &h2) == RG_OK, "create 2");
    CHECK(rga_hist_create(-1.5, 2.5, 9, &h3) == RG_OK, "create 3");
    if (h2 && h3) {
        rga_hist_add(h2, 0.1, 1.0);
        CHECK(rga_hist_merge(h, h2) == RG_OK && h->count[3] == 3.0 &&
                  h->total == 7.25,
              "merge");
        CHECK(rga_hist_merge(h, h3) == RG_ERR_PARAM, "merge mismatch");
    }
    rga_hist_reset(h);
    CHECK(h->total == 0.0 && h->count[3] == 0.0 && h->nan == 0.0, "reset");
    rga_hist_destroy(h);
    rga_hist_destroy(h2);
    rga_hist_destroy(h3);
    rga_hist_destroy(NULL);
}

/* ---------------------------------------------------------------- cells */

/* n^3 cells of a box of side L; cell k gets k % 7 particles (so empty, lone
 * and populated cells all occur), placed strictly inside the cell. */
typedef struct {
    int N;
    rg_vec3 *r, *v, *w, *C, *Om;
    int *cell;
} cell_setup;

static int setup_cells(cell_setup *s, rg_rng *g, int n, double L)
{
    int nc = n * n * n, N = 0;
    for (int k = 0; k < nc; k++) N += k % 7;
    s->N = N;
    s->r = malloc((size_t)N * sizeof *s->r);
    s->v = malloc((size_t)N * sizeof *s->v);
    s->w = malloc((size_t)N * sizeof *s->w);
    s->C = malloc((size_t)N * sizeof *s->C);
    s->Om = malloc((size_t)N * sizeof *s->Om);
    s->cell = malloc((size_t)N * sizeof *s->cell);
    if (!s->r || !s->v || !s->w || !s->C || !s->Om || !s->cell) return -1;
    double h = L / n;
    int i = 0;
    for (int k = 0; k < nc; k++) {
        int ix = k % n, iy = (k / n) % n, iz = k / (n * n);
        for (int p = 0; p < k % 7; p++, i++) {
            double ux = 0.01 + 0.98 * rgrng_uniform(g);
            double uy = 0.01 + 0.98 * rgrng_uniform(g);
            double uz = 0.01 + 0.98 * rgrng_uniform(g);
            s->r[i] = rgv_make(-0.5 * L + (ix + ux) * h, -0.5 * L + (iy + uy) * h,
                               -0.5 * L + (iz + uz) * h);
            s->cell[i] = k;
        }
    }
    return 0;
}

static void free_cells(cell_setup *s)
{
    free(s->r);
    free(s->v);
    free(s->w);
    free(s->C);
    free(s->Om);
    free(s->cell);
}

/* Piecewise-constant v and w: cell means are the field, peculiar velocities
 * vanish, lone particles and empty cells are marked. */
static void test_cells_piecewise(void)
{
    rg_rng g;
    rgrng_seed(&g, 20080101);
    const int n = 4;
    const double L = 10.37, kappa = 0.4;
    cell_setup s;
    CHECK(setup_cells(&s, &g, n, L) == 0, "alloc");
    rg_vec3 u[64], sp[64];
    for (int k = 0; k < 64; k++) {
        u[k] = rand_normal3(&g, 3.1);
        sp[k] = rand_normal3(&g, 2.2);
    }
    for (int i = 0; i < s.N; i++) {
        s.v[i] = u[s.cell[i]];
        s.w[i] = sp[s.cell[i]];
    }
    rga_cells *c = NULL;
    CHECK(rga_cells_create(n, s.N - 1, 0, &c) == RG_OK, "create");
    CHECK(rga_cells_compute(c, s.N, s.r, s.v, s.w, RGT_CUBE(L), 0.0, kappa, s.C,
                            s.Om) ==
              RG_ERR_PARAM,
          "N above capacity refused");
    rga_cells_destroy(c);
    CHECK(rga_cells_create(n, s.N, 0, &c) == RG_OK && c, "create");
    if (!c) return;
    CHECK(rga_cells_compute(c, s.N, s.r, s.v, s.w, RGT_CUBE(L), 0.0, kappa, s.C,
                            s.Om) ==
              RG_OK,
          "compute");
    double vol = pow(L / n, 3.0);
    int nused = 0, nlone = 0, nempty = 0, bad = 0, nvalid = 0;
    for (int k = 0; k < 64; k++) {
        int m = k % 7;
        if (c->count[k] != m) bad++;
        if (fabs(c->phi[k] - m * (PI / 6.0) / vol) > 1e-14) bad++;
        if (m == 0) {
            nempty++;
            if (!isnan3(c->mean_v[k]) || !isnan3(c->mean_w[k]) || !isnan(c->T[k]))
                bad++;
            continue;
        }
        if (dist3(c->mean_v[k], u[k]) > 1e-13 || dist3(c->mean_w[k], sp[k]) > 1e-13)
            bad++;
        if (m == 1) {
            nlone++;
            if (!isnan(c->T[k]) || !isnan(c->theta[k])) bad++;
        } else {
            nused++;
            nvalid += m;
            if (!(fabs(c->T[k]) < 1e-25) || !(fabs(c->theta[k]) < 1e-25)) bad++;
        }
    }
    CHECK(bad == 0, "%d wrong cell values", bad);
    CHECK(c->nused == nused && c->nlone == nlone && c->nempty == nempty &&
              c->nvalid == nvalid,
          "cell census %d %d %d %d", c->nused, c->nlone, c->nempty, c->nvalid);
    int badp = 0;
    for (int i = 0; i < s.N; i++) {
        if (c->cell_of[i] != s.cell[i]) badp++;
        if (s.cell[i] % 7 == 1) {
            if (!isnan3(s.C[i]) || !isnan3(s.Om[i])) badp++;
        } else if (!(sqrt(rgv_norm2(s.C[i])) < 1e-13) ||
                   !(sqrt(rgv_norm2(s.Om[i])) < 1e-13)) {
            badp++;
        }
    }
    CHECK(badp == 0, "%d wrong particles", badp);
    CHECK(fabs(c->T_mean) < 1e-25 && fabs(c->theta_mean) < 1e-25, "T_mean");
    /* distributions: phi over all 64 cells, T over the used ones */
    rga_hist *hp = NULL, *ht = NULL;
    CHECK(rga_hist_create(0.0, 0.05, 50, &hp) == RG_OK, "hist");
    CHECK(rga_hist_create(-1.0, 1.0, 10, &ht) == RG_OK, "hist");
    if (hp && ht) {
        rga_cells_hist(c, hp, ht, NULL);
        CHECK(hp->total == 64.0 && ht->total == nused && ht->nan == 0.0,
              "hist totals %g %g (NaN %g)", hp->total, ht->total, ht->nan);
    }
    rga_hist_destroy(hp);
    rga_hist_destroy(ht);
    /* no spins */
    CHECK(rga_cells_compute(c, s.N, s.r, s.v, NULL, RGT_CUBE(L), 0.0, kappa,
                            s.C, s.Om) ==
              RG_OK,
          "compute without spins");
    CHECK(isnan(c->theta_mean) && isnan3(s.Om[s.N - 1]) &&
              isnan3(c->mean_w[6]) && !isnan(c->T[6]),
          "no spins: theta and Omega NaN");
    rga_cells_destroy(c);
    rga_cells_destroy(NULL);
    free_cells(&s);
}

/* v = shear y x + per-cell offset: the cell mean absorbs the profile; the
 * residual shear (y - <y>) is the peculiar velocity (scaled by sqrt(k/(k-1))
 * with RGA_CELLS_BESSEL), and RGA_CELLS_DETREND removes it. */
static void test_cells_shear(void)
{
    rg_rng g;
    rgrng_seed(&g, 7731);
    const int n = 5;
    const double L = 23.9, shear = 1.37, kappa = 2.0 / 3.0;
    cell_setup s;
    CHECK(setup_cells(&s, &g, n, L) == 0, "alloc");
    rg_vec3 u[125];
    for (int k = 0; k < 125; k++) u[k] = rand_normal3(&g, 1.7);
    for (int i = 0; i < s.N; i++) {
        s.v[i] = rgv_add(u[s.cell[i]], rgv_make(shear * s.r[i].y, 0, 0));
        s.w[i] = rgv_make(0.3 * s.r[i].z, -0.5 * shear, 0.0);
    }
    double ybar[125] = {0}, zbar[125] = {0}, vy[125] = {0}, vz[125] = {0};
    int cnt[125] = {0};
    for (int i = 0; i < s.N; i++) {
        ybar[s.cell[i]] += s.r[i].y;
        zbar[s.cell[i]] += s.r[i].z;
        cnt[s.cell[i]]++;
    }
    for (int k = 0; k < 125; k++)
        if (cnt[k]) {
            ybar[k] /= cnt[k];
            zbar[k] /= cnt[k];
        }
    for (int i = 0; i < s.N; i++) {
        int k = s.cell[i];
        vy[k] += (s.r[i].y - ybar[k]) * (s.r[i].y - ybar[k]);
        vz[k] += (s.r[i].z - zbar[k]) * (s.r[i].z - zbar[k]);
    }
    for (unsigned flags = 0; flags < 4; flags++) {
        int bessel = (flags & RGA_CELLS_BESSEL) != 0;
        double sh = (flags & RGA_CELLS_DETREND) ? 0.0 : shear; /* left in C */
        rga_cells *c = NULL;
        CHECK(rga_cells_create(n, s.N, flags, &c) == RG_OK && c, "create");
        if (!c) return;
        CHECK(rga_cells_compute(c, s.N, s.r, s.v, s.w, RGT_CUBE(L), shear,
                                kappa, s.C, s.Om) ==
                  RG_OK,
              "compute");
        int bad = 0;
        for (int k = 0; k < 125; k++) {
            if (cnt[k] == 0) continue;
            if (fabs(c->mean_v[k].x - (u[k].x + shear * ybar[k])) > 1e-12 ||
                fabs(c->mean_v[k].y - u[k].y) > 1e-12 ||
                fabs(c->mean_w[k].x - 0.3 * zbar[k]) > 1e-12)
                bad++;
            if (cnt[k] < 2) continue;
            double f = bessel ? (double)cnt[k] / (cnt[k] - 1) : 1.0;
            double T = f * sh * sh * vy[k] / (3.0 * cnt[k]);
            double th = f * (kappa / 4.0) * 0.09 * vz[k] / (3.0 * cnt[k]);
            if (fabs(c->mean_y[k] - ybar[k]) > 1e-12 ||
                fabs(c->T[k] - T) > 1e-12 * (1 + T) ||
                fabs(c->theta[k] - th) > 1e-12 * (1 + th))
                bad++;
        }
        CHECK(bad == 0, "flags %u: %d wrong cells", flags, bad);
        int badp = 0;
        for (int i = 0; i < s.N; i++) {
            int k = s.cell[i];
            if (cnt[k] < 2) continue;
            double f = bessel ? sqrt((double)cnt[k] / (cnt[k] - 1)) : 1.0;
            rg_vec3 Ce = rgv_make(f * sh * (s.r[i].y - ybar[k]), 0, 0);
            rg_vec3 Oe = rgv_make(f * 0.3 * (s.r[i].z - zbar[k]), 0, 0);
            if (dist3(s.C[i], Ce) > 1e-12 || dist3(s.Om[i], Oe) > 1e-12) badp++;
        }
        CHECK(badp == 0, "flags %u: %d wrong peculiar velocities", flags, badp);
        rga_cells_destroy(c);
    }
    free_cells(&s);
}

/* An ideal gas of the paper's size (N = 8000, phi = 0.01, 10^3 cells) with
 * Maxwellian velocities: with RGA_CELLS_BESSEL the cell-wise C has exactly the
 * gas's variance and is Gaussian (flatness 3, alpha 2); the paper's variant
 * has the variance reduced by the particle average of (1 - 1/k). */
static void test_cells_gas(void)
{
    rg_rng g;
    rgrng_seed(&g, 4242);
    const int N = 8000, nconf = 12;
    const double L = cbrt(N * (PI / 6.0) / 0.01), sig = 1.3;
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *v = malloc((size_t)N * sizeof *v);
    rg_vec3 *C0 = malloc((size_t)N * sizeof *C0),
            *C1 = malloc((size_t)N * sizeof *C1);
    rga_cells *c0 = NULL, *c1 = NULL;
    rga_vdf3 *vd = NULL;
    CHECK(rga_cells_create(RGA_CELLS_DEFAULT, N, 0, &c0) == RG_OK, "create");
    CHECK(rga_cells_create(RGA_CELLS_DEFAULT, N, RGA_CELLS_BESSEL, &c1) == RG_OK,
          "create");
    CHECK(rga_vdf3_create(rgv_make(sig, sig, sig), RGA_VDF_RANGE, RGA_VDF_NBIN,
                          &vd) == RG_OK,
          "vdf");
    if (!r || !v || !C0 || !C1 || !c0 || !c1 || !vd) return;
    double s0 = 0, s1 = 0, expect = 0;
    int nv = 0;
    for (int conf = 0; conf < nconf; conf++) {
        for (int i = 0; i < N; i++) {
            r[i] = rand_box(&g, L);
            v[i] = rand_normal3(&g, sig);
        }
        CHECK(rga_cells_compute(c0, N, r, v, NULL, RGT_CUBE(L), 0.0, 0.4, C0,
                                NULL) == RG_OK,
              "c0");
        CHECK(rga_cells_compute(c1, N, r, v, NULL, RGT_CUBE(L), 0.0, 0.4, C1,
                                NULL) == RG_OK,
              "c1");
        for (int i = 0; i < N; i++) {
            int m = c0->count[c0->cell_of[i]];
            if (m < 2) continue;
            s0 += rgv_norm2(C0[i]);
            s1 += rgv_norm2(C1[i]);
            expect += 1.0 - 1.0 / m;
            nv++;
        }
        rga_vdf3_add(vd, N, C1);
    }
    double var1 = s1 / (3.0 * nv), ratio = s0 / s1;
    CHECK_NEAR(var1, sig * sig, 4.0 * sig * sig * sqrt(2.0 / (3.0 * nv)),
               "bessel-corrected variance");
    CHECK_NEAR(ratio, expect / nv, 1e-3, "paper's variance factor <1 - 1/k>");
    rga_vdf_info info;
    static rga_vdf_bin b[RGA_VDF_NBIN];
    CHECK(rga_vdf3_result(vd, RGA_POOLED, 0.0, b, &info) == RG_OK, "pooled");
    /* independent values: the flatness error is sqrt(24 / n) */
    CHECK_SIGMA(info.flatness, 3.0, 4.0, info.flatness_err,
                1.5 * sqrt(24.0 / (3.0 * nv)), "flatness of cell C");
    rga_tail t;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, NULL, &t) == RG_OK, "tail");
    CHECK_SIGMA(t.alpha, 2.0, 3.5, t.alpha_err, 0.04, "alpha of cell C");
    free(r);
    free(v);
    free(C0);
    free(C1);
    rga_cells_destroy(c0);
    rga_cells_destroy(c1);
    rga_vdf3_destroy(vd);
}

/* ---------------------------------------------------------------- Lambda */
static void test_lambda(void)
{
    rg_rng g;
    rgrng_seed(&g, 99);
    const int N = 200000;
    rg_vec3 *C = malloc((size_t)N * sizeof *C), *O = malloc((size_t)N * sizeof *O);
    if (!C || !O) return;
    for (int i = 0; i < N; i++) {
        C[i] = rand_normal3(&g, 1.9);
        O[i] = rand_normal3(&g, 0.37);
    }
    rga_hist *h2 = NULL, *h1 = NULL;
    CHECK(rga_hist_create(0.0, 1.0, 20, &h2) == RG_OK, "hist");
    CHECK(rga_hist_create(-1.0, 1.0, 20, &h1) == RG_OK, "hist");
    int used = 0;
    double lam = rga_lambda(N, C, O, h2, h1, &used);
    /* cos Psi uniform on [-1, 1]: var cos^2 = 1/5 - 1/9 = 4/45 */
    CHECK(used == N, "used %d", used);
    CHECK_NEAR(lam, 1.0 / 3.0, 4.0 * sqrt(4.0 / 45.0 / N), "isotropic Lambda");
    int bad = 0;
    for (int k = 0; k < 20; k++)
        if (fabs(h1->count[k] - N / 20.0) > 4.5 * sqrt(N / 20.0)) bad++;
    CHECK(bad == 0, "cos Psi not uniform in %d bins", bad);
    /* cos^2 has density 1/(2 sqrt(u)): bin k holds sqrt(k+1) - sqrt(k) of
     * 1/sqrt(20) */
    bad = 0;
    for (int k = 0; k < 20; k++) {
        double e = N * (sqrt((k + 1) / 20.0) - sqrt(k / 20.0));
        if (fabs(h2->count[k] - e) > 4.5 * sqrt(e)) bad++;
    }
    CHECK(bad == 0, "cos^2 Psi distribution wrong in %d bins", bad);
    /* parallel and antiparallel: 1; perpendicular: 0; zero and NaN skipped */
    rga_hist_reset(h2);
    rga_hist_reset(h1);
    for (int i = 0; i < N; i++)
        O[i] = rgv_scale(C[i], (i % 2 ? 1.0 : -1.0) * (0.1 + rgrng_uniform(&g)));
    O[5] = rgv_make(0, 0, 0);
    C[6] = rgv_make((double)NAN, 0, 0);
    lam = rga_lambda(N, C, O, h2, h1, &used);
    CHECK(used == N - 2, "used %d", used);
    CHECK_NEAR(lam, 1.0, 1e-14, "parallel Lambda");
    CHECK(h2->count[19] == N - 2 && h2->over == 0.0, "cos^2 = 1 in the last bin");
    CHECK(h1->count[19] + h1->count[0] == N - 2 && h1->over == 0.0, "cos = +-1");
    for (int i = 0; i < N; i++)
        O[i] = rgv_cross(C[i], rand_normal3(&g, 1.0));
    C[6] = rgv_make(0.1, 0.2, 0.3);
    lam = rga_lambda(N, C, O, NULL, NULL, NULL);
    CHECK(fabs(lam) < 1e-12, "perpendicular Lambda %g", lam);
    CHECK(isnan(rga_lambda(0, C, O, NULL, NULL, &used)) && used == 0, "none: NaN");
    rga_hist_destroy(h1);
    rga_hist_destroy(h2);
    free(C);
    free(O);
}

/* ---------------------------------------------------------------- VDFs */

/* Checks that the scaled distribution of a Gaussian has dP = 0 within
 * Poisson noise: z = (count - norm gauss) / sqrt(norm gauss) in every bin
 * expecting >= 5 counts; returns the number of bins beyond 4.5 and the mean
 * z^2 in *chi. */
static int gauss_bins_off(const rga_vdf_bin *b, int nbin, double *chi, int *nb)
{
    int off = 0, n = 0;
    double s = 0.0;
    for (int k = 0; k < nbin; k++) {
        double e = b[k].norm * b[k].gauss;
        if (e < 5.0) continue;
        double z = (b[k].count - e) / sqrt(e);
        if (fabs(z) > 4.5) off++;
        s += z * z;
        n++;
    }
    *chi = n ? s / n : 0.0;
    *nb = n;
    return off;
}

static void test_vdf_gauss(void)
{
    rg_rng g;
    rgrng_seed(&g, 31415);
    const double sig = 1.37;
    const int n = 2000000;
    rga_vdf *v = NULL;
    CHECK(rga_vdf_create(1.25, RGA_VDF_RANGE, 479, &v) == RG_ERR_PARAM, "odd nbin");
    CHECK(rga_vdf_create(0.0, RGA_VDF_RANGE, 480, &v) == RG_ERR_PARAM, "scale 0");
    CHECK(rga_vdf_create(1.25, RGA_VDF_RANGE, RGA_VDF_NBIN, &v) == RG_OK && v,
          "create");
    if (!v) return;
    for (int i = 0; i < n; i++) rga_vdf_add(v, sig * rgrng_normal(&g), 1.0);
    rga_vdf_add(v, (double)NAN, 1.0);
    static rga_vdf_bin b[RGA_VDF_NBIN];
    rga_vdf_info in;
    CHECK(rga_vdf_result(v, 0.0, b, &in) == RG_OK, "result");
    CHECK(in.n == n, "samples %g", in.n);
    CHECK_NEAR(in.sigma, sig, 4.0 * sig / sqrt(2.0 * n), "sigma");
    CHECK_NEAR(in.mean, 0.0, 4.0 * sig / sqrt(n), "mean");
    CHECK_SIGMA(in.flatness, 3.0, 4.0, in.flatness_err, 1.05 * sqrt(24.0 / n),
                "flatness");
    CHECK_NEAR(in.flatness_err, sqrt(24.0 / n), 0.05 * sqrt(24.0 / n),
               "flatness error");
    CHECK_NEAR(in.skewness, 0.0, 4.0 * sqrt(6.0 / n), "skewness");
    CHECK_SIGMA(in.p0, 1.0 / sqrt(2.0 * PI), 4.0, in.p0_err,
                3e-3 / sqrt(2.0 * PI), "p0");
    CHECK_NEAR(in.bin_width, 0.05 * 1.25 / sig, 1e-3, "bin width");
    double chi;
    int nb;
    int off = gauss_bins_off(b, RGA_VDF_NBIN, &chi, &nb);
    CHECK(off == 0 && nb > 150, "dP beyond noise in %d of %d bins", off, nb);
    CHECK(chi > 0.6 && chi < 1.45, "mean z^2 of dP %g", chi); /* +-4 sd */
    /* P(0) = 1 and the tail fit */
    int k0 = RGA_VDF_NBIN / 2;
    CHECK_NEAR(0.5 * (b[k0].P + b[k0 - 1].P), 1.0, 0.02, "P near 0");
    rga_tail t;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, NULL, &t) == RG_OK, "tail fit");
    /* 2e6 values: alpha to +-0.06 and gamma to +-0.03 at 3 sigma */
    CHECK_SIGMA(t.alpha, 2.0, 3.0, t.alpha_err, 0.02, "alpha");
    CHECK_SIGMA(t.gamma, 0.5, 3.0, t.gamma_err, 0.01, "gamma");
    CHECK(t.x_lo > 1.97 && t.x_lo < 2.03 && t.x_hi > 3.5, "range %g %g", t.x_lo,
          t.x_hi);
    CHECK(t.deviance / t.dof < 1.6, "deviance/dof %g", t.deviance / t.dof);
    /* the range: folded bins from the first centred beyond 2 sigma up to the
     * first with fewer than 20 counts */
    {
        int h = RGA_VDF_NBIN / 2, j0 = 0, j = 0;
        while (0.5 * (b[h + j0].x_lo + b[h + j0].x_hi) < 2.0) j0++;
        for (j = j0; b[h + j].count + b[h - 1 - j].count >= 20.0; j++) continue;
        CHECK(t.nbin == j - j0 && t.x_lo == b[h + j0].x_lo &&
                  t.x_hi == b[h + j].x_lo,
              "fit range: %d bins [%g, %g), expected %d [%g, %g)", t.nbin, t.x_lo,
              t.x_hi, j - j0, b[h + j0].x_lo, b[h + j].x_lo);
        double cnt = 0.0;
        for (int q = j0; q < j; q++) cnt += b[h + q].count + b[h - 1 - q].count;
        CHECK(t.counts == cnt && t.dof == t.nbin - 2, "counts in range %g", t.counts);
    }
    rga_tail_opts o;
    rga_tail_defaults(&o);
    o.free_prefactor = 1;
    rga_tail tf;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, &o, &tf) == RG_OK, "free fit");
    CHECK_SIGMA(tf.alpha, 2.0, 3.0, tf.alpha_err, 0.1, "alpha (free prefactor)");
    CHECK_SIGMA(tf.c, 0.0, 3.0, tf.c_err, 0.1, "c (free prefactor)");
    CHECK(tf.alpha_err > t.alpha_err, "the free fit is less precise");
    o.free_prefactor = 0;
    o.x_max = 3.0;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, &o, &tf) == RG_OK && tf.x_hi <= 3.0 + 1e-9,
          "x_max caps the range: %g", tf.x_hi);
    o.x_max = 0.0;
    o.x_min = 7.0;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, &o, &tf) == RG_ERR_DATA, "no tail data");
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN - 2, NULL, &tf) == RG_ERR_PARAM,
          "asymmetric bins refused");
    /* merge = one accumulator with all the samples */
    rga_vdf *v2 = NULL, *v3 = NULL;
    CHECK(rga_vdf_create(1.25, RGA_VDF_RANGE, RGA_VDF_NBIN, &v2) == RG_OK, "v2");
    CHECK(rga_vdf_create(1.3, RGA_VDF_RANGE, RGA_VDF_NBIN, &v3) == RG_OK, "v3");
    if (v2 && v3) {
        rga_vdf_add(v2, 0.1, 1.0);
        CHECK(rga_vdf_merge(v2, v) == RG_OK, "merge");
        rga_vdf_info i2;
        rga_vdf_moments(v2, &i2);
        CHECK(i2.n == n + 1, "merged n");
        CHECK(rga_vdf_merge(v3, v) == RG_ERR_PARAM, "merge mismatch");
        rga_vdf_reset(v2);
        rga_vdf_moments(v2, &i2);
        CHECK(i2.n == 0.0 && isnan(i2.sigma), "reset");
        CHECK(rga_vdf_result(v2, 0.0, b, &i2) == RG_ERR_DATA, "empty: no result");
    }
    rga_vdf_destroy(v);
    rga_vdf_destroy(v2);
    rga_vdf_destroy(v3);
    rga_vdf_destroy(NULL);
}

/* Infinite statistics: each bin receives its exact expected count for 1e12
 * samples, split into two points at the bin's conditional mean +- its
 * conditional standard deviation, so that the sums of x and x^2 are exact
 * too. The scaled P then equals the bin-averaged Gaussian to 1e-6 far into
 * the tail (P = 1e-9 and below) and the fit returns alpha = 2, gamma = 1/2
 * to 1e-6: nothing in the chain (P(0) from bin averages, the bin-integrated
 * fit model) is biased by the bin width. */
static void test_vdf_exact(void)
{
    const double ntot = 1e12;
    rga_vdf *v = NULL;
    CHECK(rga_vdf_create(1.0, RGA_VDF_RANGE, RGA_VDF_NBIN, &v) == RG_OK && v,
          "create");
    if (!v) return;
    double w = 2.0 * RGA_VDF_RANGE / RGA_VDF_NBIN, is2 = 1.0 / sqrt(2.0);
    for (int k = 0; k < RGA_VDF_NBIN; k++) {
        double lo = -RGA_VDF_RANGE + k * w, hi = lo + w;
        double p = lo >= 0.0 ? 0.5 * (erfc(lo * is2) - erfc(hi * is2))
                             : 0.5 * (erfc(-hi * is2) - erfc(-lo * is2));
        double plo = exp(-0.5 * lo * lo) / sqrt(2.0 * PI);
        double phi = exp(-0.5 * hi * hi) / sqrt(2.0 * PI);
        double mean = (plo - phi) / p, ex2 = (lo * plo - hi * phi) / p + 1.0;
        double sd = sqrt(fmax(ex2 - mean * mean, 0.0));
        rga_vdf_add(v, mean - sd, 0.5 * ntot * p);
        rga_vdf_add(v, mean + sd, 0.5 * ntot * p);
    }
    static rga_vdf_bin b[RGA_VDF_NBIN];
    rga_vdf_info in;
    CHECK(rga_vdf_result(v, 0.0, b, &in) == RG_OK, "result");
    CHECK_NEAR(in.sigma, 1.0, 1e-9, "sigma exact");
    CHECK_NEAR(in.flatness, 3.0, 1e-3, "flatness");
    int bad = 0, k6 = -1;
    for (int k = 0; k < RGA_VDF_NBIN; k++) {
        if (b[k].gauss < 1e-10) continue;
        if (fabs(log(b[k].P / b[k].gauss)) > 1e-6) bad++;
        if (b[k].x > 5.3 && k6 < 0) k6 = k;
    }
    CHECK(bad == 0, "%d bins off the Gaussian", bad);
    CHECK(k6 > 0 && b[k6].P < 1.2e-6 && b[k6].P > 0.5e-6,
          "P ~ 1e-6 resolved at x = %g", k6 > 0 ? b[k6].x : 0.0);
    CHECK_NEAR(in.p0 * sqrt(2.0 * PI), 1.0, 1e-7, "p0 (P(0) = 1)");
    /* the bin [0, w) is the average of P over it, 1 - w^2/6 */
    CHECK_NEAR(b[RGA_VDF_NBIN / 2].P, 1.0 - w * w / 6.0, 1e-6, "P in the first bin");
    rga_tail t;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, NULL, &t) == RG_OK, "fit");
    CHECK_NEAR(t.alpha, 2.0, 1e-6, "alpha");
    CHECK_NEAR(t.gamma, 0.5, 1e-6, "gamma");
    CHECK(t.x_hi > 6.0, "fit range reaches P ~ 1e-9: %g", t.x_hi);
    rga_vdf_destroy(v);
}

/* Stretched exponential, alpha = 1.5: recovered with gamma in sigma units
 * (Gamma(3/alpha)/Gamma(1/alpha))^(alpha/2) (P(0) = 1 convention) and in raw
 * units gamma_raw = gamma / sigma^alpha. */
static void test_vdf_stretched(void)
{
    rg_rng g;
    rgrng_seed(&g, 271828);
    const double al = 1.5, gr = 0.7;
    const int n = 2000000;
    double r31 = tgamma(3.0 / al) / tgamma(1.0 / al);
    double sig = pow(gr, -1.0 / al) * sqrt(r31);
    double gs = pow(r31, al / 2.0);
    double F =
        tgamma(5.0 / al) * tgamma(1.0 / al) / (tgamma(3.0 / al) * tgamma(3.0 / al));
    rga_vdf *v = NULL;
    CHECK(rga_vdf_create(0.9 * sig, RGA_VDF_RANGE, RGA_VDF_NBIN, &v) == RG_OK && v,
          "create");
    if (!v) return;
    for (int i = 0; i < n; i++) rga_vdf_add(v, stretched_draw(&g, al, gr), 1.0);
    static rga_vdf_bin b[RGA_VDF_NBIN];
    rga_vdf_info in;
    /* the pure stretched exponential has a cusp at 0, ln P ~ -|x|^1.5, which
     * the quadratic core fit follows less well than a smooth VDF: a narrower
     * core keeps that P(0) bias (0.4 %) below the noise of the tail */
    CHECK(rga_vdf_result(v, 0.1, b, &in) == RG_OK, "result");
    CHECK_NEAR(in.p0, sig * al * pow(gr, 1.0 / al) / (2.0 * tgamma(1.0 / al)),
               0.006 * in.p0, "p0 of the stretched exponential");
    CHECK_NEAR(in.sigma, sig, 4.0 * sig * sqrt((F - 1.0) / (4.0 * n)), "sigma");
    CHECK_SIGMA(in.flatness, F, 4.0, in.flatness_err, 0.05 * (F - 3.0),
                "flatness");
    CHECK(in.flatness > 3.5, "flatness %g well above Gaussian", in.flatness);
    rga_tail t;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, NULL, &t) == RG_OK, "fit");
    CHECK_SIGMA(t.alpha, al, 3.0, t.alpha_err, 0.03, "alpha");
    CHECK_SIGMA(t.gamma, gs, 3.0, t.gamma_err, 0.02 * gs, "gamma (sigma units)");
    CHECK(fabs(t.alpha - 2.0) > 10.0 * t.alpha_err, "distinguished from a Gaussian");
    double graw = t.gamma / pow(in.sigma, t.alpha);
    CHECK_NEAR(graw, gr, 0.05 * gr, "gamma (raw units)");
    rga_tail_opts o;
    rga_tail_defaults(&o);
    o.free_prefactor = 1;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, &o, &t) == RG_OK, "free fit");
    CHECK_SIGMA(t.alpha, al, 3.0, t.alpha_err, 0.1, "alpha (free prefactor)");
    CHECK_SIGMA(t.c, 0.0, 3.0, t.c_err, 0.1, "c (free prefactor)");
    rga_vdf_destroy(v);
}

/* The fit folds both tails: bins built by hand with 1.5 and 0.5 times the
 * Gaussian expectation on the two sides beyond |x| = 1 fold to exactly 2
 * (alpha = 2, gamma = 1/2); a free prefactor then comes out c = 0. */
static void test_tail_fold(void)
{
    enum { NB = 400 };
    static rga_vdf_bin b[NB];
    const double w = 0.05, lo = -0.5 * NB * w, N0 = 1e10;
    for (int k = 0; k < NB; k++) {
        b[k].x_lo = lo + k * w;
        b[k].x_hi = lo + (k + 1) * w;
        b[k].x = 0.5 * (b[k].x_lo + b[k].x_hi);
        /* bin average of exp(-x^2/2) from the erfc form, accurate far out */
        double ref =
            (b[k].x_lo >= 0.0
                 ? erfc(b[k].x_lo / sqrt(2.0)) - erfc(b[k].x_hi / sqrt(2.0))
                 : erfc(-b[k].x_hi / sqrt(2.0)) - erfc(-b[k].x_lo / sqrt(2.0))) *
            sqrt(PI / 2.0) / w;
        double f = b[k].x > 1.0 ? 1.5 : b[k].x < -1.0 ? 0.5 : 1.0;
        b[k].norm = N0 * w;
        b[k].count = f * b[k].norm * ref;
        b[k].P = b[k].count / b[k].norm;
    }
    rga_tail t;
    CHECK(rga_tail_fit(b, NB, NULL, &t) == RG_OK, "fit");
    CHECK_NEAR(t.alpha, 2.0, 1e-7, "alpha of the folded tails");
    CHECK_NEAR(t.gamma, 0.5, 1e-7, "gamma of the folded tails");
    CHECK(t.deviance < 1e-6, "deviance %g", t.deviance);
    rga_tail_opts o;
    rga_tail_defaults(&o);
    o.free_prefactor = 1;
    CHECK(rga_tail_fit(b, NB, &o, &t) == RG_OK, "free fit");
    CHECK_NEAR(t.alpha, 2.0, 1e-6, "alpha, free prefactor");
    CHECK_NEAR(t.c, 0.0, 1e-6, "c, free prefactor");
    /* a stretched tail exp(-0.8 x^1.3) on both sides */
    for (int k = 0; k < NB; k++) {
        double a = fabs(b[k].x_lo), c = fabs(b[k].x_hi), s = 0.0;
        for (int q = 0; q <= 64; q++) { /* Simpson: the bin average */
            double x = a + (c - a) * q / 64.0;
            double wq = (q == 0 || q == 64) ? 1.0 : (q % 2 ? 4.0 : 2.0);
            s += wq * exp(-0.8 * pow(x, 1.3));
        }
        b[k].count = b[k].norm * s / (3.0 * 64.0);
    }
    o.free_prefactor = 0;
    CHECK(rga_tail_fit(b, NB, &o, &t) == RG_OK, "stretched fit");
    CHECK_NEAR(t.alpha, 1.3, 1e-6, "alpha 1.3");
    CHECK_NEAR(t.gamma, 0.8, 1e-6, "gamma 0.8");
}

/* Independent blocks: alpha per block, combined; the scatter agrees with
 * the fit errors (chi^2/dof near 1). */
static void test_tail_blocks(void)
{
    rg_rng g;
    rgrng_seed(&g, 1618);
    enum { NB = 10 };
    const int n = 400000;
    double a[NB], ae[NB];
    rga_vdf *v = NULL;
    CHECK(rga_vdf_create(2.0, RGA_VDF_RANGE, RGA_VDF_NBIN, &v) == RG_OK && v,
          "create");
    if (!v) return;
    static rga_vdf_bin b[RGA_VDF_NBIN];
    int ok = 1;
    for (int k = 0; k < NB; k++) {
        rga_vdf_reset(v);
        for (int i = 0; i < n; i++) rga_vdf_add(v, 2.2 * rgrng_normal(&g), 1.0);
        rga_tail t;
        a[k] = ae[k] = (double)NAN;
        if (rga_vdf_result(v, 0.0, b, NULL) != RG_OK ||
            rga_tail_fit(b, RGA_VDF_NBIN, NULL, &t) != RG_OK) {
            ok = 0;
            continue;
        }
        a[k] = t.alpha;
        ae[k] = t.alpha_err;
    }
    CHECK(ok, "block fits");
    rga_combined c = rga_combine(NB, a, ae);
    CHECK(c.n == NB, "n");
    CHECK_SIGMA(c.mean, 2.0, 3.5, c.err, 0.015, "block mean alpha");
    CHECK_SIGMA(c.wmean, 2.0, 3.5, c.werr, 0.015, "weighted mean alpha");
    CHECK(c.chi2_dof > 0.2 && c.chi2_dof < 2.5, "chi2/dof %g: fit errors honest",
          c.chi2_dof);
    /* known numbers */
    double x[5] = {1.0, 2.0, 3.0, 4.0, (double)NAN}, e[5] = {1.0, 1.0, 1.0, 1.0, 1.0};
    c = rga_combine(5, x, e);
    CHECK(c.n == 4, "NaN skipped");
    CHECK_NEAR(c.mean, 2.5, 1e-15, "mean");
    CHECK_NEAR(c.sd, sqrt(5.0 / 3.0), 1e-15, "sd");
    CHECK_NEAR(c.err, sqrt(5.0 / 12.0), 1e-15, "err");
    CHECK_NEAR(c.werr, 0.5, 1e-15, "werr");
    CHECK_NEAR(c.chi2_dof, 5.0 / 3.0, 1e-15, "chi2/dof");
    c = rga_combine(4, x, NULL);
    CHECK(isnan(c.wmean) && c.mean == 2.5, "without errors");
    rga_vdf_destroy(v);
}

/* alpha(e) = 2 - A (1-e^2)^B recovered from exact and from noisy points. */
static void test_ab_fit(void)
{
    const double e[8] = {0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 1.0};
    const double AB[3][2] = {
        {5.0 / 8.0, 2.0 / 3.0}, {3.0 / 4.0, 1.0}, {3.0 / 8.0, 7.0 / 8.0}};
    double al[8], er[8];
    rg_rng g;
    rgrng_seed(&g, 8);
    for (int c = 0; c < 3; c++) {
        for (int k = 0; k < 8; k++) {
            al[k] = 2.0 - AB[c][0] * pow(1.0 - e[k] * e[k], AB[c][1]);
            er[k] = 0.003;
        }
        rga_abfit f;
        CHECK(rga_ab_fit(8, e, al, er, &f) == RG_OK, "fit");
        CHECK(f.nused == 7 && f.dof == 5, "e = 1 excluded: %d", f.nused);
        CHECK_NEAR(f.A, AB[c][0], 1e-12, "A exact");
        CHECK_NEAR(f.B, AB[c][1], 1e-12, "B exact");
        CHECK(f.chi2 < 1e-20, "chi2 %g", f.chi2);
        CHECK(f.A_err > 0.0 && f.B_err > 0.0, "errors");
        CHECK(rga_ab_fit(8, e, al, NULL, &f) == RG_OK, "unweighted");
        CHECK_NEAR(f.B, AB[c][1], 1e-12, "B exact, unweighted");
        /* noisy */
        for (int k = 0; k < 8; k++) al[k] += er[k] * rgrng_normal(&g);
        CHECK(rga_ab_fit(8, e, al, er, &f) == RG_OK, "noisy fit");
        CHECK_SIGMA(f.A, AB[c][0], 3.5, f.A_err, 0.05, "A noisy");
        CHECK_SIGMA(f.B, AB[c][1], 3.5, f.B_err, 0.05, "B noisy");
        CHECK(f.chi2 / f.dof < 4.0, "chi2/dof %g", f.chi2 / f.dof);
    }
    rga_abfit f;
    CHECK(rga_ab_fit(1, e, al, er, &f) == RG_ERR_DATA, "one point");
}

/* Anisotropic Gaussian (sigma differs per component, as under shear): the
 * pooled distribution of x_a / sigma_a is Gaussian, counts are conserved,
 * NaN vectors are skipped. */
static void test_vdf3_pooled(void)
{
    rg_rng g;
    rgrng_seed(&g, 5);
    const int N = 1000000;
    const double s[3] = {1.9, 1.1, 0.7};
    rg_vec3 *X = malloc((size_t)N * sizeof *X);
    rga_vdf3 *v = NULL;
    CHECK(rga_vdf3_create(rgv_make(1.7, 1.2, 0.75), RGA_VDF_RANGE, RGA_VDF_NBIN,
                          &v) == RG_OK,
          "create");
    if (!X || !v) return;
    for (int i = 0; i < N; i++)
        X[i] = rgv_make(s[0] * rgrng_normal(&g), s[1] * rgrng_normal(&g),
                        s[2] * rgrng_normal(&g));
    X[17] = rgv_make(1.0, (double)NAN, 0.0);
    rga_vdf3_add(v, N, X);
    static rga_vdf_bin b[RGA_VDF_NBIN];
    rga_vdf_info in;
    for (int a = 0; a < 3; a++) {
        CHECK(rga_vdf3_result(v, a, 0.0, b, &in) == RG_OK, "component");
        CHECK(in.n == N - 1, "component samples %g", in.n);
        CHECK_NEAR(in.sigma, s[a], 4.0 * s[a] / sqrt(2.0 * N), "component sigma");
    }
    CHECK(rga_vdf3_result(v, RGA_POOLED, 0.0, b, &in) == RG_OK, "pooled");
    double sum = in.under + in.over;
    for (int k = 0; k < RGA_VDF_NBIN; k++) sum += b[k].count;
    CHECK_NEAR(sum, 3.0 * (N - 1), 1e-6, "pooled counts conserved");
    CHECK_SIGMA(in.flatness, 3.0, 4.0, in.flatness_err, 1.05 * sqrt(8.0 / N),
                "pooled flatness");
    /* mean of three independent flatnesses, each sqrt(24/N) */
    CHECK_NEAR(in.flatness_err, sqrt(8.0 / N), 0.05 * sqrt(8.0 / N),
               "pooled flatness error");
    CHECK_SIGMA(in.p0, 1.0 / sqrt(2.0 * PI), 4.0, in.p0_err,
                3e-3 / sqrt(2.0 * PI), "pooled p0");
    double chi;
    int nb;
    int off = gauss_bins_off(b, RGA_VDF_NBIN, &chi, &nb);
    CHECK(off == 0 && nb > 150, "pooled dP beyond noise in %d of %d bins", off, nb);
    CHECK(chi < 1.25, "pooled mean z^2 %g", chi);
    rga_tail t;
    CHECK(rga_tail_fit(b, RGA_VDF_NBIN, NULL, &t) == RG_OK, "pooled fit");
    CHECK_SIGMA(t.alpha, 2.0, 3.0, t.alpha_err, 0.02, "pooled alpha");
    CHECK_SIGMA(t.gamma, 0.5, 3.0, t.gamma_err, 0.01, "pooled gamma");
    CHECK(rga_vdf3_result(v, 4, 0.0, b, &in) == RG_ERR_PARAM, "bad component");
    /* merge doubles every count */
    rga_vdf3 *v2 = NULL;
    CHECK(rga_vdf3_create(rgv_make(1.7, 1.2, 0.75), RGA_VDF_RANGE, RGA_VDF_NBIN,
                          &v2) == RG_OK,
          "create 2");
    if (v2) {
        CHECK(rga_vdf3_merge(v2, v) == RG_OK && rga_vdf3_merge(v2, v) == RG_OK,
              "merge");
        rga_vdf_moments(rga_vdf3_component(v2, 1), &in);
        CHECK(in.n == 2.0 * (N - 1), "merged samples");
    }
    rga_vdf3_destroy(v2);
    rga_vdf3_destroy(v);
    rga_vdf3_destroy(NULL);
    free(X);
}

/* Flatness of known distributions: uniform 9/5, Laplace 6, Gaussian 3. */
static void test_flatness(void)
{
    rg_rng g;
    rgrng_seed(&g, 12);
    const int N = 200000;
    rg_vec3 *X = malloc((size_t)N * sizeof *X);
    rga_vdf *v = NULL;
    CHECK(rga_vdf_create(1.4, 20.0, 800, &v) == RG_OK, "create");
    if (!X || !v) return;
    for (int i = 0; i < N; i++) {
        double u = rgrng_uniform(&g);
        double lap =
            -log(1.0 - rgrng_uniform(&g)) * (rgrng_uniform(&g) < 0.5 ? -1.0 : 1.0);
        X[i] = rgv_make(2.0 * u - 1.0, lap, rgrng_normal(&g));
        rga_vdf_add(v, lap, 1.0);
    }
    double F[4];
    rga_flatness3(N, X, F);
    CHECK_NEAR(F[0], 1.8, 0.013, "uniform");
    CHECK_NEAR(F[1], 6.0, 0.4, "Laplace");
    CHECK_NEAR(F[2], 3.0, 0.05, "Gaussian");
    CHECK_NEAR(F[3], (F[0] + F[1] + F[2]) / 3.0, 1e-14, "pooled = mean");
    rga_vdf_info in;
    rga_vdf_moments(v, &in);
    CHECK_NEAR(in.flatness, F[1], 1e-9, "accumulator = array flatness");
    /* central moments: a shift changes nothing */
    rga_vdf *vs = NULL;
    CHECK(rga_vdf_create(1.4, 20.0, 800, &vs) == RG_OK, "create");
    if (vs) {
        for (int i = 0; i < N; i++) {
            rga_vdf_add(vs, X[i].y + 2.5, 1.0);
            X[i].x += 2.5;
        }
        rga_vdf_info is;
        rga_vdf_moments(vs, &is);
        CHECK_NEAR(is.mean, in.mean + 2.5, 1e-12, "shifted mean");
        CHECK_NEAR(is.sigma, in.sigma, 1e-10, "shifted sigma");
        CHECK_NEAR(is.skewness, in.skewness, 1e-9, "shifted skewness");
        CHECK_NEAR(is.flatness, in.flatness, 1e-9, "shifted flatness");
        double F2[4];
        rga_flatness3(N, X, F2);
        CHECK_NEAR(F2[0], F[0], 1e-9, "shifted array flatness");
    }
    rga_vdf_destroy(vs);
    /* the error estimate rests on the 8th moment, itself uncertain here */
    CHECK_NEAR(in.flatness_err, sqrt(1188.0 / N), 0.5 * sqrt(1188.0 / N),
               "Laplace flatness error");
    rga_flatness3(1, X, F);
    CHECK(isnan(F[0]) && isnan(F[3]), "one vector: NaN");
    rga_vdf_destroy(v);
    free(X);
}

/* ---------------------------------------------------------------- pairs */
static void test_le_separation(void)
{
    const double L = 10.0;
    rg_vec3 ri = rgv_make(1.0, 4.7, 2.0);
    /* j's image above, (x + delta, y + L), sits at ri + (0.5, 0.4, -0.3) */
    double delta = 3.7;
    rg_vec3 rj = rgv_make(1.5 - delta, 5.1 - L, 1.7);
    rg_vec3 d = rga_le_separation(ri, rj, RGT_CUBE(L), delta);
    CHECK(dist3(d, rgv_make(0.5, 0.4, -0.3)) < 1e-12, "image above: %g %g %g", d.x,
          d.y, d.z);
    d = rga_le_separation(rj, ri, RGT_CUBE(L), delta);
    CHECK(dist3(d, rgv_make(-0.5, -0.4, 0.3)) < 1e-12, "image below: %g %g %g", d.x,
          d.y, d.z);
    /* a shift that needs the x wrap afterwards */
    delta = 9.9;
    rj = rgv_make(1.5 - delta + L, 5.1 - L, 1.7);
    d = rga_le_separation(ri, rj, RGT_CUBE(L), delta);
    CHECK(dist3(d, rgv_make(0.5, 0.4, -0.3)) < 1e-12, "wrapped: %g %g %g", d.x, d.y,
          d.z);
    /* |dx| just below L/2 stays, just above wraps */
    d = rga_le_separation(rgv_make(-2.75, 0.0, -2.2), rgv_make(2.75, 0.0, 2.2),
                          RGT_CUBE(L), 0.0);
    CHECK(dist3(d, rgv_make(-4.5, 0.0, 4.4)) < 1e-12, "near L/2: %g %g %g", d.x,
          d.y, d.z);
    /* inside the box: plain minimum image, delta irrelevant */
    d = rga_le_separation(rgv_make(-4.9, 0.1, 4.8), rgv_make(4.9, 0.3, -4.9),
                          RGT_CUBE(L), 6.1);
    CHECK(dist3(d, rgv_make(-0.2, 0.2, 0.3)) < 1e-12, "periodic: %g %g %g", d.x,
          d.y, d.z);
}

/* A box of sides 6 x 10 x 8: the minimum image of each axis by its own
 * side, and the Lees-Edwards image in y (side 10) shifting x (side 6). */
static void test_box_separation(void)
{
    const double box[3] = {6.0, 10.0, 8.0};
    /* dx 4 > 3 wraps to -2, dy 4.5 < 5 stays, dz -4.5 < -4 wraps to 3.5 */
    rg_vec3 d = rga_le_separation(rgv_make(0.25, -2.0, 1.5),
                                  rgv_make(4.25, 2.5, -3.0), box, 0.0);
    CHECK(dist3(d, rgv_make(-2.0, 4.5, 3.5)) < 1e-12,
          "minimum image per axis: %g %g %g", d.x, d.y, d.z);
    /* dy 8.5 > 5: the image below, dy - 10 = -1.5, dx 1 - delta = -3.5,
     * then wrapped by LX = 6 to 2.5 */
    d = rga_le_separation(rgv_make(0.0, -4.0, 0.0), rgv_make(1.0, 4.5, 0.0),
                          box, 4.5);
    CHECK(dist3(d, rgv_make(2.5, -1.5, 0.0)) < 1e-12,
          "Lees-Edwards image per axis: %g %g %g", d.x, d.y, d.z);
}

/* An ideal gas in a box of unequal sides: g(r) = 1 with the ideal count
 * from the true volume LX LY LZ, every pair through the per-axis images
 * (no cell list); r_max below half the shortest side. */
static void test_corr_box(void)
{
    enum { N = 400, CONF = 20, NB = 8 };
    const double box[3] = {12.5, 9.0, 15.5}, rmax = 4.0;
    rga_corr *c = NULL;
    CHECK(rga_corr_create(box, 4.5, NB, N, 0, &c) == RG_ERR_PARAM,
          "r_max = LY/2 refused");
    CHECK(rga_corr_create(box, rmax, NB, N, 0, &c) == RG_OK && c, "create");
    if (!c) return;
    CHECK(rga_corr_cells(c) == 0, "a box of unequal sides: all pairs");
    static rg_vec3 r[N];
    rg_rng g;
    rgrng_seed(&g, 4321);
    for (int k = 0; k < CONF; k++) {
        for (int i = 0; i < N; i++)
            r[i] = rgv_make(box[0] * (rgrng_uniform(&g) - 0.5),
                            box[1] * (rgrng_uniform(&g) - 0.5),
                            box[2] * (rgrng_uniform(&g) - 0.5));
        CHECK(rga_corr_add(c, N, r, NULL, 0.0) == RG_OK, "add");
    }
    rga_corr_bin b[NB];
    CHECK(rga_corr_result(c, b, NULL) == RG_OK, "result");
    double pairs = 0.0, ideal = 0.0;
    for (int k = 0; k < NB; k++) pairs += b[k].pairs, ideal += b[k].ideal;
    /* ideal = CONF N (N-1) / (2 V) (4 pi/3) rmax^3, about 2.6e5 pairs */
    double V = box[0] * box[1] * box[2];
    CHECK_NEAR(ideal, CONF * N * (N - 1) / (2 * V) * 4 * PI / 3 * 64, 1e-6,
               "ideal count from LX LY LZ");
    CHECK_NEAR(pairs / ideal, 1.0, 5 / sqrt(ideal), "g over [0, r_max)");
    for (int k = 2; k < NB; k++)
        CHECK_NEAR(b[k].g, 1.0, 5 * b[k].g_err, "g in each bin");
    rga_corr_destroy(c);
}

/* Cells of a box of sides 9 x 4.5 x 12, n = 3: each axis cut by its own
 * side (particles near the cells' edges, so that a longer or a shorter
 * side moves one), a cell's volume fraction from its true volume
 * 3 x 1.5 x 4. */
static void test_cells_box(void)
{
    const double box[3] = {9.0, 4.5, 12.0};
    rga_cells *c = NULL;
    CHECK(rga_cells_create(3, 8, 0, &c) == RG_OK && c, "create");
    if (!c) return;
    /* 3 particles in cell (2, 0, 2), 2 in (0, 2, 0), 1 in (1, 1, 1) */
    rg_vec3 r[6] = {rgv_make(4.4, -2.2, 5.9), rgv_make(1.6, -0.8, 2.1),
                    rgv_make(3.0, -1.5, 4.0), rgv_make(-4.4, 2.2, -5.9),
                    rgv_make(-1.6, 0.8, -2.1), rgv_make(0.0, 0.0, 0.0)};
    rg_vec3 v[6] = {rgv_make(1, 0, 0), rgv_make(0, 1, 0), rgv_make(0, 0, 1),
                    rgv_make(1, 1, 0), rgv_make(0, 1, 1), rgv_make(2, 0, 0)};
    CHECK(rga_cells_compute(c, 6, r, v, NULL, box, 0.0, 0.4, NULL, NULL) ==
              RG_OK,
          "compute");
    const int A = 2 + 3 * (0 + 3 * 2), B = 0 + 3 * (2 + 3 * 0),
              C = 1 + 3 * (1 + 3 * 1);
    int want[6] = {A, A, A, B, B, C};
    for (int i = 0; i < 6; i++)
        CHECK(c->cell_of[i] == want[i], "particle %d in cell %d, want %d", i,
              c->cell_of[i], want[i]);
    double dphi = (PI / 6.0) / (3.0 * 1.5 * 4.0);
    CHECK_NEAR(c->phi[A], 3 * dphi, 1e-15, "phi of 3 in 3 x 1.5 x 4");
    CHECK_NEAR(c->phi[B], 2 * dphi, 1e-15, "phi of 2 in 3 x 1.5 x 4");
    CHECK(c->nused == 2 && c->nlone == 1 && c->nempty == 24,
          "used %d lone %d empty %d", c->nused, c->nlone, c->nempty);
    rga_cells_destroy(c);
}

/* The x-velocity profile in slabs of y over the side LY = box[1], and a
 * walled profile's number density over bins of volume LX LZ H / nb. */
static void test_profile_box(void)
{
    const double box[3] = {4.0, 10.0, 6.0};
    rg_vec3 r[3] = {rgv_make(1.9, 2.0, -2.9), rgv_make(-1.5, -4.5, 2.5),
                    rgv_make(0.5, 4.9, 0.0)};
    rg_vec3 v[3] = {rgv_make(0.5, 0, 0), rgv_make(-1.0, 0, 0),
                    rgv_make(2.0, 0, 0)};
    double sum[10] = {0}, count[10] = {0};
    rgo_profile_add(3, r, v, box, 10, sum, count);
    CHECK(count[7] == 1 && sum[7] == 0.5 && count[0] == 1 && sum[0] == -1.0 &&
              count[9] == 1 && sum[9] == 2.0,
          "slabs of LY / 10: counts %g %g %g", count[0], count[7], count[9]);
    /* LX 4, LZ 6, H 10, two bins: bins of volume 120 */
    rgyp *p = rgyp_create(2, -5.0, 10.0, 4.0, 6.0, 0.1, 1);
    CHECK(p != NULL, "create");
    if (!p) return;
    rg_vec3 w[3] = {rgv_make(0, 0, 0), rgv_make(0, 0, 0), rgv_make(0, 0, 0)};
    rgyp_add_sample(p, 3, r, v, w, NULL, NULL, NULL, 1.0);
    double n0, n1, e;
    CHECK(rgyp_value(p, 0, "n", &n0, &e) == 0 &&
              rgyp_value(p, 1, "n", &n1, &e) == 0,
          "n column");
    CHECK_NEAR(n0, 1.0 / 120.0, 1e-15, "n of the lower bin, LX LZ H / 2");
    CHECK_NEAR(n1, 2.0 / 120.0, 1e-15, "n of the upper bin, LX LZ H / 2");
    rgyp_destroy(p);
}

/* Two particles across the sheared boundary: G is their product. */
static void test_corr_pair(void)
{
    const double L = 14.0, delta = 5.3;
    /* separation (0.93, 1.2, 0): |r| = 1.518 */
    rg_vec3 r[2] = {rgv_make(2.0, 6.8, -1.0),
                    rgv_make(2.0 + 0.93 - delta, 6.8 + 1.2 - L, -1.0)};
    rg_vec3 C[2] = {rgv_make(1.0, 2.0, 3.0), rgv_make(0.5, -1.0, 2.0)};
    for (int all = 0; all <= 1; all++) {
        rga_corr *c = NULL;
        CHECK(rga_corr_create(RGT_CUBE(L), 3.0, 30, 2, all, &c) == RG_OK && c,
              "create");
        if (!c) return;
        CHECK((rga_corr_cells(c) == 0) == (all == 1), "cells %d", rga_corr_cells(c));
        CHECK(rga_corr_add(c, 2, r, C, delta) == RG_OK, "add");
        rga_corr_bin b[30];
        double C2[3];
        CHECK(rga_corr_result(c, b, C2) == RG_OK, "result");
        int k = 15; /* |r| in [1.5, 1.6) */
        double tot = 0.0;
        for (int q = 0; q < 30; q++) tot += b[q].pairs;
        CHECK(b[k].pairs == 1.0 && tot == 1.0, "pair in bin %d (total %g)", k, tot);
        CHECK_NEAR(b[k].G[0], 0.5, 1e-15, "Gxx");
        CHECK_NEAR(b[k].G[1], -2.0, 1e-15, "Gyy");
        CHECK_NEAR(b[k].G[2], 6.0, 1e-15, "Gzz");
        CHECK_NEAR(C2[1], 2.5, 1e-15, "<Cy^2>");
        CHECK_NEAR(b[k].Gn[2], 6.0 / 6.5, 1e-15, "normalised Gzz");
        CHECK(isnan(b[3].G[0]), "no pairs: NaN");
        /* ideal: N (N - 1) / (2 V) times the exact shell volume */
        double shell = 4.0 * PI / 3.0 * (1.6 * 1.6 * 1.6 - 1.5 * 1.5 * 1.5);
        CHECK_NEAR(b[k].ideal, shell / (L * L * L), 1e-15, "ideal count");
        CHECK_NEAR(b[k].g, L * L * L / shell, 1e-9, "g");
        rga_corr_destroy(c);
    }
    rga_corr_destroy(NULL);
    rga_corr *c = NULL;
    CHECK(rga_corr_create(RGT_CUBE(L), 7.0, 30, 2, 0, &c) == RG_ERR_PARAM,
          "r_max = L/2 refused");
    CHECK(rga_corr_create(RGT_CUBE(L), 3.0, 30, 2, 0, &c) == RG_OK, "create");
    rga_corr_bin b[30];
    CHECK(rga_corr_result(c, b, NULL) == RG_ERR_DATA, "no configuration");
    CHECK(rga_corr_add(c, 3, r, C, delta) == RG_ERR_PARAM, "N above capacity");
    rga_corr_destroy(c);
}

/* The cell list finds exactly the pairs of the O(N^2) loop, for 4 (the
 * least it uses), 5 and 7 cells per side and arbitrary shear offsets. */
/* rga_corr_bin_index, found from thresholds, against the formula it
 * replaces, (int)(sqrt(r2) / dr) clamped to the last bin: at every bin edge
 * and 40 doubles on either side of it, and at random distances. */
static void test_corr_bin_index(void)
{
    const double rmaxs[3] = {10.0, 6.5, 0.7};
    const int nbins[3] = {100, 65, 7};
    rg_rng g;
    rgrng_seed(&g, 99);
    for (int t = 0; t < 3; t++) {
        rga_corr *c = NULL;
        CHECK(rga_corr_create(RGT_CUBE(30.0), rmaxs[t], nbins[t], 4, 0,
                              &c) == RG_OK && c,
              "create");
        if (!c) return;
        double dr = rmaxs[t] / nbins[t];
        int bad = 0, n = 0;
        for (int k = 0; k <= nbins[t]; k++) {
            double x = (k * dr) * (k * dr);
            for (int j = 0; j < 40; j++) x = nextafter(x, 0.0);
            for (int j = 0; j <= 80; j++, x = nextafter(x, INFINITY)) {
                if (x < 0.0 || !(x < rmaxs[t] * rmaxs[t] * 1.0001)) continue;
                int want = (int)(sqrt(x) / dr);
                if (want >= nbins[t]) want = nbins[t] - 1;
                bad += rga_corr_bin_index(c, x) != want;
                n++;
            }
        }
        for (int j = 0; j < 100000; j++) {
            double x = rgrng_uniform(&g) * rmaxs[t] * rmaxs[t];
            int want = (int)(sqrt(x) / dr);
            if (want >= nbins[t]) want = nbins[t] - 1;
            bad += rga_corr_bin_index(c, x) != want;
            n++;
        }
        CHECK(bad == 0, "r_max %g, %d bins: %d of %d distances in another bin",
              rmaxs[t], nbins[t], bad, n);
        rga_corr_destroy(c);
    }
}

static void test_corr_cells_vs_all(void)
{
    rg_rng g;
    rgrng_seed(&g, 2718);
    const int N = 1500;
    const double Ls[4] = {26.3, 29.0, 33.0, 45.6}, rmax = 6.5;
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *C = malloc((size_t)N * sizeof *C);
    if (!r || !C) return;
    for (int t = 0; t < 4; t++) {
        double L = Ls[t];
        rga_corr *a = NULL, *b = NULL;
        CHECK(rga_corr_create(RGT_CUBE(L), rmax, 65, N, 0, &a) == RG_OK,
              "cells");
        CHECK(rga_corr_create(RGT_CUBE(L), rmax, 65, N, 1, &b) == RG_OK,
              "all pairs");
        if (!a || !b) return;
        CHECK(rga_corr_cells(a) == (int)floor(L / rmax) && rga_corr_cells(a) >= 4,
              "L %g: %d cells", L, rga_corr_cells(a));
        if (rga_corr_cells(a) < 4) return;
        for (int conf = 0; conf < 3; conf++) {
            for (int i = 0; i < N; i++) {
                r[i] = rand_box(&g, L);
                C[i] = rand_normal3(&g, 1.0);
            }
            /* particles on the cell and box edges too */
            r[0] = rgv_make(-0.5 * L, -0.5 * L, -0.5 * L);
            r[1] = rgv_make(nextafter(0.5 * L, 0.0), nextafter(0.5 * L, 0.0), 0.0);
            r[2] = rgv_make(-0.5 * L + L / rga_corr_cells(a), 0.5 * L - 1.0, 1.0);
            double delta = conf == 0 ? 0.0 : L * rgrng_uniform(&g);
            CHECK(rga_corr_add(a, N, r, C, delta) == RG_OK, "add");
            CHECK(rga_corr_add(b, N, r, C, delta) == RG_OK, "add");
        }
        rga_corr_bin ba[65], bb[65];
        rga_corr_result(a, ba, NULL);
        rga_corr_result(b, bb, NULL);
        int bad = 0;
        double tot = 0.0;
        for (int k = 0; k < 65; k++) {
            tot += ba[k].pairs;
            if (ba[k].pairs != bb[k].pairs) bad++;
            for (int q = 0; q < 3; q++)
                if (fabs(ba[k].G[q] - bb[k].G[q]) > 1e-12) bad++;
        }
        CHECK(bad == 0, "L %g: %d bins differ", L, bad);
        CHECK(tot > 1000.0, "pairs %g", tot);
        rga_corr_destroy(a);
        rga_corr_destroy(b);
    }
    free(r);
    free(C);
}

/* rga_corr_add2: one pass for two velocity sets gives, bit for bit, what
 * two rga_corr_add calls give; a partner of another geometry is refused. */
static void test_corr_add2(void)
{
    rg_rng g;
    rgrng_seed(&g, 1414);
    const int N = 1200;
    const double L = 31.7, rmax = 6.1;
    rg_vec3 *r = malloc(3 * (size_t)N * sizeof *r), *C = r + N, *D = r + 2 * N;
    if (!r) return;
    for (int all = 0; all < 2; all++) {
        rga_corr *a = NULL, *b = NULL, *c = NULL, *d = NULL;
        rga_corr_create(RGT_CUBE(L), rmax, 40, N, all, &a);
        rga_corr_create(RGT_CUBE(L), rmax, 40, N, all, &b);
        rga_corr_create(RGT_CUBE(L), rmax, 40, N, all, &c);
        rga_corr_create(RGT_CUBE(L), rmax, 40, N, all, &d);
        CHECK(a && b && c && d, "create");
        if (!a || !b || !c || !d) return;
        for (int conf = 0; conf < 3; conf++) {
            for (int i = 0; i < N; i++) {
                r[i] = rand_box(&g, L);
                C[i] = rand_normal3(&g, 1.0);
                D[i] = rgv_add(rand_normal3(&g, 2.5), rgv_make(0.3 * r[i].y, 0, 0));
            }
            double delta = L * rgrng_uniform(&g);
            CHECK(rga_corr_add2(a, C, b, D, N, r, delta) == RG_OK, "add2");
            CHECK(rga_corr_add(c, N, r, C, delta) == RG_OK, "add C");
            CHECK(rga_corr_add(d, N, r, D, delta) == RG_OK, "add D");
        }
        rga_corr_bin ba[40], bb[40], bc[40], bd[40];
        double a2[3], b2[3], c2[3], d2[3];
        rga_corr_result(a, ba, a2);
        rga_corr_result(b, bb, b2);
        rga_corr_result(c, bc, c2);
        rga_corr_result(d, bd, d2);
        int bad = 0;
        for (int k = 0; k < 40; k++) {
            if (ba[k].pairs != bc[k].pairs || bb[k].pairs != bd[k].pairs) bad++;
            for (int q = 0; q < 3; q++)
                if (memcmp(&ba[k].G[q], &bc[k].G[q], sizeof(double)) != 0 ||
                    memcmp(&bb[k].G[q], &bd[k].G[q], sizeof(double)) != 0)
                    bad++;
        }
        for (int q = 0; q < 3; q++) bad += a2[q] != c2[q] || b2[q] != d2[q];
        CHECK(bad == 0, "all pairs %d: %d values differ", all, bad);
        rga_corr_destroy(a);
        rga_corr_destroy(b);
        rga_corr_destroy(c);
        rga_corr_destroy(d);
    }
    rga_corr *a = NULL, *e = NULL;
    rga_corr_create(RGT_CUBE(L), rmax, 40, N, 0, &a);
    rga_corr_create(RGT_CUBE(L), rmax, 41, N, 0, &e);
    CHECK(a && e && rga_corr_add2(a, C, e, D, N, r, 0.0) == RG_ERR_PARAM,
          "another bin count accepted");
    rga_corr_destroy(a);
    rga_corr_destroy(e);
    free(r);
}

/* Ideal gas with independent velocities and a shear offset: g = 1, G = 0. */
static void test_corr_ideal(void)
{
    rg_rng g;
    rgrng_seed(&g, 1972);
    const int N = 4000, nconf = 10, nbin = 30;
    const double L = 40.0, rmax = 6.0, sig = 1.2;
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *C = malloc((size_t)N * sizeof *C);
    rga_corr *c = NULL, *c2 = NULL;
    CHECK(rga_corr_create(RGT_CUBE(L), rmax, nbin, N, 0, &c) == RG_OK,
          "create");
    CHECK(rga_corr_create(RGT_CUBE(L), rmax, nbin, N, 0, &c2) == RG_OK,
          "create");
    if (!r || !C || !c || !c2) return;
    CHECK(rga_corr_cells(c) == 6, "cells %d", rga_corr_cells(c));
    for (int conf = 0; conf < nconf; conf++) {
        for (int i = 0; i < N; i++) {
            r[i] = rand_box(&g, L);
            C[i] = rand_normal3(&g, sig);
        }
        CHECK(rga_corr_add(conf < 5 ? c : c2, N, r, C, 13.7 + conf) == RG_OK, "add");
    }
    CHECK(rga_corr_merge(c, c2) == RG_OK, "merge");
    rga_corr_bin b[30];
    double C2[3];
    CHECK(rga_corr_result(c, b, C2) == RG_OK, "result");
    int badg = 0, badG = 0;
    double chi = 0.0;
    for (int k = 0; k < nbin; k++) {
        double e = sqrt(b[k].ideal) / b[k].ideal; /* expected Poisson error */
        double z = (b[k].g - 1.0) / e;
        chi += z * z;
        if (fabs(z) > 4.5) badg++;
        for (int a = 0; a < 3; a++)
            if (fabs(b[k].G[a]) > 4.5 * b[k].G_err[a]) badG++;
    }
    CHECK(badg == 0, "g != 1 in %d bins", badg);
    CHECK(chi / nbin < 1.8, "g chi2/bin %g", chi / nbin);
    CHECK(badG == 0, "G != 0 in %d bins", badG);
    for (int a = 0; a < 3; a++)
        CHECK_NEAR(C2[a], sig * sig, 4.0 * sig * sig * sqrt(2.0 / (N * nconf)),
                   "<C^2>");
    CHECK_NEAR(b[nbin - 1].G_err[0], sig * sig / sqrt(b[nbin - 1].vpairs),
               0.05 * sig * sig / sqrt(b[nbin - 1].vpairs), "G error");
    rga_corr_destroy(c);
    rga_corr_destroy(c2);
    free(r);
    free(C);
}

/* Pair counts in the bin holding distance x */
static double pairs_at(const rga_corr_bin *b, int nbin, double dr, double x)
{
    int k = (int)(x / dr);
    return k < nbin ? b[k].pairs : -1.0;
}

/* Simple cubic lattice, 12^3 sites (4 cells per side): shells a (6), a sqrt2 (12),
 * a sqrt3 (8), 2a (6), a sqrt5 (24). A shear offset of two spacings keeps the
 * lattice across the boundary; half a spacing breaks it: the n^2 boundary bonds at
 * a become 2 n^2 at a sqrt(5/4) and 4 n^2 at 3a/2. */
static void test_corr_lattice_sc(void)
{
    const int n = 12, N = n * n * n, nbin = 300;
    const double a = 1.237, L = n * a, rmax = 3.0, dr = rmax / nbin;
    static rg_vec3 r[12 * 12 * 12];
    int i = 0;
    for (int x = 0; x < n; x++)
        for (int y = 0; y < n; y++)
            for (int z = 0; z < n; z++)
                r[i++] = rgv_make(-0.5 * L + (x + 0.5) * a, -0.5 * L + (y + 0.5) * a,
                                  -0.5 * L + (z + 0.5) * a);
    const double shell[5] = {1.0, sqrt(2.0), sqrt(3.0), 2.0, sqrt(5.0)};
    const int zc[5] = {6, 12, 8, 6, 24};
    for (int all = 0; all <= 1; all++) {
        for (int t = 0; t < 3; t++) {
            double delta = t == 0 ? 0.0 : t == 1 ? 2.0 * a : 0.5 * a;
            rga_corr *c = NULL;
            CHECK(rga_corr_create(RGT_CUBE(L), rmax, nbin, N, all,
                                  &c) == RG_OK && c,
                  "create");
            if (!c) return;
            CHECK(all || rga_corr_cells(c) == 4, "4 cells");
            rga_corr_add(c, N, r, NULL, delta);
            static rga_corr_bin b[300];
            rga_corr_result(c, b, NULL);
            if (t < 2) {
                double tot = 0.0;
                for (int k = 0; k < nbin; k++) tot += b[k].pairs;
                CHECK(tot == N * 56 / 2, "all=%d delta %g: %g pairs", all, delta,
                      tot);
                for (int s = 0; s < 5; s++)
                    CHECK(pairs_at(b, nbin, dr, shell[s] * a) == N * zc[s] / 2,
                          "all=%d delta %g shell %d: %g", all, delta, s,
                          pairs_at(b, nbin, dr, shell[s] * a));
            } else {
                CHECK(pairs_at(b, nbin, dr, a) == 3 * N - n * n,
                      "broken: bonds at a %g", pairs_at(b, nbin, dr, a));
                CHECK(pairs_at(b, nbin, dr, sqrt(1.25) * a) == 2 * n * n,
                      "broken: at 1.118 a %g", pairs_at(b, nbin, dr, sqrt(1.25) * a));
                CHECK(pairs_at(b, nbin, dr, 1.5 * a) == 4 * n * n,
                      "broken: at 1.5 a %g", pairs_at(b, nbin, dr, 1.5 * a));
            }
            rga_corr_destroy(c);
        }
    }
}

/* FCC, 4^3 cubic cells of side a (N = 256): shells a/sqrt2 (12), a (6),
 * a sqrt(3/2) (24), a sqrt2 (12); L < 3 r_max here, so all pairs are used. */
static void test_corr_lattice_fcc(void)
{
    const int n = 4, N = 4 * n * n * n, nbin = 320;
    const double a = 2.113, L = n * a, rmax = 3.2, dr = rmax / nbin;
    const double basis[4][3] = {
        {0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    rg_vec3 r[256];
    int i = 0;
    for (int x = 0; x < n; x++)
        for (int y = 0; y < n; y++)
            for (int z = 0; z < n; z++)
                for (int q = 0; q < 4; q++)
                    r[i++] = rgv_make(-0.5 * L + (x + basis[q][0] + 0.25) * a,
                                      -0.5 * L + (y + basis[q][1] + 0.25) * a,
                                      -0.5 * L + (z + basis[q][2] + 0.25) * a);
    rga_corr *c = NULL;
    CHECK(rga_corr_create(RGT_CUBE(L), rmax, nbin, N, 0, &c) == RG_OK && c,
          "create");
    if (!c) return;
    CHECK(rga_corr_cells(c) == 0, "all pairs for L < 3 r_max");
    rga_corr_add(c, N, r, NULL, 0.0);
    rga_corr_add(c, N, r, NULL, a); /* a whole cell: the lattice is intact */
    static rga_corr_bin b[320];
    rga_corr_result(c, b, NULL);
    const double shell[4] = {sqrt(0.5), 1.0, sqrt(1.5), sqrt(2.0)};
    const int zc[4] = {12, 6, 24, 12};
    double tot = 0.0;
    for (int k = 0; k < nbin; k++) tot += b[k].pairs;
    CHECK(tot == 2 * N * 54 / 2, "pairs %g", tot);
    for (int s = 0; s < 4; s++)
        CHECK(pairs_at(b, nbin, dr, shell[s] * a) == 2 * N * zc[s] / 2,
              "shell %d: %g", s, pairs_at(b, nbin, dr, shell[s] * a));
    rga_corr_destroy(c);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"hist", test_hist},
        {"cells_piecewise", test_cells_piecewise},
        {"cells_shear", test_cells_shear},
        {"cells_gas", test_cells_gas},
        {"lambda", test_lambda},
        {"vdf_gauss", test_vdf_gauss},
        {"vdf_exact", test_vdf_exact},
        {"vdf_stretched", test_vdf_stretched},
        {"tail_fold", test_tail_fold},
        {"tail_blocks", test_tail_blocks},
        {"ab_fit", test_ab_fit},
        {"vdf3_pooled", test_vdf3_pooled},
        {"flatness", test_flatness},
        {"le_separation", test_le_separation},
        {"box_separation", test_box_separation},
        {"corr_box", test_corr_box},
        {"cells_box", test_cells_box},
        {"profile_box", test_profile_box},
        {"corr_pair", test_corr_pair},
        {"corr_bin_index", test_corr_bin_index},
        {"corr_cells_vs_all", test_corr_cells_vs_all},
        {"corr_add2", test_corr_add2},
        {"corr_ideal", test_corr_ideal},
        {"corr_lattice_sc", test_corr_lattice_sc},
        {"corr_lattice_fcc", test_corr_lattice_fcc},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
