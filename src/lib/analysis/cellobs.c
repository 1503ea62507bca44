/*
 * cellobs.c - the paper's cell-wise observables over a run (see cellobs.h).
 *
 * Per configuration: cell means (rga_cells_compute) give each particle's
 * C and Omega; from them Lambda and the cos Psi histograms, the cell
 * distributions, one VDF block of C and one of Omega; every corr_every
 * configurations also G_CC(r) and g(r). At the end the blocks are merged for
 * the plotted VDFs and fitted one by one for the exponents' error bars.
 */
#include "cellobs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boundary.h"
#include "cells.h"
#include "combine.h"
#include "corr.h"
#include "hist.h"
#include "lambda.h"
#include "tailfit.h"
#include "vdf.h"
#include "durable.h"
#include "wire.h"

#define MAXBLOCK 64

struct rgco {
    rgco_config c;
    int N;
    double L, shear, kappa;
    size_t expected;     /* configurations announced */
    size_t n;            /* configurations added */
    rga_cells *cells;
    rg_vec3 *C, *Om;     /* [N] cell-wise peculiar velocities and spins */
    rg_vec3 *X;          /* [N] C or Omega standardised for the VDFs */
    rga_hist *cos2, *cosp, *hphi, *hT, *htheta;
    rga_vdf3 *vC[MAXBLOCK], *vO[MAXBLOCK]; /* one block each */
    rg_vec3 sC, sO;      /* first-estimate sigmas of C and Omega */
    double T1, th1;      /* first cell-wise T and theta (histogram ranges) */
    rga_corr *corr;      /* NULL when corr_every = 0 or the box is small */
    rga_corr *corr_g;    /* the same with C = c - shear y x (the imposed
                            profile), which keeps correlations longer than
                            a cell; NULL with corr */
    int corr_n;          /* configurations in corr */
    double *t, *lam, *Tc, *thc; /* [cap] the per-configuration series */
    size_t cap;
    /* a mixture (rgco_set_species; ns 0: one species, m = 1) */
    int ns;
    int sp_lost;         /* 1: resumed from a state without the species'
                            part: no per-species results */
    int *spec;           /* [N] species of each particle */
    double *pm, *pI, *pd3; /* [N] each particle's m, I and d^3 */
    double sm[RGCO_SPECIES_MAX], sI[RGCO_SPECIES_MAX]; /* each species' m, I */
    double skap[RGCO_SPECIES_MAX]; /* each species' kappa */
    int sized;           /* 1: masses of their own (rgco_set_sizes) */
    rg_vec3 *Y, *Z;      /* [N] work: weighted or one species' C, Omega */
    double *sp_T[RGCO_SPECIES_MAX], *sp_th[RGCO_SPECIES_MAX],
        *sp_lam[RGCO_SPECIES_MAX]; /* [cap] each species' series */
    rga_vdf3 *svC[RGCO_SPECIES_MAX][MAXBLOCK], *svO[RGCO_SPECIES_MAX][MAXBLOCK];
    rg_vec3 ssC[RGCO_SPECIES_MAX], ssO[RGCO_SPECIES_MAX]; /* their scales */
};

void rgco_config_default(rgco_config *c)
{
    c->cells = 10;
    c->blocks = 8;
    c->corr_every = 10;
    c->corr_rmax = 10.0;
    c->corr_bins = 100;
    c->vdf_bins = 480;
    c->vdf_range = 12.0;
}

void rgco_destroy(rgco *o)
{
    if (!o) return;
    rga_cells_destroy(o->cells);
    free(o->C);
    free(o->Om);
    free(o->X);
    rga_hist_destroy(o->cos2);
    rga_hist_destroy(o->cosp);
    rga_hist_destroy(o->hphi);
    rga_hist_destroy(o->hT);
    rga_hist_destroy(o->htheta);
    for (int b = 0; b < MAXBLOCK; b++) {
        rga_vdf3_destroy(o->vC[b]);
        rga_vdf3_destroy(o->vO[b]);
    }
    rga_corr_destroy(o->corr);
    rga_corr_destroy(o->corr_g);
    free(o->t);
    free(o->lam);
    free(o->Tc);
    free(o->thc);
    free(o->spec);
    free(o->pm);
    free(o->pI);
    free(o->pd3);
    free(o->Y);
    free(o->Z);
    for (int a = 0; a < RGCO_SPECIES_MAX; a++) {
        free(o->sp_T[a]);
        free(o->sp_th[a]);
        free(o->sp_lam[a]);
        for (int b = 0; b < MAXBLOCK; b++) {
            rga_vdf3_destroy(o->svC[a][b]);
            rga_vdf3_destroy(o->svO[a][b]);
        }
    }
    free(o);
}

