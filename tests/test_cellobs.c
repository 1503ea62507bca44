/*
 * test_cellobs.c - the run-level observer of the paper's cell-wise
 * quantities, on synthetic ideal-gas configurations with a known answer:
 * independent Gaussian velocities and spins around a linear shear profile
 * give Lambda = 1/3, alpha = 2 for C and Omega, flatness 3 (up to the known
 * small bias of ten-particle cells), and every data file; an observer
 * saved mid-way and restored gives the same results and the same files,
 * byte for byte.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cellobs.h"
#include "harness.h"
#include "rng.h"
#include "wire.h"

/* One ideal-gas configuration: uniform positions, Gaussian velocities of
 * widths sv around the shear profile, Gaussian spins of width sw around the
 * fluid's -shear/2 about z. */
static void draw_gas(rg_rng *g, int N, double L, double shear, rg_vec3 sv,
                     double sw, rg_vec3 *r, rg_vec3 *v, rg_vec3 *w)
{
    for (int i = 0; i < N; i++) {
        r[i] = rgv_make((rgrng_uniform(g) - 0.5) * L,
                        (rgrng_uniform(g) - 0.5) * L,
                        (rgrng_uniform(g) - 0.5) * L);
        v[i] = rgv_make(sv.x * rgrng_normal(g) + shear * r[i].y,
                        sv.y * rgrng_normal(g), sv.z * rgrng_normal(g));
        w[i] = rgv_make(sw * rgrng_normal(g), sw * rgrng_normal(g),
                        sw * rgrng_normal(g) - 0.5 * shear);
    }
}

/* An observer of N particles in a box of side L under shear 1, kappa 0.4,
 * for nconf configurations, G_CC every corr_every (0: none). */
static rgco *observer(int N, double L, int nconf, int corr_every)
{
    rgco_config c;
    rgco_config_default(&c);
    c.corr_every = corr_every;
    rgco *o = NULL;
    char err[256];
    CHECK(rgco_create(&c, N, RGT_CUBE(L), 1.0, 0.4, (size_t)nconf, &o, err,
                      sizeof err) == 0,
          "%s", err);
    return o;
}

