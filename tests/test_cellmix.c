/*
 * test_cellmix.c - the cell-wise analysis of mixtures:
 * rga_cells_compute_mix against its definition and against the one-species
 * compute, the bias of cell-wise partial temperatures against its exact
 * expectation for Maxwellian velocities, and the species part of the cell
 * observer (rgco_set_species): one species of mass 1 as the observer
 * without a table, per-species results of an ideal gas in equipartition, a
 * checkpoint mid-way restored bit for bit, the untagged state (with and
 * without its species part) read as the framed one, and damaged framed
 * states refused.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "cellobs.h"
#include "harness.h"
#include "rng.h"
#include "vec.h"
#include "wire.h"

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

/* An ideal gas of two species at one temperature T: positions uniform,
 * velocities Maxwellian of variance T/m per component (on a shear profile
 * of rate shear), spins of variance T/I. */
static void ideal_mixture(rg_rng *g, int N, double L, double shear, double T,
                          const double *m, const double *I, rg_vec3 *r,
                          rg_vec3 *v, rg_vec3 *w)
{
    for (int i = 0; i < N; i++) {
        r[i] = rand_box(g, L);
        v[i] = rand_normal3(g, sqrt(T / m[i]));
        v[i].x += shear * r[i].y;
        w[i] = rand_normal3(g, sqrt(T / I[i]));
    }
}

/* Equal masses 1, I = kappa/4, d^3 = 1: the values of rga_cells_compute. */
static void t_equal_masses(void)
{
    enum { N = 900 };
    static rg_vec3 r[N], v[N], w[N], C1[N], O1[N], C2[N], O2[N];
    static double m[N], I[N], d3[N];
    rg_rng g;
    rgrng_seed(&g, 2385);
    double kappa = 0.4, L = 17.3;
    for (int i = 0; i < N; i++) m[i] = 1.0, I[i] = 0.25 * kappa, d3[i] = 1.0;
    ideal_mixture(&g, N, L, 0.7, 2.5, m, I, r, v, w);
    for (unsigned flags = 0; flags < 4; flags++) {
        rga_cells *a = NULL, *b = NULL;
        CHECK(rga_cells_create(5, N, flags, &a) == RG_OK, "create");
        CHECK(rga_cells_create(5, N, flags, &b) == RG_OK, "create");
        if (!a || !b) return;
        CHECK(rga_cells_compute(a, N, r, v, w, RGT_CUBE(L), 0.7, kappa, C1,
                                O1) == RG_OK,
              "compute");
        CHECK(rga_cells_compute_mix(b, N, r, v, w, RGT_CUBE(L), 0.7, m, I, d3,
                                    C2, O2) ==
                  RG_OK,
              "compute_mix");
        double worst = 0.0;
        for (int k = 0; k < a->ncell; k++) {
            CHECK(a->count[k] == b->count[k], "cell %d count", k);
            worst = fmax(worst, fabs(a->phi[k] - b->phi[k]));
            if (a->count[k] < 2) continue;
            worst = fmax(worst, fabs(a->T[k] - b->T[k]) / a->T[k]);
            worst = fmax(worst, fabs(a->theta[k] - b->theta[k]) / a->theta[k]);
        }
        for (int i = 0; i < N; i++) {
            if (!rgv_isfinite(C1[i])) {
                CHECK(!rgv_isfinite(C2[i]), "particle %d: a lone one", i);
                continue;
            }
            worst = fmax(worst, sqrt(rgv_norm2(rgv_sub(C1[i], C2[i]))));
            worst = fmax(worst, sqrt(rgv_norm2(rgv_sub(O1[i], O2[i]))));
        }
        worst = fmax(worst, fabs(a->T_mean - b->T_mean) / a->T_mean);
        worst = fmax(worst, fabs(a->theta_mean - b->theta_mean) / a->theta_mean);
        CHECK(a->nvalid == b->nvalid && a->nused == b->nused, "counts");
        CHECK(worst < 1e-12, "flags %u: largest difference %.3g", flags, worst);
        rga_cells_destroy(a);
        rga_cells_destroy(b);
    }
}