rg_status rgco_create(const rgco_config *c, int N, double L, double shear,
                double kappa, size_t expected, rgco **out, char *err,
                size_t len)
{
    if (c->cells < 1 || c->cells > 100 || c->blocks < 2 ||
        c->blocks > MAXBLOCK || c->corr_every < 0 || c->corr_bins < 1 ||
        c->corr_bins > 65535 ||
        c->vdf_bins < 20 || c->vdf_bins % 2 || !(c->vdf_range > 2) ||
        !(c->corr_rmax > 0)) {
        snprintf(err, len, "cell observer: a setting is out of range");
        return RG_ERR_PARAM;
    }
    rgco *o = calloc(1, sizeof *o);
    if (!o) goto nomem;
    o->c = *c;
    o->N = N;
    o->L = L;
    o->shear = shear;
    o->kappa = kappa;
    o->expected = expected > 0 ? expected : 1;
    o->cap = o->expected + 16;
    o->C = malloc((size_t)N * sizeof *o->C);
    o->Om = malloc((size_t)N * sizeof *o->Om);
    o->X = malloc((size_t)N * sizeof *o->X);
    o->t = malloc(o->cap * sizeof *o->t);
    o->lam = malloc(o->cap * sizeof *o->lam);
    o->Tc = malloc(o->cap * sizeof *o->Tc);
    o->thc = malloc(o->cap * sizeof *o->thc);
    if (!o->C || !o->Om || !o->X || !o->t || !o->lam || !o->Tc || !o->thc) goto nomem;
    if (rga_cells_create(c->cells, N, 0, &o->cells) != RG_OK ||
        rga_hist_create(0.0, 1.0, 50, &o->cos2) != RG_OK ||
        rga_hist_create(-1.0, 1.0, 100, &o->cosp) != RG_OK)
        goto nomem;
    /* local volume fraction: a cell of k particles has phi = k dphi, dphi =
     * (pi/6) / V_cell, so the bins are whole multiples of dphi centred on
     * the values that occur (finer bins would be a comb of empty ones):
     * one occupancy a bin up to 20 particles a cell on average, and 120
     * bins, at least 6 times the mean */
    double nmean = (double)N / ((double)c->cells * c->cells * c->cells);
    double dphi = (M_PI / 6.0) * c->cells * c->cells * c->cells / (L * L * L);
    double wbin = dphi * ceil(nmean / 20.0);
    if (rga_hist_create(-0.5 * wbin, 119.5 * wbin, 120, &o->hphi) != RG_OK)
        goto nomem;
    double rmax = fmin(c->corr_rmax, 0.49 * L);
    if (c->corr_every > 0 &&
        (rga_corr_create(L, rmax, c->corr_bins, N, 0, &o->corr) != RG_OK ||
         rga_corr_create(L, rmax, c->corr_bins, N, 0, &o->corr_g) != RG_OK))
        goto nomem;
    *out = o;
    return RG_OK;
nomem:
    rgco_destroy(o);
    snprintf(err, len, "cell observer: out of memory");
    return RG_ERR_NOMEM;
}

/* Standard deviation of each component of the finite vectors of X. */
static rg_vec3 component_sigma(int N, const rg_vec3 *X)
{
    double s[3] = {0, 0, 0}, q[3] = {0, 0, 0};
    int n = 0;
    /* the sums in locals, written out per component: the same additions
     * in the same order */
    double s0 = 0, s1 = 0, s2 = 0, q0 = 0, q1 = 0, q2 = 0;
    for (int i = 0; i < N; i++) {
        double x = X[i].x, y = X[i].y, z = X[i].z;
        if (!isfinite(x + y + z)) continue;
        s0 += x;
        q0 += x * x;
        s1 += y;
        q1 += y * y;
        s2 += z;
        q2 += z * z;
        n++;
    }
    s[0] = s0, s[1] = s1, s[2] = s2, q[0] = q0, q[1] = q1, q[2] = q2;
    double sd[3];
    for (int a = 0; a < 3; a++) {
        double m = n ? s[a] / n : 0.0, v = n ? q[a] / n - m * m : 0.0;
        sd[a] = v > 0.0 ? sqrt(v) : 1.0;
    }
    return rgv_make(sd[0], sd[1], sd[2]);
}

static rg_status make_cell_hists(rgco *o, char *err, size_t len);

/* X = Y scaled component by component so that its standard deviation is
 * the first configuration's, ref: the VDFs pool x = Y / sigma(t) with each
 * configuration's own sigma(t), so that a gas whose temperature drifts
 * (heating at e = 1, beta = +-1) is not read as a mixture of Gaussians of
 * different widths; in a steady state sigma(t) hardly varies and this
 * changes nothing. */
static void standardise(int N, const rg_vec3 *Y, rg_vec3 ref, rg_vec3 *X)
{
    rg_vec3 s = component_sigma(N, Y);
    double fx = ref.x / s.x, fy = ref.y / s.y, fz = ref.z / s.z;
    for (int i = 0; i < N; i++)
        X[i] = rgv_make(Y[i].x * fx, Y[i].y * fy, Y[i].z * fz);
}

/* The first configuration fixes the histogram scales. */
static rg_status first_setup(rgco *o, const rg_vec3 *C, const rg_vec3 *Om,
                             char *err, size_t len)
{
    o->sC = component_sigma(o->N, C);
    o->sO = component_sigma(o->N, Om);
    for (int b = 0; b < o->c.blocks; b++)
        if (rga_vdf3_create(o->sC, o->c.vdf_range, o->c.vdf_bins, &o->vC[b]) !=
                RG_OK ||
            rga_vdf3_create(o->sO, o->c.vdf_range, o->c.vdf_bins, &o->vO[b]) !=
                RG_OK) {
            snprintf(err, len, "cell observer: out of memory");
            return RG_ERR_NOMEM;
        }
    o->T1 = o->cells->T_mean;
    o->th1 = o->cells->theta_mean;
    if (!(o->T1 > 0)) o->T1 = 1.0;
    if (!(o->th1 > 0)) o->th1 = 1.0;
    return make_cell_hists(o, err, len);
}