static void ideal_gas(void)
{
    const int N = 8000, nconf = 64;
    const double L = 74.8, shear = 1.0;
    rg_rng g;
    rgrng_seed(&g, 2024);
    char err[256];
    rgco *o = observer(N, L, nconf, 16);
    if (!o) return;
    rg_vec3 *r = malloc(3 * (size_t)N * sizeof *r), *v = r + N, *w = r + 2 * N;
    /* the cell temperature of each draw, computed here from physics.md's
     * definition (C = c - <c> of the particle's cell among 10^3, cells of
     * at least two particles), and its expectation given the draw's cell
     * counts: (1 - 1/k) (sx^2 + sy^2 + sz^2 + shear^2 h^2 / 12) / 3 */
    const int nc = 10;
    const double h = L / nc, S2 = 3.1 * 3.1 + 2 * 2.3 * 2.3;
    int *cell = malloc((size_t)N * sizeof *cell);
    int *cnt = malloc((size_t)(nc * nc * nc) * sizeof *cnt);
    rg_vec3 *mv = malloc((size_t)(nc * nc * nc) * sizeof *mv);
    double T_here = 0.0, T_expect = 0.0;
    long n_used = 0;
    for (int k = 0; k < nconf; k++) {
        draw_gas(&g, N, L, shear, rgv_make(3.1, 2.3, 2.3), 5.0, r, v, w);
        CHECK(rgco_add(o, r, v, w, 17.3, k, err, sizeof err) == 0, "%s", err);
        for (int c = 0; c < nc * nc * nc; c++) {
            cnt[c] = 0;
            mv[c] = rgv_make(0, 0, 0);
        }
        for (int i = 0; i < N; i++) {
            int ix = (int)floor((r[i].x + 0.5 * L) / h),
                iy = (int)floor((r[i].y + 0.5 * L) / h),
                iz = (int)floor((r[i].z + 0.5 * L) / h);
            ix = ix < 0 ? 0 : ix >= nc ? nc - 1 : ix;
            iy = iy < 0 ? 0 : iy >= nc ? nc - 1 : iy;
            iz = iz < 0 ? 0 : iz >= nc ? nc - 1 : iz;
            cell[i] = ix + nc * (iy + nc * iz);
            cnt[cell[i]]++;
            mv[cell[i]] = rgv_add(mv[cell[i]], v[i]);
        }
        double sc = 0.0, se = 0.0;
        int nv = 0;
        for (int i = 0; i < N; i++) {
            int m = cnt[cell[i]];
            if (m < 2) continue;
            rg_vec3 C = rgv_sub(v[i], rgv_scale(mv[cell[i]], 1.0 / m));
            sc += rgv_norm2(C);
            se += (1.0 - 1.0 / m) * (S2 + shear * shear * h * h / 12.0);
            nv++;
        }
        T_here += sc / (3.0 * nv) / nconf;
        T_expect += se / (3.0 * nv) / nconf;
        n_used += nv;
    }
    free(cell);
    free(cnt);
    free(mv);
    rgco_summary s;
    rgco_result(o, &s);
    CHECK(s.samples == (size_t)nconf, "samples %zu", s.samples);
    /* Lambda of N nconf values of cos^2 (variance 4/45 for isotropic
     * vectors): its error about sqrt(4 / (45 N nconf)) */
    CHECK_SIGMA(s.Lambda.mean, 1.0 / 3.0, 4.0, s.Lambda.err,
                2.0 * sqrt(4.0 / 45.0 / ((double)N * nconf)), "Lambda");
    /* cells of ~8 particles bias alpha slightly low (analysis.h) */
    /* alpha: 0.03 for the cells' known bias (analysis.h) and 4 errors,
     * each error at most 0.05 */
    CHECK_NEAR(s.alpha_C, 2.0, 0.03 + 4 * s.alpha_C_err, "alpha_C");
    CHECK_NEAR(s.alpha_Omega, 2.0, 0.03 + 4 * s.alpha_Omega_err, "alpha_Omega");
    CHECK(s.alpha_C_err > 0.0 && s.alpha_C_err <= 0.05 &&
              s.alpha_Omega_err > 0.0 && s.alpha_Omega_err <= 0.05,
          "alpha errors %g %g", s.alpha_C_err, s.alpha_Omega_err);
    CHECK(s.alpha_blocks_C >= 6 && s.alpha_C_err > 0, "blocks %d err %g",
          s.alpha_blocks_C, s.alpha_C_err);
    CHECK_NEAR(s.flatness_C[3], 3.0, 0.05, "flatness of C");
    CHECK_NEAR(s.flatness_Omega[3], 3.0, 0.05, "flatness of Omega");
    /* cell temperatures: the observer's equals the one computed here from
     * the same draws (to round-off), which agrees with its expectation
     * within a few of its standard errors: a sum of n_used |C|^2, each of
     * variance 2 (sx^4 + sy^4 + sz^4), sx^2 including the shear inside a
     * cell (the factors 1 - 1/k only make it smaller) */
    double sx2 = 3.1 * 3.1 + shear * shear * h * h / 12.0, sy2 = 2.3 * 2.3;
    double T_sd = sqrt(2.0 * (sx2 * sx2 + 2.0 * sy2 * sy2) / (double)n_used) /
                  3.0;
    fprintf(stderr, "  T_cell: observer %.6f, here %.6f, expected %.6f +- "
            "%.6f (observer's error %.6f)\n", s.T.mean, T_here, T_expect,
            T_sd, s.T.err);
    CHECK_NEAR(s.T.mean, T_here, 1e-9 * T_here, "T_cell vs this test's");
    CHECK_NEAR(T_here, T_expect, 4.0 * T_sd, "T_cell vs expectation");
    CHECK(s.T.err >= 0.5 * T_sd && s.T.err <= 2.0 * T_sd, "T_cell error %g, "
          "want about %g", s.T.err, T_sd);
    char dir[] = "/tmp/rg-cellobs-XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    CHECK(rgco_write(o, dir, err, sizeof err) == 0, "%s", err);
    static const char *files[] = {"cell_series.tsv", "hist_cos2psi.tsv",
                                  "hist_cospsi.tsv", "hist_phi.tsv",
                                  "hist_T.tsv",      "hist_theta.tsv",
                                  "vdf_C.tsv",       "vdf_Omega.tsv",
                                  "tailfit.tsv",     "corr.tsv"};
    /* an ideal gas has no velocity correlation against the imposed
     * profile: Gpn_xx (column 13) near 0 at every r, had the shear profile
     * not been taken out it would be near 1 at short range */
    {
        char path[512], line[1024];
        snprintf(path, sizeof path, "%s/corr.tsv", dir);
        FILE *f = fopen(path, "r");
        double sum = 0;
        int n = 0;
        while (f && fgets(line, sizeof line, f)) {
            double col[15];
            if (line[0] == '#' ||
                sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf "
                             "%lf %lf %lf",
                       &col[0], &col[1], &col[2], &col[3], &col[4], &col[5], &col[6], &col[7],
                       &col[8], &col[9], &col[10], &col[11], &col[12], &col[13],
                       &col[14]) != 15 ||
                col[0] < 1.0)
                continue;
            sum += col[12];
            n++;
        }
        if (f) fclose(f);
        CHECK(n > 50 && fabs(sum / n) < 0.01, "Gpn_xx of an ideal gas: %g over %d bins",
              n ? sum / n : 0.0, n);
    }
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        char path[512];
        struct stat st;
        snprintf(path, sizeof path, "%s/%s", dir, files[k]);
        CHECK(stat(path, &st) == 0 && st.st_size > 100, "%s missing or empty",
              files[k]);
        remove(path);
    }
    rmdir(dir);
    free(r);
    rgco_destroy(o);
    rgco_destroy(NULL);
}