/* Unequal masses: in every cell sum m C = 0 and sum I Omega = 0, T and
 * theta are sum m C.C / (3k) and sum I Omega.Omega / (3k) of those C, phi
 * counts each d^3. */
static void t_definition(void)
{
    enum { N = 700 };
    static rg_vec3 r[N], v[N], w[N], C[N], O[N];
    static double m[N], I[N], d3[N];
    rg_rng g;
    rgrng_seed(&g, 7741);
    double L = 15.1;
    for (int i = 0; i < N; i++) {
        double d = 1.0 + 1.7 * rgrng_uniform(&g);
        m[i] = 0.3 + 9.0 * rgrng_uniform(&g);
        I[i] = (0.1 + 0.5 * rgrng_uniform(&g)) * m[i] * d * d / 4.0;
        d3[i] = d * d * d;
    }
    ideal_mixture(&g, N, L, 1.3, 1.7, m, I, r, v, w);
    rga_cells *c = NULL;
    CHECK(rga_cells_create(4, N, 0, &c) == RG_OK, "create");
    if (!c) return;
    CHECK(rga_cells_compute_mix(c, N, r, v, w, RGT_CUBE(L), 1.3, m, I, d3, C,
                                O) == RG_OK,
          "compute");
    int nc = c->ncell;
    rg_vec3 *P = calloc((size_t)nc, sizeof *P), *S = calloc((size_t)nc, sizeof *S);
    double *e = calloc((size_t)nc, sizeof *e), *f = calloc((size_t)nc, sizeof *f),
           *vol = calloc((size_t)nc, sizeof *vol), *scale = calloc((size_t)nc, sizeof *scale);
    int *cnt = calloc((size_t)nc, sizeof *cnt);
    double h = L / 4;
    for (int i = 0; i < N; i++) {
        int k = rga_cell_coord(r[i].x, L, 4) +
                4 * (rga_cell_coord(r[i].y, L, 4) + 4 * rga_cell_coord(r[i].z, L, 4));
        CHECK(k == c->cell_of[i], "particle %d's cell", i);
        cnt[k]++;
        vol[k] += d3[i];
        if (!rgv_isfinite(C[i])) continue;
        P[k] = rgv_axpy(P[k], m[i], C[i]);
        S[k] = rgv_axpy(S[k], I[i], O[i]);
        e[k] += m[i] * rgv_norm2(C[i]);
        f[k] += I[i] * rgv_norm2(O[i]);
        scale[k] += m[i] * sqrt(rgv_norm2(v[i])) + I[i] * sqrt(rgv_norm2(w[i]));
    }
    double wP = 0, wT = 0, wphi = 0, sc = 0;
    for (int k = 0; k < nc; k++) {
        wphi = fmax(wphi, fabs(c->phi[k] - 3.14159265358979323846 / 6 * vol[k] /
                                               (h * h * h)));
        if (cnt[k] < 2) continue;
        wP = fmax(wP, (sqrt(rgv_norm2(P[k])) + sqrt(rgv_norm2(S[k]))) / scale[k]);
        wT = fmax(wT, fabs(c->T[k] - e[k] / (3.0 * cnt[k])) / c->T[k]);
        wT = fmax(wT, fabs(c->theta[k] - f[k] / (3.0 * cnt[k])) / c->theta[k]);
        sc += e[k];
    }
    CHECK(wP < 1e-13, "sum m C, sum I Omega in a cell: %.3g", wP);
    CHECK(wT < 1e-13, "T, theta of a cell: %.3g", wT);
    CHECK(wphi < 1e-14, "phi of a cell: %.3g", wphi);
    CHECK(fabs(c->T_mean - sc / (3.0 * c->nvalid)) < 1e-13 * c->T_mean,
          "T_mean");
    free(P), free(S), free(e), free(f), free(vol), free(scale), free(cnt);
    rga_cells_destroy(c);
}