/* cell temperatures spread widely with ten particles a cell: 8x the first */
static rg_status make_cell_hists(rgco *o, char *err, size_t len)
{
    if (rga_hist_create(0.0, 8.0 * o->T1, 160, &o->hT) != RG_OK ||
        rga_hist_create(0.0, 8.0 * o->th1, 160, &o->htheta) != RG_OK) {
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    return RG_OK;
}

/* X = v - shear y x - its mean: the peculiar velocity against the imposed
 * profile, the same in every Lees-Edwards image (an image at y + L moves
 * with + shear L). */
static void profile_peculiar(int N, const rg_vec3 *r, const rg_vec3 *v,
                             double shear, rg_vec3 *X)
{
    rg_vec3 m = rgv_make(0, 0, 0);
    for (int i = 0; i < N; i++) {
        X[i] = rgv_make(v[i].x - rgb_flow(shear, r[i].y), v[i].y, v[i].z);
        m = rgv_add(m, X[i]);
    }
    m = rgv_scale(m, 1.0 / N);
    for (int i = 0; i < N; i++) X[i] = rgv_sub(X[i], m);
}

rg_status rgco_set_species(rgco *o, int ns, const int *species,
                           const double *mass, const double *diameter,
                           const double *kappa, char *err, size_t len)
{
    if (o->n > 0 || o->ns > 0 || ns < 1 || ns > RGCO_SPECIES_MAX) {
        snprintf(err, len, "cell observer: %d species (need 1..%d, before "
                 "the first configuration)", ns, RGCO_SPECIES_MAX);
        return RG_ERR_PARAM;
    }
    for (int a = 0; a < ns; a++)
        if (!(mass[a] > 0) || !(diameter[a] > 0) || !(kappa[a] > 0) ||
            !isfinite(mass[a] + diameter[a] + kappa[a])) {
            snprintf(err, len, "cell observer: species %d has mass %g, "
                     "diameter %g, kappa %g (each must be > 0)", a, mass[a],
                     diameter[a], kappa[a]);
            return RG_ERR_PARAM;
        }
    for (int i = 0; i < o->N; i++)
        if (species[i] < 0 || species[i] >= ns) {
            snprintf(err, len, "cell observer: particle %d of species %d "
                     "(of %d)", i, species[i], ns);
            return RG_ERR_PARAM;
        }
    size_t N = (size_t)o->N;
    o->spec = malloc(N * sizeof *o->spec);
    o->pm = malloc(N * sizeof *o->pm);
    o->pI = malloc(N * sizeof *o->pI);
    o->pd3 = malloc(N * sizeof *o->pd3);
    o->Y = malloc(N * sizeof *o->Y);
    o->Z = malloc(N * sizeof *o->Z);
    int ok = o->spec && o->pm && o->pI && o->pd3 && o->Y && o->Z;
    for (int a = 0; ok && a < ns; a++) {
        o->sp_T[a] = malloc(o->cap * sizeof *o->sp_T[a]);
        o->sp_th[a] = malloc(o->cap * sizeof *o->sp_th[a]);
        o->sp_lam[a] = malloc(o->cap * sizeof *o->sp_lam[a]);
        ok = o->sp_T[a] && o->sp_th[a] && o->sp_lam[a];
    }
    if (!ok) {
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    for (int a = 0; a < ns; a++) {
        o->sm[a] = mass[a];
        o->sI[a] = 0.25 * kappa[a] * mass[a] * diameter[a] * diameter[a];
        o->skap[a] = kappa[a];
    }
    for (int i = 0; i < o->N; i++) {
        int a = species[i];
        o->spec[i] = a;
        o->pm[i] = o->sm[a];
        o->pI[i] = o->sI[a];
        o->pd3[i] = diameter[a] * diameter[a] * diameter[a];
    }
    o->ns = ns;
    return RG_OK;
}

rg_status rgco_set_sizes(rgco *o, const double *mass_of,
                         const double *diameter_of, char *err, size_t len)
{
    if (o->ns < 1 || o->n > 0) {
        snprintf(err, len, "cell observer: sizes need the species first and "
                           "no configuration yet");
        return RG_ERR_PARAM;
    }
    for (int i = 0; i < o->N; i++)
        if (!(mass_of[i] > 0) || !(diameter_of[i] > 0) ||
            !isfinite(mass_of[i] + diameter_of[i])) {
            snprintf(err, len, "cell observer: particle %d has mass %g, "
                     "diameter %g (each must be > 0)", i, mass_of[i],
                     diameter_of[i]);
            return RG_ERR_PARAM;
        }
    for (int i = 0; i < o->N; i++) {
        double m = mass_of[i], d = diameter_of[i];
        o->pm[i] = m;
        o->pI[i] = 0.25 * o->skap[o->spec[i]] * m * d * d;
        o->pd3[i] = d * d * d;
    }
    o->sized = 1;
    return RG_OK;
}

/* Y = sqrt(f[i]) X[i] (NaN stays NaN). */
static void weighted(int N, const rg_vec3 *X, const double *f, rg_vec3 *Y)
{
    for (int i = 0; i < N; i++) Y[i] = rgv_scale(X[i], sqrt(f[i]));
}

/* The particles of species a: their C into Y and Omega into Z, packed
 * (with sizes of their own: sqrt(m/m_a) C and sqrt(I/I_a) Omega, m_a and
 * I_a the species');
 * returns how many. */
static int gather(const rgco *o, int a, rg_vec3 *Y, rg_vec3 *Z)
{
    int n = 0;
    for (int i = 0; i < o->N; i++)
        if (o->spec[i] == a && o->sized) {
            /* in units of the species' m and I: sqrt(m/m_a) C */
            Y[n] = rgv_scale(o->C[i], sqrt(o->pm[i] / o->sm[a]));
            Z[n] = rgv_scale(o->Om[i], sqrt(o->pI[i] / o->sI[a]));
            n++;
        } else if (o->spec[i] == a) {
            Y[n] = o->C[i];
            Z[n] = o->Om[i];
            n++;
        }
    return n;
}

/* One configuration of each species: its series values and VDF block b
 * (its scales fixed at the first configuration). */
static rg_status add_species(rgco *o, size_t b, char *err, size_t len)
{
    for (int a = 0; a < o->ns; a++) {
        int n = gather(o, a, o->Y, o->Z), nv = 0;
        double sc = 0.0, so = 0.0;
        for (int i = 0; i < n; i++) {
            if (!rgv_isfinite(o->Y[i]) || !rgv_isfinite(o->Z[i])) continue;
            sc += rgv_norm2(o->Y[i]);
            so += rgv_norm2(o->Z[i]);
            nv++;
        }
        if (o->n == 0) {
            o->ssC[a] = component_sigma(n, o->Y);
            o->ssO[a] = component_sigma(n, o->Z);
            for (int k = 0; k < o->c.blocks; k++)
                if (rga_vdf3_create(o->ssC[a], o->c.vdf_range, o->c.vdf_bins,
                                    &o->svC[a][k]) != RG_OK ||
                    rga_vdf3_create(o->ssO[a], o->c.vdf_range, o->c.vdf_bins,
                                    &o->svO[a][k]) != RG_OK) {
                    snprintf(err, len, "cell observer: out of memory");
                    return RG_ERR_NOMEM;
                }
        }
        if (o->n < o->cap) {
            o->sp_T[a][o->n] = nv ? o->sm[a] * sc / (3.0 * nv) : (double)NAN;
            o->sp_th[a][o->n] = nv ? o->sI[a] * so / (3.0 * nv) : (double)NAN;
        }
        if (o->n < o->cap) {
            o->sp_lam[a][o->n] = rga_lambda(n, o->Y, o->Z, NULL, NULL, NULL);
        }
        standardise(n, o->Y, o->ssC[a], o->X);
        rga_vdf3_add(o->svC[a][b], n, o->X);
        standardise(n, o->Z, o->ssO[a], o->X);
        rga_vdf3_add(o->svO[a][b], n, o->X);
    }
    return RG_OK;
}

rg_status rgco_add(rgco *o, const rg_vec3 *r, const rg_vec3 *v, const rg_vec3 *w,
             double delta, double t, char *err, size_t len)
{
    rg_status cs =
        o->ns > 0 ? rga_cells_compute_mix(o->cells, o->N, r, v, w, o->L,
                                          o->shear, o->pm, o->pI, o->pd3,
                                          o->C, o->Om)
                  : rga_cells_compute(o->cells, o->N, r, v, w, o->L, o->shear,
                                      o->kappa, o->C, o->Om);
    if (cs != RG_OK) {
        snprintf(err, len, "cell observer: cell averages failed");
        return RG_ERR_STATE;
    }
    /* the VDFs of the whole gas: of C and Omega for one species, of
     * sqrt(m) C and sqrt(I) Omega for a mixture */
    const rg_vec3 *VC = o->C, *VO = o->Om;
    if (o->ns > 0) {
        weighted(o->N, o->C, o->pm, o->Y);
        weighted(o->N, o->Om, o->pI, o->Z);
        VC = o->Y;
        VO = o->Z;
    }
    rg_status st = o->n == 0 ? first_setup(o, VC, VO, err, len) : RG_OK;
    if (st != RG_OK) return st;
    double lam = rga_lambda(o->N, o->C, o->Om, o->cos2, o->cosp, NULL);
    rga_cells_hist(o->cells, o->hphi, o->hT, o->htheta);
    size_t b = o->n * (size_t)o->c.blocks / o->expected;
    if (b >= (size_t)o->c.blocks) b = (size_t)o->c.blocks - 1;
    standardise(o->N, VC, o->sC, o->X);
    rga_vdf3_add(o->vC[b], o->N, o->X);
    standardise(o->N, VO, o->sO, o->X);
    rga_vdf3_add(o->vO[b], o->N, o->X);
    if (o->ns > 0 && !o->sp_lost && (st = add_species(o, b, err, len)) != RG_OK)
        return st;
    if (o->corr && o->n % (size_t)o->c.corr_every == 0) {
        profile_peculiar(o->N, r, v, o->shear, o->X);
        if (rga_corr_add2(o->corr, o->C, o->corr_g, o->X, o->N, r, delta) !=
            RG_OK) {
            snprintf(err, len, "cell observer: correlation pass failed");
            return RG_ERR_STATE;
        }
        o->corr_n++;
    }
    if (o->n < o->cap) {
        o->t[o->n] = t;
        o->lam[o->n] = lam;
        o->Tc[o->n] = o->cells->T_mean;
        o->thc[o->n] = o->cells->theta_mean;
    }
    o->n++;
    return RG_OK;
}

/* ---------------- checkpoint state ---------------- */

static void put_vec(rgw_out *w, rg_vec3 a)
{
    rgw_f64(w, a.x);
    rgw_f64(w, a.y);
    rgw_f64(w, a.z);
}

static rg_vec3 get_vec(rgw_in *in)
{
    double x = rgw_get_f64(in), y = rgw_get_f64(in), z = rgw_get_f64(in);
    return rgv_make(x, y, z);
}

/* A counted block of doubles from an accumulator. */
#define PUT_STATE(w, obj, lenf, getf)                                       \
    do {                                                                    \
        size_t n_ = lenf(obj);                                              \
        rgw_u64(w, n_);                                                     \
        if ((w)->buf) {                                                     \
            double *tmp_ = malloc(n_ * sizeof *tmp_); /* aligned */         \
            if (tmp_) getf(obj, tmp_);                                      \
            else memset((w)->buf + (w)->pos, 0xff, n_ * sizeof(double));    \
            if (tmp_) rgw_put(w, tmp_, n_ * sizeof *tmp_);                  \
            else (w)->pos += n_ * sizeof(double);                           \
            free(tmp_);                                                     \
        } else {                                                            \
            (w)->pos += n_ * sizeof(double);                                \
        }                                                                   \
    } while (0)

static void put_main(const rgco *o, rgw_out *w)
{
    rgw_u64(w, o->n);
    rgw_u64(w, (uint64_t)o->corr_n);
    size_t n = o->n < o->cap ? o->n : o->cap;
    for (size_t k = 0; k < n; k++) {
        rgw_f64(w, o->t[k]);
        rgw_f64(w, o->lam[k]);
        rgw_f64(w, o->Tc[k]);
        rgw_f64(w, o->thc[k]);
    }
    PUT_STATE(w, o->cos2, rga_hist_state_len, rga_hist_state_get);
    PUT_STATE(w, o->cosp, rga_hist_state_len, rga_hist_state_get);
    PUT_STATE(w, o->hphi, rga_hist_state_len, rga_hist_state_get);
    if (o->corr) PUT_STATE(w, o->corr, rga_corr_state_len, rga_corr_state_get);
    if (o->n == 0) return;
    put_vec(w, o->sC);
    put_vec(w, o->sO);
    rgw_f64(w, o->T1);
    rgw_f64(w, o->th1);
    PUT_STATE(w, o->hT, rga_hist_state_len, rga_hist_state_get);
    PUT_STATE(w, o->htheta, rga_hist_state_len, rga_hist_state_get);
    for (int b = 0; b < o->c.blocks; b++) {
        PUT_STATE(w, o->vC[b], rga_vdf3_state_len, rga_vdf3_state_get);
        PUT_STATE(w, o->vO[b], rga_vdf3_state_len, rga_vdf3_state_get);
    }
    if (o->corr_g)
        PUT_STATE(w, o->corr_g, rga_corr_state_len, rga_corr_state_get);
}

/* Take a counted block of exactly want doubles; NULL when it does not fit. */
static const double *take_state(rgw_in *in, size_t want)
{
    uint64_t n = rgw_get_u64(in);
    if (in->bad || n != want) {
        in->bad = 1;
        return NULL;
    }
    return rgw_take(in, want * sizeof(double));
}

#define GET_STATE(in, obj, lenf, setf)                                      \
    do {                                                                    \
        const double *p_ = take_state(in, lenf(obj));                       \
        if (!p_) goto bad;                                                  \
        double *tmp_ = malloc(lenf(obj) * sizeof *tmp_);                    \
        if (!tmp_) goto bad;                                                \
        memcpy(tmp_, p_, lenf(obj) * sizeof *tmp_); /* aligned copy */      \
        setf(obj, tmp_);                                                    \
        free(tmp_);                                                         \
    } while (0)

static rg_status get_main(rgco *o, rgw_in *in, char *err, size_t len)
{
    uint64_t n = rgw_get_u64(in), cn = rgw_get_u64(in);
    if (in->bad || n > (uint64_t)1e12 || cn > n) goto bad;
    o->n = (size_t)n;
    o->corr_n = (int)cn;
    size_t m = o->n < o->cap ? o->n : o->cap;
    for (size_t k = 0; k < m; k++) {
        o->t[k] = rgw_get_f64(in);
        o->lam[k] = rgw_get_f64(in);
        o->Tc[k] = rgw_get_f64(in);
        o->thc[k] = rgw_get_f64(in);
    }
    GET_STATE(in, o->cos2, rga_hist_state_len, rga_hist_state_set);
    GET_STATE(in, o->cosp, rga_hist_state_len, rga_hist_state_set);
    GET_STATE(in, o->hphi, rga_hist_state_len, rga_hist_state_set);
    if (o->corr) GET_STATE(in, o->corr, rga_corr_state_len, rga_corr_state_set);
    if (o->n == 0 && in->bad) goto bad;
    if (o->n == 0) return RG_OK;
    o->sC = get_vec(in);
    o->sO = get_vec(in);
    o->T1 = rgw_get_f64(in);
    o->th1 = rgw_get_f64(in);
    if (in->bad || !(o->T1 > 0) || !(o->th1 > 0) || !(o->sC.x > 0) ||
        !(o->sC.y > 0) || !(o->sC.z > 0) || !(o->sO.x > 0) || !(o->sO.y > 0) ||
        !(o->sO.z > 0) || !isfinite(o->T1 + o->th1))
        goto bad;
    rg_status st = make_cell_hists(o, err, len);
    if (st != RG_OK) return st;
    for (int b = 0; b < o->c.blocks; b++)
        if (rga_vdf3_create(o->sC, o->c.vdf_range, o->c.vdf_bins, &o->vC[b]) !=
                RG_OK ||
            rga_vdf3_create(o->sO, o->c.vdf_range, o->c.vdf_bins, &o->vO[b]) !=
                RG_OK) {
            snprintf(err, len, "cell observer: out of memory");
            return RG_ERR_NOMEM;
        }
    GET_STATE(in, o->hT, rga_hist_state_len, rga_hist_state_set);
    GET_STATE(in, o->htheta, rga_hist_state_len, rga_hist_state_set);
    for (int b = 0; b < o->c.blocks; b++) {
        GET_STATE(in, o->vC[b], rga_vdf3_state_len, rga_vdf3_state_set);
        GET_STATE(in, o->vO[b], rga_vdf3_state_len, rga_vdf3_state_set);
    }
    if (o->corr_g)
        GET_STATE(in, o->corr_g, rga_corr_state_len, rga_corr_state_set);
    if (in->bad) goto bad;
    return RG_OK;
bad:
    snprintf(err, len, "corrupt cell-observer state");
    return RG_ERR_FORMAT;
}

/* A mixture's part follows the rest, behind a tag: a state written before
 * observers knew species has none (then the per-species results are
 * given up, and the rest reads as before). */
#define SPECIES_TAG UINT64_C(0x5345494345505331) /* "1SPECIES" */

void rgco_state_put(const rgco *o, rgw_out *w)
{
    put_main(o, w);
    if (o->ns == 0 || o->sp_lost) return;
    rgw_u64(w, SPECIES_TAG);
    rgw_u64(w, (uint64_t)o->ns);
    size_t n = o->n < o->cap ? o->n : o->cap;
    for (int a = 0; a < o->ns; a++)
        for (size_t k = 0; k < n; k++) {
            rgw_f64(w, o->sp_T[a][k]);
            rgw_f64(w, o->sp_th[a][k]);
            rgw_f64(w, o->sp_lam[a][k]);
        }
    if (o->n == 0) return;
    for (int a = 0; a < o->ns; a++) {
        put_vec(w, o->ssC[a]);
        put_vec(w, o->ssO[a]);
        for (int b = 0; b < o->c.blocks; b++) {
            PUT_STATE(w, o->svC[a][b], rga_vdf3_state_len, rga_vdf3_state_get);
            PUT_STATE(w, o->svO[a][b], rga_vdf3_state_len, rga_vdf3_state_get);
        }
    }
}

static int positive_vec(rg_vec3 a)
{
    return a.x > 0 && a.y > 0 && a.z > 0 && isfinite(a.x + a.y + a.z);
}

rg_status rgco_state_get(rgco *o, rgw_in *in, char *err, size_t len)
{
    rg_status st = get_main(o, in, err, len);
    if (st != RG_OK || o->ns == 0) return st;
    size_t at = in->pos;
    if (rgw_get_u64(in) != SPECIES_TAG || in->bad) {
        in->pos = at; /* an older state: the rest is someone else's */
        in->bad = 0;
        o->sp_lost = 1;
        return RG_OK;
    }
    if (rgw_get_u64(in) != (uint64_t)o->ns) goto bad;
    size_t n = o->n < o->cap ? o->n : o->cap;
    for (int a = 0; a < o->ns; a++)
        for (size_t k = 0; k < n; k++) {
            o->sp_T[a][k] = rgw_get_f64(in);
            o->sp_th[a][k] = rgw_get_f64(in);
            o->sp_lam[a][k] = rgw_get_f64(in);
        }
    if (in->bad) goto bad;
    if (o->n == 0) return RG_OK;
    for (int a = 0; a < o->ns; a++) {
        o->ssC[a] = get_vec(in);
        o->ssO[a] = get_vec(in);
        if (in->bad || !positive_vec(o->ssC[a]) || !positive_vec(o->ssO[a]))
            goto bad;
        for (int b = 0; b < o->c.blocks; b++)
            if (rga_vdf3_create(o->ssC[a], o->c.vdf_range, o->c.vdf_bins,
                                &o->svC[a][b]) != RG_OK ||
                rga_vdf3_create(o->ssO[a], o->c.vdf_range, o->c.vdf_bins,
                                &o->svO[a][b]) != RG_OK) {
                snprintf(err, len, "cell observer: out of memory");
                return RG_ERR_NOMEM;
            }
        for (int b = 0; b < o->c.blocks; b++) {
            GET_STATE(in, o->svC[a][b], rga_vdf3_state_len, rga_vdf3_state_set);
            GET_STATE(in, o->svO[a][b], rga_vdf3_state_len, rga_vdf3_state_set);
        }
    }
    if (in->bad) goto bad;
    return RG_OK;
bad:
    snprintf(err, len, "corrupt cell-observer state (species)");
    return RG_ERR_FORMAT;
}

/* The blocks merged into one accumulator of scale sc (caller destroys). */
static rga_vdf3 *merged(const rgco *o, rga_vdf3 *const *blk, rg_vec3 sc)
{
    rga_vdf3 *m = NULL;
    if (!blk[0] || rga_vdf3_create(sc, o->c.vdf_range, o->c.vdf_bins, &m) !=
                       RG_OK)
        return NULL;
    for (int b = 0; b < o->c.blocks; b++) rga_vdf3_merge(m, blk[b]);
    return m;
}

/* Tail fit of the pooled VDF of v; 0 on success. */
static int pooled_fit(const rga_vdf3 *v, rga_vdf_bin *bins, rga_tail *t)
{
    rga_vdf_info info;
    if (rga_vdf3_result(v, RGA_POOLED, 0.0, bins, &info) != RG_OK) return -1;
    return rga_tail_fit(bins, rga_vdf3_nbin(v), NULL, t) == RG_OK ? 0 : -1;
}

/* The windows of tailfit.tsv (issue 14): lower edges x_min and the upper
 * cuts of the range rule (the last bin before one with fewer than
 * min_count counts in the merged data). */
static const double WIN_XMIN[] = {1.5, 2.0, 2.5, 3.0, 3.5};
static const double WIN_CUT[] = {20.0, 100.0};
#define NWIN_XMIN (sizeof WIN_XMIN / sizeof *WIN_XMIN)
#define NWIN_CUT (sizeof WIN_CUT / sizeof *WIN_CUT)

/* Every window's fits into f: for C and Omega, each component and the
 * pooled one, each (x_min, cut): the merged data ("all", with errors from
 * the scatter of the blocks) and then every block fitted over the merged
 * fit's very range (rga_tail_fit_range), so that the blocks' scatter is
 * that of the window itself. */
static rg_status write_tail_windows(const rgco *o, FILE *f)
{
    static const char *const comp[4] = {"x", "y", "z", "pooled"};
    fprintf(f, "# stretched-exponential tail fits P = exp(-gamma |x|^alpha) "
               "(P(0) = 1), Poisson likelihood on |x| >= x_min up to the last "
               "bin before one with fewer than min_count counts (merged data); "
               "every block over the merged fit's range; alpha_err, gamma_err: "
               "the scatter of the blocks over sqrt(blocks); the default "
               "window: pooled, x_min 2, min_count 20 (summary.json)\n"
               "# what\tcomponent\tx_min\tmin_count\tblock\talpha\t"
               "alpha_err\talpha_fit_err\tgamma\tgamma_err\tx_lo\tx_hi\t"
               "counts\n");
    if (!o->vC[0]) return RG_OK;
    int nbin = rga_vdf3_nbin(o->vC[0]);
    rga_vdf_bin *bins = malloc((size_t)nbin * sizeof *bins);
    if (!bins) return RG_ERR_NOMEM;
    for (int w = 0; w < 2; w++) {
        rga_vdf3 *const *blk = w == 0 ? o->vC : o->vO;
        rga_vdf3 *m = merged(o, blk, w == 0 ? o->sC : o->sO);
        if (!m) {
            free(bins);
            return RG_ERR_NOMEM;
        }
        for (int c = 0; c < 4; c++) {
            int a = c < 3 ? c : RGA_POOLED;
            rga_vdf_info info;
            for (size_t ix = 0; ix < NWIN_XMIN; ix++)
                for (size_t ic = 0; ic < NWIN_CUT; ic++) {
                    if (rga_vdf3_result(m, a, 0.0, bins, &info) != RG_OK)
                        continue;
                    double xmin = WIN_XMIN[ix];
                    double cut = rga_tail_cut(bins, nbin, xmin, WIN_CUT[ic]);
                    rga_tail t, tb[MAXBLOCK];
                    if (!isfinite(cut) ||
                        rga_tail_fit_range(bins, nbin, xmin, cut, &t) != RG_OK)
                        continue;
                    double al[MAXBLOCK], ga[MAXBLOCK];
                    int ok[MAXBLOCK], n = 0;
                    for (int b = 0; b < o->c.blocks; b++) {
                        ok[b] = rga_vdf3_result(blk[b], a, 0.0, bins, &info) ==
                                    RG_OK &&
                                rga_tail_fit_range(bins, nbin, xmin, cut,
                                                   &tb[b]) == RG_OK;
                        if (ok[b]) {
                            al[n] = tb[b].alpha;
                            ga[n++] = tb[b].gamma;
                        }
                    }
                    double ae = NAN, ge = NAN;
                    if (n >= 2) {
                        ae = rga_combine(n, al, NULL).err;
                        ge = rga_combine(n, ga, NULL).err;
                    }
                    const char *what = w == 0 ? "C" : "Omega";
                    fprintf(f, "%s\t%s\t%g\t%g\tall\t%.6g\t%.3g\t%.3g\t"
                               "%.6g\t%.3g\t%.4g\t%.4g\t%.0f\n",
                            what, comp[c], xmin, WIN_CUT[ic], t.alpha, ae,
                            t.alpha_err, t.gamma, ge, t.x_lo, t.x_hi,
                            t.counts);
                    for (int b = 0; b < o->c.blocks; b++)
                        if (ok[b])
                            fprintf(f, "%s\t%s\t%g\t%g\t%d\t%.6g\tnan\t"
                                       "%.3g\t%.6g\tnan\t%.4g\t%.4g\t%.0f\n",
                                    what, comp[c], xmin, WIN_CUT[ic], b,
                                    tb[b].alpha, tb[b].alpha_err, tb[b].gamma,
                                    tb[b].x_lo, tb[b].x_hi, tb[b].counts);
                }
        }
        rga_vdf3_destroy(m);
    }
    free(bins);
    return RG_OK;
}

/* alpha and gamma of the merged blocks, errors from the scatter of the
 * blocks' own fits (successive configurations are correlated, so the
 * Fisher errors of one fit would be too small). */
static void tail_of(const rgco *o, rga_vdf3 *const *blk, rg_vec3 sc,
                    double *alpha, double *alpha_err, double *gamma,
                    double *gamma_err, int *nblk, double flat[4])
{
    *alpha = *alpha_err = *gamma = *gamma_err = NAN;
    *nblk = 0;
    for (int a = 0; a < 4; a++) flat[a] = NAN;
    rga_vdf3 *m = merged(o, blk, sc);
    if (!m) return;
    int nbin = rga_vdf3_nbin(m);
    rga_vdf_bin *bins = malloc((size_t)nbin * sizeof *bins);
    if (!bins) {
        rga_vdf3_destroy(m);
        return;
    }
    rga_tail t;
    if (pooled_fit(m, bins, &t) == 0) {
        *alpha = t.alpha;
        *gamma = t.gamma;
    }
    for (int a = 0; a < 4; a++) {
        rga_vdf_info info;
        if (a < 3) {
            rga_vdf_moments(rga_vdf3_component(m, a), &info);
            flat[a] = info.flatness;
        }
    }
    flat[3] = (flat[0] + flat[1] + flat[2]) / 3.0;
    double al[MAXBLOCK], ga[MAXBLOCK];
    int n = 0;
    for (int b = 0; b < o->c.blocks; b++)
        if (pooled_fit(blk[b], bins, &t) == 0) {
            al[n] = t.alpha;
            ga[n] = t.gamma;
            n++;
        }
    if (n >= 2) {
        rga_combined ca = rga_combine(n, al, NULL), cg = rga_combine(n, ga, NULL);
        /* the merged fit has the blocks' scatter over sqrt(n) as its error */
        *alpha_err = ca.err;
        *gamma_err = cg.err;
    }
    *nblk = n;
    free(bins);
    rga_vdf3_destroy(m);
}

void rgco_result(const rgco *o, rgco_summary *res)
{
    memset(res, 0, sizeof *res);
    size_t n = o->n < o->cap ? o->n : o->cap;
    res->samples = o->n;
    res->Lambda = rgst_block_mean(o->lam, n);
    res->T = rgst_block_mean(o->Tc, n);
    res->theta = rgst_block_mean(o->thc, n);
    res->theta_over_T = rgst_block_ratio(o->thc, o->Tc, n);
    tail_of(o, o->vC, o->sC, &res->alpha_C, &res->alpha_C_err, &res->gamma_C,
            &res->gamma_C_err, &res->alpha_blocks_C, res->flatness_C);
    tail_of(o, o->vO, o->sO, &res->alpha_Omega, &res->alpha_Omega_err,
            &res->gamma_Omega, &res->gamma_Omega_err, &res->alpha_blocks_Omega,
            res->flatness_Omega);
    if (o->ns == 0 || o->sp_lost) return;
    res->nspecies = o->ns;
    for (int a = 0; a < o->ns; a++) {
        rgco_species_summary *q = &res->species[a];
        q->Lambda = rgst_block_mean(o->sp_lam[a], n);
        q->T = rgst_block_mean(o->sp_T[a], n);
        q->theta = rgst_block_mean(o->sp_th[a], n);
        q->theta_over_T = rgst_block_ratio(o->sp_th[a], o->sp_T[a], n);
        q->T_ratio = rgst_block_ratio(o->sp_T[a], o->sp_T[0], n);
        tail_of(o, o->svC[a], o->ssC[a], &q->alpha_C, &q->alpha_C_err,
                &q->gamma_C, &q->gamma_C_err, &q->alpha_blocks_C,
                q->flatness_C);
        tail_of(o, o->svO[a], o->ssO[a], &q->alpha_Omega, &q->alpha_Omega_err,
                &q->gamma_Omega, &q->gamma_Omega_err, &q->alpha_blocks_Omega,
                q->flatness_Omega);
    }
}

/* ---------------- files ---------------- */

static rg_status write_hist(const char *dir, const char *name, const char *what,
                      const rga_hist *h, char *err, size_t len)
{
    rgd_file a;
    rg_status st = rgd_open(&a, dir, name, err, len);
    if (st != RG_OK) return st;
    fprintf(a.f, "# %s: bin centre, probability density, count\n", what);
    for (int k = 0; h && k < h->nbin; k++)
        fprintf(a.f, "%.8g\t%.8g\t%.8g\n", rga_hist_center(h, k),
                rga_hist_density(h, k), h->count[k]);
    return rgd_commit(&a, err, len);
}

/* The VDFs of one vector: gnuplot index 0..3 = x, y, z, pooled. */
static rg_status write_vdf(const rgco *o, const char *dir, const char *name,
                     const char *what, rga_vdf3 *const *blk, rg_vec3 sc,
                     char *err, size_t len)
{
    rga_vdf3 *m = merged(o, blk, sc);
    rgd_file a;
    rg_status st = rgd_open(&a, dir, name, err, len);
    if (st != RG_OK) {
        rga_vdf3_destroy(m);
        return st;
    }
    fprintf(a.f,
            "# %s, cell-wise; x = value / sigma, P normalised to P(0) = 1, "
            "dP = P - exp(-x^2/2)\n"
            "# each configuration standardised by its own sigma(t) per "
            "component; the sigma column is in units of the first "
            "configuration's\n"
            "# blocks (gnuplot index): 0 x, 1 y, 2 z, 3 pooled\n"
            "# x\tP\terr\tdP\tcount\tsigma\tflatness\n",
            what);
    if (m) {
        int nbin = rga_vdf3_nbin(m);
        rga_vdf_bin *bins = malloc((size_t)nbin * sizeof *bins);
        for (int c = 0; bins && c < 4; c++) {
            rga_vdf_info info;
            if (rga_vdf3_result(m, c, 0.0, bins, &info) != RG_OK) {
                fprintf(a.f, "# component %d: too few samples\n\n\n", c);
                continue;
            }
            for (int k = 0; k < info.nbin; k++)
                if (bins[k].count > 0)
                    fprintf(a.f, "%.6g\t%.8g\t%.4g\t%.6g\t%.8g\t%.8g\t%.6g\n",
                            bins[k].x, bins[k].P, bins[k].err, bins[k].dP,
                            bins[k].count, info.sigma, info.flatness);
            fprintf(a.f, "\n\n");
        }
        free(bins);
    }
    rga_vdf3_destroy(m);
    return rgd_commit(&a, err, len);
}

rg_status rgco_write(const rgco *o, const char *dir, char *err, size_t len)
{
    rgd_file a;
    size_t n = o->n < o->cap ? o->n : o->cap;
    rg_status st = rgd_open(&a, dir, "cell_series.tsv", err, len);
    if (st != RG_OK) return st;
    fprintf(a.f, "# cell-wise (%d^3 cells) series per sample\n"
                 "# t\tLambda\tT_cell\ttheta_cell\n", o->c.cells);
    for (size_t k = 0; k < n; k++)
        fprintf(a.f, "%.10g\t%.8g\t%.10g\t%.10g\n", o->t[k], o->lam[k], o->Tc[k],
                o->thc[k]);
    if ((st = rgd_commit(&a, err, len)) != RG_OK ||
        (st = write_hist(dir, "hist_cos2psi.tsv", "cos^2 Psi", o->cos2, err,
                         len)) != RG_OK ||
        (st = write_hist(dir, "hist_cospsi.tsv", "cos Psi", o->cosp, err,
                         len)) != RG_OK ||
        (st = write_hist(dir, "hist_phi.tsv",
                         "local volume fraction of the cells", o->hphi, err,
                         len)) != RG_OK ||
        (st = write_hist(dir, "hist_T.tsv", "T of the cells (>= 2 particles)",
                         o->hT, err, len)) != RG_OK ||
        (st = write_hist(dir, "hist_theta.tsv",
                         "theta of the cells (>= 2 particles)", o->htheta,
                         err, len)) != RG_OK ||
        (st = write_vdf(o, dir, "vdf_C.tsv", "translational VDF (C)", o->vC,
                        o->sC, err, len)) != RG_OK ||
        (st = write_vdf(o, dir, "vdf_Omega.tsv", "rotational VDF (Omega)",
                        o->vO, o->sO, err, len)) != RG_OK)
        return st;
    /* the tail fits in every window, merged and block by block */
    st = rgd_open(&a, dir, "tailfit.tsv", err, len);
    if (st != RG_OK) return st;
    st = write_tail_windows(o, a.f);
    if (st != RG_OK) {
        rgd_abort(&a);
        snprintf(err, len, "cell observer: out of memory");
        return st;
    }
    if ((st = rgd_commit(&a, err, len)) != RG_OK) return st;
    if (!o->corr || o->corr_n == 0) return RG_OK;
    int nb = rga_corr_nbin(o->corr);
    rga_corr_bin *cb = malloc((size_t)nb * sizeof *cb),
                 *cg = malloc((size_t)nb * sizeof *cg);
    double C2[3], G2[3];
    if (!cb || !cg || rga_corr_result(o->corr, cb, C2) != RG_OK ||
        rga_corr_result(o->corr_g, cg, G2) != RG_OK) {
        free(cb);
        free(cg);
        snprintf(err, len, "cell observer: correlation result failed");
        return cb && cg ? RG_ERR_STATE : RG_ERR_NOMEM;
    }
    if ((st = rgd_open(&a, dir, "corr.tsv", err, len)) != RG_OK) {
        free(cb);
        free(cg);
        return st;
    }
    fprintf(a.f,
            "# pair correlation g(r) and G_CC^aa(r) = <C_a(R) C_a(R+r)> "
            "(Lees-Edwards images), %d configurations; G, Gn: cell-wise C "
            "(negative within a cell, whose C sum to zero); Gp, Gpn: C = c - "
            "shear y x, against the imposed profile\n"
            "# <C_a^2> = %.8g %.8g %.8g (cell-wise), %.8g %.8g %.8g "
            "(profile)\n"
            "# r\tg\tg_err\tG_xx\tG_yy\tG_zz\tGn_xx\tGn_yy\tGn_zz"
            "\tGp_xx\tGp_yy\tGp_zz\tGpn_xx\tGpn_yy\tGpn_zz\n",
            o->corr_n, C2[0], C2[1], C2[2], G2[0], G2[1], G2[2]);
    for (int k = 0; k < nb; k++)
        fprintf(a.f,
                "%.6g\t%.8g\t%.4g\t%.8g\t%.8g\t%.8g\t%.6g\t%.6g\t%.6g"
                "\t%.8g\t%.8g\t%.8g\t%.6g\t%.6g\t%.6g\n",
                cb[k].r, cb[k].g, cb[k].g_err, cb[k].G[0], cb[k].G[1],
                cb[k].G[2], cb[k].Gn[0], cb[k].Gn[1], cb[k].Gn[2], cg[k].G[0],
                cg[k].G[1], cg[k].G[2], cg[k].Gn[0], cg[k].Gn[1], cg[k].Gn[2]);
    free(cg);
    free(cb);
    return rgd_commit(&a, err, len);
}