/* A heating gas: Gaussian configurations whose width grows 3x over the run
 * (as at e = 1, beta = 1 under shear). Each configuration enters the VDFs
 * standardised by its own sigma, so the tails stay Gaussian; pooled raw
 * they would be a mixture of widths with flatness near 3.8. */
static void heating_gas(void)
{
    const int N = 4000, nconf = 48;
    const double L = 59.4, shear = 1.0;
    rg_rng g;
    rgrng_seed(&g, 77);
    char err[256];
    rgco *o = observer(N, L, nconf, 0);
    if (!o) return;
    rg_vec3 *r = malloc(3 * (size_t)N * sizeof *r), *v = r + N, *w = r + 2 * N;
    for (int k = 0; k < nconf; k++) {
        double s = 1.0 + 2.0 * k / (nconf - 1);
        draw_gas(&g, N, L, shear, rgv_make(2.7 * s, 1.9 * s, 1.9 * s), 4.1 * s,
                 r, v, w);
        CHECK(rgco_add(o, r, v, w, 3.3, k, err, sizeof err) == 0, "%s", err);
    }
    rgco_summary res;
    rgco_result(o, &res);
    CHECK_NEAR(res.flatness_C[3], 3.0, 0.08, "flatness of C");
    CHECK_NEAR(res.flatness_Omega[3], 3.0, 0.08, "flatness of Omega");
    CHECK_NEAR(res.alpha_C, 2.0, 0.04 + 4 * res.alpha_C_err, "alpha_C");
    CHECK_NEAR(res.alpha_Omega, 2.0, 0.04 + 4 * res.alpha_Omega_err,
               "alpha_Omega");
    CHECK(res.alpha_C_err > 0.0 && res.alpha_C_err <= 0.08 &&
              res.alpha_Omega_err > 0.0 && res.alpha_Omega_err <= 0.08,
          "alpha errors %g %g", res.alpha_C_err, res.alpha_Omega_err);
    free(r);
    rgco_destroy(o);
}

static void bad_config(void)
{
    rgco_config c;
    rgco_config_default(&c);
    c.blocks = 1;
    rgco *o = NULL;
    char err[256] = "";
    CHECK(rgco_create(&c, 100, RGT_CUBE(10.0), 1.0, 0.4, 10, &o, err,
                      sizeof err) != 0 &&
              err[0] != '\0' && o == NULL,
          "one block accepted");
}

/* A box of sides 30 x 12 x 30: G_CC and g(r) reach 0.49 of the shortest
 * side (the default 10 d would be past LY/2), and a side not > 0 is
 * refused with a message. */
static void box_sides(void)
{
    rgco_config c;
    rgco_config_default(&c);
    rgco *o = NULL;
    char err[256] = "";
    const double box[3] = {30.0, 12.0, 30.0};
    CHECK(rgco_create(&c, 100, box, 1.0, 0.4, 10, &o, err, sizeof err) ==
              RG_OK,
          "%s", err);
    rgco_destroy(o);
    o = NULL;
    const double flat[3] = {30.0, 0.0, 30.0};
    err[0] = '\0';
    CHECK(rgco_create(&c, 100, flat, 1.0, 0.4, 10, &o, err, sizeof err) ==
                  RG_ERR_PARAM &&
              strstr(err, "side Y") && o == NULL,
          "a side 0 accepted: %s", err);
}