/* Maxwellian velocities of one temperature T, masses 1 and 8: for every
 * particle E[m_i C_i^2] = 3 T (1 - m_i / M) with M its cell's mass (the
 * variance of v_i - sum m v / M), so the cell-wise partial temperature of
 * each species is T times the mean of 1 - m_i/M over its particles; with
 * RGA_CELLS_BESSEL it is T. */
static void t_bias(void)
{
    enum { N = 1200, CONF = 150 };
    static rg_vec3 r[N], v[N], w[N], C[N], O[N];
    static double m[N], I[N], d3[N];
    rg_rng g;
    rgrng_seed(&g, 90210);
    double L = 20.0, T = 1.9;
    for (int i = 0; i < N; i++) {
        int big = i >= N / 2;
        m[i] = big ? 8.0 : 1.0;
        I[i] = 0.1 * m[i] * (big ? 4.0 : 1.0);
        d3[i] = big ? 8.0 : 1.0;
    }
    for (int bessel = 0; bessel < 2; bessel++) {
        rga_cells *c = NULL;
        CHECK(rga_cells_create(5, N, bessel ? RGA_CELLS_BESSEL : 0, &c) == RG_OK,
              "create");
        if (!c) return;
        /* per species: sum of m C^2 / 3 and of its expectation, and of
         * squares for the error */
        double s[2] = {0, 0}, q[2] = {0, 0}, want[2] = {0, 0}, so[2] = {0, 0},
               wo[2] = {0, 0}, qo[2] = {0, 0};
        double n[2] = {0, 0};
        for (int k = 0; k < CONF; k++) {
            ideal_mixture(&g, N, L, 0.0, T, m, I, r, v, w);
            CHECK(rga_cells_compute_mix(c, N, r, v, w, RGT_CUBE(L), 0.0, m, I,
                                        d3, C,
                                        O) == RG_OK,
                  "compute");
            for (int i = 0; i < N; i++) {
                if (!rgv_isfinite(C[i])) continue;
                int a = m[i] > 1.0;
                int cell = c->cell_of[i];
                double M = c->msum[cell], J = c->isum[cell];
                double x = m[i] * rgv_norm2(C[i]) / 3.0,
                       y = I[i] * rgv_norm2(O[i]) / 3.0;
                s[a] += x;
                q[a] += x * x;
                so[a] += y;
                qo[a] += y * y;
                want[a] += bessel ? T : T * (1.0 - m[i] / M);
                wo[a] += bessel ? T : T * (1.0 - I[i] / J);
                n[a]++;
            }
        }
        for (int a = 0; a < 2; a++) {
            double mean = s[a] / n[a], err = sqrt((q[a] / n[a] - mean * mean) / n[a]);
            double meo = so[a] / n[a], ero = sqrt((qo[a] / n[a] - meo * meo) / n[a]);
            char what[96];
            snprintf(what, sizeof what, "%s, species %d: m C^2/3", bessel ? "Bessel" : "plain", a);
            CHECK_SIGMA(mean, want[a] / n[a], 4.0, err, 0.02, what);
            snprintf(what, sizeof what, "%s, species %d: I Omega^2/3", bessel ? "Bessel" : "plain", a);
            CHECK_SIGMA(meo, wo[a] / n[a], 4.0, ero, 0.02, what);
            if (!bessel && a == 1)
                CHECK(want[a] / n[a] < 0.85 * T, "the big spheres' bias is "
                      "large (%.3f T), so the test can tell", want[a] / n[a] / T);
        }
        rga_cells_destroy(c);
    }
}

/* An observer of N particles with or without a species table. */
static rgco *observer(int N, double L, int nconf, int ns, const int *spec,
                      const double *mass, const double *diam, const double *kap)
{
    rgco_config cc;
    rgco_config_default(&cc);
    cc.cells = 5;
    cc.corr_every = 4;
    rgco *o = NULL;
    char err[300];
    CHECK(rgco_create(&cc, N, RGT_CUBE(L), 0.5, kap ? kap[0] : 0.4,
                      (size_t)nconf, &o, err,
                      sizeof err) == RG_OK,
          "%s", err);
    if (o && ns > 0)
        CHECK(rgco_set_species(o, ns, spec, mass, diam, kap, err, sizeof err) ==
                  RG_OK,
              "%s", err);
    return o;
}

