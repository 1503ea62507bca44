/*
 * test_cellobs.c - the run-level observer of the paper's cell-wise
 * quantities, on synthetic ideal-gas configurations with a known answer:
 * independent Gaussian velocities and spins around a linear shear profile
 * give Lambda = 1/3, alpha = 2 for C and Omega, flatness 3 (up to the known
 * small bias of ten-particle cells), and every data file.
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
    CHECK(rgco_create(&c, N, L, 1.0, 0.4, (size_t)nconf, &o, err, sizeof err) == 0,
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
    for (int k = 0; k < nconf; k++) {
        draw_gas(&g, N, L, shear, rgv_make(3.1, 2.3, 2.3), 5.0, r, v, w);
        CHECK(rgco_add(o, r, v, w, 17.3, k, err, sizeof err) == 0, "%s", err);
    }
    rgco_summary s;
    rgco_result(o, &s);
    CHECK(s.samples == (size_t)nconf, "samples %zu", s.samples);
    CHECK_NEAR(s.Lambda.mean, 1.0 / 3.0, 5 * s.Lambda.err + 1e-3, "Lambda");
    /* cells of ~8 particles bias alpha slightly low (analysis.h) */
    CHECK_NEAR(s.alpha_C, 2.0, 0.03 + 4 * s.alpha_C_err, "alpha_C");
    CHECK_NEAR(s.alpha_Omega, 2.0, 0.03 + 4 * s.alpha_Omega_err, "alpha_Omega");
    CHECK(s.alpha_blocks_C >= 6 && s.alpha_C_err > 0, "blocks %d err %g",
          s.alpha_blocks_C, s.alpha_C_err);
    CHECK_NEAR(s.flatness_C[3], 3.0, 0.05, "flatness of C");
    CHECK_NEAR(s.flatness_Omega[3], 3.0, 0.05, "flatness of Omega");
    /* cell temperatures: <C.C>/3 with C relative to the cell mean is
     * (1 - 1/k) of the true one plus the shear inside a cell, h^2/12 in x */
    double T_true = (3.1 * 3.1 + 2 * 2.3 * 2.3) / 3.0;
    CHECK(s.T.mean > 0.75 * T_true && s.T.mean < 1.2 * T_true, "T_cell %g",
          s.T.mean);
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
    CHECK(rgco_create(&c, 100, 10.0, 1.0, 0.4, 10, &o, err, sizeof err) != 0 &&
              err[0] != '\0' && o == NULL,
          "one block accepted");
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"cellobs_ideal_gas", ideal_gas},
        {"cellobs_heating_gas", heating_gas},
        {"cellobs_bad_config", bad_config},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