/* The whole of a file, or NULL (caller frees); its length in *n. */
static char *slurp(const char *dir, const char *name, long *n)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    *n = ftell(f);
    rewind(f);
    char *b = malloc((size_t)*n + 1);
    if (b && fread(b, 1, (size_t)*n, f) != (size_t)*n) *n = -1;
    fclose(f);
    return b;
}

/* Saved after 13 of 30 configurations and restored into a fresh observer
 * that sees the other 17: the results and every file as the observer that
 * saw all 30. */
static void resumed(void)
{
    const int N = 1000, nconf = 30, cut = 13;
    const double L = 37.4;
    rgco *a = observer(N, L, nconf, 4), *b = observer(N, L, nconf, 4),
         *c = observer(N, L, nconf, 4);
    rg_vec3 *r = malloc(3 * (size_t)N * sizeof *r), *v = r + N, *w = r + 2 * N;
    if (!a || !b || !c || !r) return;
    rg_rng g;
    rgrng_seed(&g, 4077);
    char err[256];
    for (int k = 0; k < nconf; k++) {
        draw_gas(&g, N, L, 1.0, rgv_make(2.3, 1.7, 1.6), 3.9, r, v, w);
        CHECK(rgco_add(a, r, v, w, 0.37 * k, k, err, sizeof err) == 0, "%s",
              err);
        CHECK(rgco_add(k < cut ? b : c, r, v, w, 0.37 * k, k, err,
                       sizeof err) == 0,
              "%s", err);
        if (k != cut - 1) continue;
        rgw_out cnt = {NULL, 0};
        rgco_state_put(b, &cnt);
        unsigned char *buf = malloc(cnt.pos);
        rgw_out wr = {buf, 0};
        rgco_state_put(b, &wr);
        CHECK(wr.pos == cnt.pos, "counted %zu, wrote %zu", cnt.pos, wr.pos);
        rgw_in in = {buf, wr.pos, 0, 0};
        CHECK(rgco_state_get(c, &in, err, sizeof err) == 0 && in.pos == wr.pos,
              "%s", err);
        free(buf);
    }
    rgco_summary x, y;
    rgco_result(a, &x);
    rgco_result(c, &y);
    CHECK(memcmp(&x, &y, sizeof x) == 0, "restored: other results");
    char da[] = "/tmp/rg-cellobs-XXXXXX", dc[] = "/tmp/rg-cellobs-XXXXXX";
    CHECK(mkdtemp(da) && mkdtemp(dc), "mkdtemp");
    CHECK(rgco_write(a, da, err, sizeof err) == 0 &&
              rgco_write(c, dc, err, sizeof err) == 0,
          "%s", err);
    static const char *files[] = {"cell_series.tsv", "hist_cos2psi.tsv",
                                  "hist_cospsi.tsv", "hist_phi.tsv",
                                  "hist_T.tsv",      "hist_theta.tsv",
                                  "vdf_C.tsv",       "vdf_Omega.tsv",
                                  "tailfit.tsv",     "corr.tsv"};
    for (size_t k = 0; k < sizeof files / sizeof *files; k++) {
        long na = -2, nc = -3;
        char *fa = slurp(da, files[k], &na), *fc = slurp(dc, files[k], &nc);
        CHECK(fa && fc && na == nc && na > 0 && memcmp(fa, fc, (size_t)na) == 0,
              "%s differs after the restore", files[k]);
        free(fa);
        free(fc);
        char path[600];
        snprintf(path, sizeof path, "%s/%s", da, files[k]);
        unlink(path);
        snprintf(path, sizeof path, "%s/%s", dc, files[k]);
        unlink(path);
    }
    rmdir(da);
    rmdir(dc);
    free(r);
    rgco_destroy(a);
    rgco_destroy(b);
    rgco_destroy(c);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"cellobs_ideal_gas", ideal_gas},
        {"cellobs_heating_gas", heating_gas},
        {"cellobs_bad_config", bad_config},
        {"cellobs_box_sides", box_sides},
        {"cellobs_resumed", resumed},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