/* One species of mass 1 through rgco_set_species: the results of the
 * observer without a table, to round-off. */
static void t_one_species(void)
{
    enum { N = 1000, CONF = 24 };
    static rg_vec3 r[N], v[N], w[N];
    static double m[N], I[N];
    static int spec[N];
    double mass = 1.0, diam = 1.0, kap = 0.4, L = 21.0;
    for (int i = 0; i < N; i++) m[i] = 1.0, I[i] = 0.1, spec[i] = 0;
    rgco *a = observer(N, L, CONF, 0, NULL, NULL, NULL, &kap);
    rgco *b = observer(N, L, CONF, 1, spec, &mass, &diam, &kap);
    if (!a || !b) return;
    rg_rng g;
    rgrng_seed(&g, 5150);
    char err[300];
    for (int k = 0; k < CONF; k++) {
        ideal_mixture(&g, N, L, 0.5, 1.0, m, I, r, v, w);
        CHECK(rgco_add(a, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgco_add(b, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s", err);
    }
    rgco_summary x, y;
    rgco_result(a, &x);
    rgco_result(b, &y);
    CHECK(x.nspecies == 0 && y.nspecies == 1, "species %d %d", x.nspecies,
          y.nspecies);
    CHECK_NEAR(x.T.mean, y.T.mean, 1e-12 * x.T.mean, "T_cell");
    CHECK_NEAR(x.theta.mean, y.theta.mean, 1e-12 * x.theta.mean, "theta_cell");
    CHECK_NEAR(x.Lambda.mean, y.Lambda.mean, 1e-12, "Lambda_cell");
    CHECK_NEAR(x.flatness_C[3], y.flatness_C[3], 1e-9, "flatness_C");
    CHECK_NEAR(x.alpha_C, y.alpha_C, 1e-6, "alpha_C");
    const rgco_species_summary *s = &y.species[0];
    CHECK_NEAR(s->T.mean, x.T.mean, 1e-12 * x.T.mean, "the species' T_cell");
    CHECK_NEAR(s->Lambda.mean, x.Lambda.mean, 1e-12, "the species' Lambda");
    CHECK_NEAR(s->flatness_Omega[3], x.flatness_Omega[3], 1e-9,
               "the species' flatness_Omega");
    CHECK(s->T_ratio.mean == 1.0, "T over itself");
    rgco_destroy(a);
    rgco_destroy(b);
}

/* Particles of their own sizes (rgco_set_sizes): sizes equal to their
 * species' give that species table's results to round-off; a polydisperse
 * ideal gas in equipartition (masses log-uniform over 0.2 .. 5, one
 * species) has Gaussian sqrt(m) C and sqrt(I) Omega only when every
 * particle's own m and I weigh them (with the species' mass the widths
 * spread and the flatness rises well above 3). */
static void t_sized(void)
{
    enum { N = 1600, CONF = 30 };
    static rg_vec3 r[N], v[N], w[N];
    static double m[N], I[N], mo[N], dof[N];
    static int spec[N];
    double mass[2] = {1.0, 8.0}, diam[2] = {1.0, 2.0}, kap[2] = {0.4, 0.5};
    double L = 24.0, T = 1.7;
    char err[300];
    for (int i = 0; i < N; i++) {
        spec[i] = i % 3 == 0;
        m[i] = mo[i] = mass[spec[i]];
        dof[i] = diam[spec[i]];
        I[i] = 0.25 * kap[spec[i]] * m[i] * dof[i] * dof[i];
    }
    rgco *a = observer(N, L, CONF, 2, spec, mass, diam, kap);
    rgco *b = observer(N, L, CONF, 2, spec, mass, diam, kap);
    if (!a || !b) return;
    CHECK(rgco_set_sizes(b, mo, dof, err, sizeof err) == RG_OK, "%s", err);
    rg_rng g;
    rgrng_seed(&g, 6121);
    for (int k = 0; k < CONF; k++) {
        ideal_mixture(&g, N, L, 0.5, T, m, I, r, v, w);
        CHECK(rgco_add(a, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgco_add(b, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s", err);
    }
    rgco_summary x, y;
    rgco_result(a, &x);
    rgco_result(b, &y);
    CHECK_NEAR(x.T.mean, y.T.mean, 1e-12 * x.T.mean, "T_cell");
    CHECK_NEAR(x.flatness_C[3], y.flatness_C[3], 1e-9, "flatness_C");
    for (int s = 0; s < 2; s++) {
        CHECK_NEAR(x.species[s].T.mean, y.species[s].T.mean,
                   1e-12 * x.species[s].T.mean, "species T_cell");
        CHECK_NEAR(x.species[s].theta.mean, y.species[s].theta.mean,
                   1e-12 * x.species[s].theta.mean, "species theta_cell");
    }
    rgco_destroy(a);
    rgco_destroy(b);

    /* one polydisperse species: d from 0.6 to 1.7, m = d^3 * (log-uniform
     * factor), so that mass and size vary apart */
    int one[N] = {0};
    double m1 = 1.0, d1 = 1.0, k1 = 0.4;
    for (int i = 0; i < N; i++) {
        dof[i] = 0.6 + 1.1 * rgrng_uniform(&g);
        mo[i] = exp(log(0.2) + log(25.0) * rgrng_uniform(&g));
        m[i] = mo[i];
        I[i] = 0.25 * k1 * mo[i] * dof[i] * dof[i];
    }
    rgco *c = observer(N, L, CONF, 1, one, &m1, &d1, &k1);
    rgco *u = observer(N, L, CONF, 1, one, &m1, &d1, &k1);
    if (!c || !u) return;
    CHECK(rgco_set_sizes(c, mo, dof, err, sizeof err) == RG_OK, "%s", err);
    for (int k = 0; k < CONF; k++) {
        ideal_mixture(&g, N, L, 0.0, T, m, I, r, v, w);
        CHECK(rgco_add(c, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgco_add(u, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s", err);
    }
    rgco_result(c, &x);
    rgco_result(u, &y);
    fprintf(stderr, "  polydisperse: flatness C %.4f Omega %.4f (own sizes), "
            "%.4f %.4f (species' mass); T_cell %.4f, %.4f\n", x.flatness_C[3],
            x.flatness_Omega[3], y.flatness_C[3], y.flatness_Omega[3],
            x.species[0].T.mean, y.species[0].T.mean);
    CHECK(fabs(x.flatness_C[3] - 3.0) < 0.1 &&
              fabs(x.flatness_Omega[3] - 3.0) < 0.1,
          "own sizes: Gaussian (flatness %.4f %.4f)", x.flatness_C[3],
          x.flatness_Omega[3]);
    CHECK(fabs(x.species[0].flatness_C[3] - 3.0) < 0.1,
          "the species' own VDF, weighted: flatness %.4f",
          x.species[0].flatness_C[3]);
    CHECK(y.flatness_C[3] > 3.5, "the species' mass alone is not (%.4f)",
          y.flatness_C[3]);
    /* each particle's m C^2 has mean 3 T (1 - m/M): between 0.5 T and T */
    CHECK(x.species[0].T.mean < T && x.species[0].T.mean > 0.5 * T,
          "T_cell %.4f of T %.4f", x.species[0].T.mean, T);
    CHECK(rgco_set_sizes(c, mo, dof, err, sizeof err) == RG_ERR_PARAM,
          "sizes after the first configuration are refused");
    mo[7] = -1.0;
    rgco *z = observer(N, L, CONF, 1, one, &m1, &d1, &k1);
    if (z) {
        CHECK(rgco_set_sizes(z, mo, dof, err, sizeof err) == RG_ERR_PARAM,
              "a negative mass is refused");
        CHECK(strstr(err, "particle 7") != NULL, "names the particle: %s", err);
    }
    rgco_destroy(z);
    rgco_destroy(c);
    rgco_destroy(u);
}


/* ---- the untagged state, rebuilt from the framed one ---- */

typedef struct {
    const uint8_t *p;
    size_t len;
} bytes;

static uint64_t u64_at(const uint8_t *p)
{
    uint64_t u;
    memcpy(&u, p, 8);
    return u;
}

/* The payload of the record of tag in a framed state (len 0: none). */
static bytes record_of(const uint8_t *st, size_t len, uint64_t tag)
{
    bytes b = {NULL, 0};
    size_t at = 24, nrec = (size_t)u64_at(st + 16);
    for (size_t k = 0; k < nrec && at + 16 <= len; k++) {
        size_t n = (size_t)u64_at(st + at + 8);
        if (u64_at(st + at) == tag) {
            b.p = st + at + 16;
            b.len = n;
        }
        at += 16 + n;
    }
    return b;
}

/* Bytes of a counted block of doubles at p. */
static size_t block_len(const uint8_t *p) { return 8 + 8 * (size_t)u64_at(p); }

static void put(uint8_t **w, const void *p, size_t n)
{
    memcpy(*w, p, n);
    *w += n;
}

/* The untagged layout (docs/formats.md) of a framed state of an observer
 * with the correlation pass and n configurations (n below its series'
 * capacity): n, passes, series to phi, the cell-wise correlation; then
 * the VDF scales, T1 to theta, the VDF blocks, the profile's correlation;
 * with species, their tag and part. Returns the length written to out. */
static size_t untagged(const uint8_t *st, size_t len, int species,
                       uint8_t *out)
{
    uint64_t n = u64_at(st + 8);
    bytes ce = record_of(st, len, UINT64_C(0x534c4c4543424f31)),
          vd = record_of(st, len, UINT64_C(0x2046445642424f31)),
          co = record_of(st, len, UINT64_C(0x2052524f43424f31)),
          sp = record_of(st, len, UINT64_C(0x5345494345505331));
    size_t c1 = 32 * (size_t)n;
    for (int h = 0; h < 3; h++) c1 += block_len(ce.p + c1);
    size_t k1 = 8 + block_len(co.p + 8);
    uint8_t *w = out;
    put(&w, &n, 8);
    put(&w, co.p, 8);
    put(&w, ce.p, c1);
    put(&w, co.p + 8, k1 - 8);
    if (n > 0) {
        put(&w, vd.p, 48);
        put(&w, ce.p + c1, ce.len - c1);
        put(&w, vd.p + 48, vd.len - 48);
        put(&w, co.p + k1, co.len - k1);
    }
    if (species && sp.p) {
        uint64_t tag = UINT64_C(0x5345494345505331);
        put(&w, &tag, 8);
        put(&w, sp.p, sp.len);
    }
    return (size_t)(w - out);
}

/* Restore bytes st[0, len) followed by 8 bytes of what follows into q:
 * the status, and the bytes read in *used. */
static rg_status restore(rgco *q, const uint8_t *st, size_t len, size_t *used,
                         char *err, size_t elen)
{
    uint8_t *buf = malloc(len + 8);
    memcpy(buf, st, len);
    uint64_t next = 777;
    memcpy(buf + len, &next, 8);
    rgw_in in = {buf, len + 8, 0, 0};
    rg_status s = rgco_state_get(q, &in, err, elen);
    *used = in.pos;
    free(buf);
    return s;
}

/* A 1:2 binary (masses 1:8) in equipartition, Maxwellian: each species'
 * cell-wise T is T times the mean of 1 - m/M (t_bias), its Lambda 1/3, its
 * C and Omega Gaussian up to the spread of cell variances (flatness near
 * 3), and a checkpoint taken mid-way gives the same results bit for bit. */
static void t_observer_binary(void)
{
    enum { N = 1600, CONF = 40 };
    static rg_vec3 r[N], v[N], w[N];
    static double m[N], I[N];
    static int spec[N];
    double mass[2] = {1.0, 8.0}, diam[2] = {1.0, 2.0}, kap[2] = {0.4, 0.5};
    double L = 24.0, T = 3.1;
    for (int i = 0; i < N; i++) {
        spec[i] = i % 3 == 0; /* not in species order */
        m[i] = mass[spec[i]];
        I[i] = 0.25 * kap[spec[i]] * m[i] * diam[spec[i]] * diam[spec[i]];
    }
    rgco *o = observer(N, L, CONF, 2, spec, mass, diam, kap);
    rgco *p = observer(N, L, CONF, 2, spec, mass, diam, kap);
    rgco *q = observer(N, L, CONF, 2, spec, mass, diam, kap);
    if (!o || !p || !q) return;
    rg_rng g;
    rgrng_seed(&g, 1999);
    char err[300];
    uint8_t *blob = NULL;
    size_t blen = 0;
    for (int k = 0; k < CONF; k++) {
        ideal_mixture(&g, N, L, 0.0, T, m, I, r, v, w);
        CHECK(rgco_add(o, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s", err);
        if (k >= CONF / 2)
            CHECK(rgco_add(p, r, v, w, 0.0, k, err, sizeof err) == RG_OK, "%s",
                  err);
        if (k == CONF / 2 - 1) { /* the state of o, into p */
            rgw_out cnt = {NULL, 0};
            rgco_state_put(o, &cnt);
            blen = cnt.pos;
            blob = malloc(blen + 8);
            rgw_out wr = {blob, 0};
            rgco_state_put(o, &wr);
            rgw_u64(&wr, 12345); /* what follows in a run's blob */
            rgw_in in = {blob, blen + 8, 0, 0};
            CHECK(rgco_state_get(p, &in, err, sizeof err) == RG_OK, "%s", err);
            CHECK(in.pos == blen, "read %zu of %zu bytes", in.pos, blen);
        }
    }
    rgco_summary a, b;
    rgco_result(o, &a);
    rgco_result(p, &b);
    CHECK(a.nspecies == 2 && b.nspecies == 2, "two species");
    CHECK(memcmp(&a, &b, sizeof a) == 0, "restored mid-way: the same results");
    for (int s = 0; s < 2; s++) {
        const rgco_species_summary *x = &a.species[s];
        fprintf(stderr, "  species %d: T_cell %.4f +- %.4f, Lambda %.4f +- "
                "%.4f, flatness C %.4f Omega %.4f\n", s, x->T.mean, x->T.err,
                x->Lambda.mean, x->Lambda.err, x->flatness_C[3],
                x->flatness_Omega[3]);
        CHECK_SIGMA(x->Lambda.mean, 1.0 / 3.0, 4.0, x->Lambda.err, 0.01,
                    "the species' Lambda");
        CHECK(fabs(x->flatness_C[3] - 3.0) < 0.1 &&
                  fabs(x->flatness_Omega[3] - 3.0) < 0.1,
              "species %d flatness %.4f %.4f", s, x->flatness_C[3],
              x->flatness_Omega[3]);
        CHECK(x->T.mean < T && x->T.mean > 0.5 * T, "T_cell %.4f", x->T.mean);
    }
    CHECK(a.species[1].T.mean < a.species[0].T.mean,
          "the big spheres' cell-wise T is biased lower (%.4f vs %.4f)",
          a.species[1].T.mean, a.species[0].T.mean);
    /* the untagged state of p's blob (taken mid-way), with and without its
     * species part, read into fresh observers */
    {
        uint8_t *old = malloc(blen + 8);
        for (int with = 1; with >= 0; with--) {
            size_t olen = untagged(blob, blen, with, old), used = 0;
            CHECK(olen > 0 && olen < blen, "untagged %zu bytes of %zu", olen,
                  blen);
            rgco *u = observer(N, L, CONF, 2, spec, mass, diam, kap);
            if (!u) break;
            CHECK(restore(u, old, olen, &used, err, sizeof err) == RG_OK, "%s",
                  err);
            CHECK(used == olen, "stopped before what follows (%zu, %zu)",
                  used, olen);
            /* framed again: the framed state it came from, byte for byte
             * (without the species' part: its first bytes and no species
             * record) */
            rgw_out cnt = {NULL, 0};
            rgco_state_put(u, &cnt);
            uint8_t *again = malloc(cnt.pos);
            rgw_out wr = {again, 0};
            rgco_state_put(u, &wr);
            CHECK(with ? cnt.pos == blen && memcmp(again, blob, blen) == 0
                       : cnt.pos < blen &&
                             memcmp(again + 24, blob + 24, cnt.pos - 24) == 0,
                  "framed again: %zu bytes, %zu before", cnt.pos, blen);
            free(again);
            rgco_summary c;
            rgco_result(u, &c);
            CHECK(c.nspecies == (with ? 2 : 0), "%d species' results",
                  c.nspecies);
            rgco_destroy(u);
        }
        free(old);
    }
    /* damaged framed states are refused: a record one byte short, an
     * unknown tag, the header's count of records one too many */
    {
        uint8_t *bad = malloc(blen);
        size_t used;
        rgco *u = observer(N, L, CONF, 2, spec, mass, diam, kap);
        memcpy(bad, blob, blen);
        uint64_t n = u64_at(bad + 24 + 8) - 8;
        memcpy(bad + 24 + 8, &n, 8);
        CHECK(u && restore(u, bad, blen, &used, err, sizeof err) ==
                       RG_ERR_FORMAT,
              "a record 8 bytes short accepted");
        rgco_destroy(u);
        u = observer(N, L, CONF, 2, spec, mass, diam, kap);
        memcpy(bad, blob, blen);
        bad[24] ^= 0x40;
        CHECK(u && restore(u, bad, blen, &used, err, sizeof err) ==
                       RG_ERR_FORMAT && strstr(err, "unknown"),
              "an unknown tag accepted (%s)", err);
        rgco_destroy(u);
        u = observer(N, L, CONF, 2, spec, mass, diam, kap);
        memcpy(bad, blob, blen);
        n = u64_at(bad + 16) + 1;
        memcpy(bad + 16, &n, 8);
        CHECK(u && restore(u, bad, blen, &used, err, sizeof err) ==
                       RG_ERR_FORMAT,
              "a fifth record accepted");
        rgco_destroy(u);
        free(bad);
    }
    free(blob);
    rgco_destroy(o);
    rgco_destroy(p);
    rgco_destroy(q);
}

/* Bad tables are refused. */
static void t_refusals(void)
{
    int spec[4] = {0, 1, 2, 0};
    double mass[3] = {1, 2, 3}, diam[3] = {1, 1, 1}, kap[3] = {0.4, 0.4, 0.4};
    char err[300];
    rgco *o = observer(4, 10.0, 2, 0, NULL, NULL, NULL, kap);
    if (!o) return;
    CHECK(rgco_set_species(o, 2, spec, mass, diam, kap, err, sizeof err) ==
              RG_ERR_PARAM,
          "a particle of species 2 of 2");
    mass[1] = -1;
    CHECK(rgco_set_species(o, 3, spec, mass, diam, kap, err, sizeof err) ==
              RG_ERR_PARAM,
          "a negative mass");
    mass[1] = 2;
    CHECK(rgco_set_species(o, 9, spec, mass, diam, kap, err, sizeof err) ==
              RG_ERR_PARAM,
          "nine species");
    CHECK(rgco_set_species(o, 3, spec, mass, diam, kap, err, sizeof err) ==
              RG_OK,
          "%s", err);
    CHECK(rgco_set_species(o, 3, spec, mass, diam, kap, err, sizeof err) ==
              RG_ERR_PARAM,
          "twice");
    rgco_destroy(o);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"equal_masses", t_equal_masses},
        {"definition", t_definition},
        {"bias", t_bias},
        {"one_species", t_one_species},
        {"observer_binary", t_observer_binary},
        {"sized", t_sized},
        {"refusals", t_refusals},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
